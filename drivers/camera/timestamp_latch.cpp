// SPDX-License-Identifier: MIT
#include "timestamp_latch.hpp"

#include <arv.h>
#include <fmt/format.h>

#include <chrono>
#include <thread>

#include "genicam_settings.hpp"

namespace livgm::drivers::camera {
namespace {

// The names a camera may give its latch: the command, and the register that holds the count.
constexpr std::pair<const char*, const char*> kLatchNames[] = {
    {"GevTimestampControlLatch", "GevTimestampValue"},  // GigE Vision bootstrap (Hikrobot)
    {"TimestampLatch", "TimestampLatchValue"},          // SFNC
};
constexpr int kRereads = 10;
// The fastest of a few latches makes a sample: its round trip bounds how late the pair's rig
// time is.
constexpr int kLatchesPerSample = 3;
constexpr auto kRereadGap = std::chrono::microseconds(200);

bool available(ArvCamera* camera, const char* feature) {
    GError* error = nullptr;
    const bool has = arv_camera_is_feature_available(camera, feature, &error);
    takeError(error);
    return has;
}

}  // namespace

int64_t ticksToNanoseconds(int64_t ticks, int64_t ticksPerSecond) {
    if (ticksPerSecond == 1'000'000'000) return ticks;
    // Through 128 bits: a count of the Unix epoch in ns (about 1.8e18) times 1e9 would not fit.
    __extension__ using Wide = __int128;  // GCC's and Clang's 128-bit integer
    return static_cast<int64_t>(static_cast<Wide>(ticks) * 1'000'000'000 / ticksPerSecond);
}

std::optional<TimestampLatch> TimestampLatch::find(ArvCamera* camera, std::string& why) {
    for (const auto& [command, value] : kLatchNames) {
        if (!available(camera, command) || !available(camera, value)) continue;
        int64_t ticksPerSecond = 1'000'000'000;
        if (available(camera, "GevTimestampTickFrequency")) {
            GError* error = nullptr;
            const gint64 hz = arv_camera_get_integer(camera, "GevTimestampTickFrequency", &error);
            if (error) {
                why = fmt::format("GevTimestampTickFrequency cannot be read ({})", takeError(error));
                return std::nullopt;
            }
            if (hz <= 0) {
                why = fmt::format("GevTimestampTickFrequency is {} Hz", hz);
                return std::nullopt;
            }
            ticksPerSecond = hz;
        }
        TimestampLatch latch(command, value, ticksPerSecond);
        // What the register holds before our first latch (0, or a latch of an earlier
        // connection) is no count of ours: the first sample must see it change.
        GError* error = nullptr;
        const gint64 before = arv_camera_get_integer(camera, value, &error);
        if (error) {
            why = fmt::format("{} cannot be read ({})", value, takeError(error));
            return std::nullopt;
        }
        latch.lastTicks_ = before;
        return latch;
    }
    why = "it has neither GevTimestampControlLatch/GevTimestampValue nor TimestampLatch/TimestampLatchValue";
    return std::nullopt;
}

core::Result<TimestampLatch::Sample> TimestampLatch::sample(ArvCamera* camera) {
    std::optional<Sample> fastest;
    core::Status failure = core::Status::ok();
    for (int i = 0; i < kLatchesPerSample; ++i) {
        auto one = latchOnce(camera);
        if (!one.isOk()) {
            failure = one.status();
            continue;
        }
        if (!fastest || one->roundTripNs < fastest->roundTripNs) fastest = *one;
    }
    if (!fastest) return failure;
    return *fastest;
}

core::Result<TimestampLatch::Sample> TimestampLatch::latchOnce(ArvCamera* camera) {
    const core::Stamp before = core::rigNow();
    GError* error = nullptr;
    arv_camera_execute_command(camera, command_.c_str(), &error);
    if (error) {
        return core::Status(core::StatusCode::Unavailable,
                            fmt::format("{} failed ({})", command_, takeError(error)));
    }
    for (int read = 0; read <= kRereads; ++read) {
        if (read > 0) std::this_thread::sleep_for(kRereadGap);
        const gint64 ticks = arv_camera_get_integer(camera, value_.c_str(), &error);
        if (error) {
            return core::Status(core::StatusCode::Unavailable,
                                fmt::format("{} cannot be read ({})", value_, takeError(error)));
        }
        const core::Stamp answered = core::rigNow();
        if (lastTicks_ && ticks == *lastTicks_) continue;
        lastTicks_ = ticks;
        return Sample{ticksToNanoseconds(ticks, ticksPerSecond_), answered, (answered - before).count()};
    }
    return core::Status(core::StatusCode::Unavailable,
                        fmt::format("{} still holds the last latch's count after {}", value_, command_));
}

std::string TimestampLatch::describe() const {
    return fmt::format("{}/{} at {} Hz", command_, value_, ticksPerSecond_);
}

}  // namespace livgm::drivers::camera
