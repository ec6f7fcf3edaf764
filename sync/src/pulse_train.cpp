// SPDX-License-Identifier: MIT
#include "livgm/sync/pulse_train.hpp"

namespace livgm::sync {
namespace {
constexpr int64_t kSecond = 1'000'000'000;
int64_t floorDiv(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }
}  // namespace

core::Status validate(const PulseTrainSpec& spec) {
    if (spec.rateHz < 1 || spec.rateHz > 1000) {
        return core::Status(core::StatusCode::InvalidInput,
                            spec.line + ": rate_hz must be a whole number from 1 to 1000, not " +
                                std::to_string(spec.rateHz));
    }
    const int64_t period = kSecond / spec.rateHz;
    if (spec.widthNs <= 0 || spec.widthNs >= period) {
        return core::Status(core::StatusCode::InvalidInput,
                            spec.line + ": the pulse width must be above 0 and below the period (" +
                                std::to_string(period / 1000) + " us at " + std::to_string(spec.rateHz) +
                                " Hz), not " + std::to_string(spec.widthNs / 1000) + " us");
    }
    return core::Status::ok();
}

int64_t PulseTrain::risingEdge(int64_t n) const {
    const int64_t rate = spec_.rateHz;
    const int64_t second = floorDiv(n, rate);
    const int64_t k = n - second * rate;
    // Rounded per edge within the second, so 30 Hz does not accumulate the 1/3 ns.
    return second * kSecond + (k * kSecond + rate / 2) / rate;
}

int64_t PulseTrain::firstEdgeAtOrAfter(int64_t rigNs) const {
    const int64_t rate = spec_.rateHz;
    int64_t n = floorDiv(rigNs, kSecond) * rate + floorDiv((rigNs - floorDiv(rigNs, kSecond) * kSecond) * rate, kSecond);
    while (risingEdge(n) < rigNs) ++n;
    while (risingEdge(n - 1) >= rigNs) --n;
    return n;
}

}  // namespace livgm::sync
