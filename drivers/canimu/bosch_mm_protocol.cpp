// SPDX-License-Identifier: MIT
#include "bosch_mm_protocol.hpp"

#include <algorithm>
#include <cstring>

namespace livgm::drivers::canimu {
namespace {

uint16_t rawAt(const can_frame& f, int byte) { return static_cast<uint16_t>(f.data[byte] | (f.data[byte + 1] << 8)); }

void putRaw(can_frame& f, int byte, double physical, double lsb, double offset) {
    const double raw = std::clamp(std::round((physical - offset) / lsb), 0.0, 65535.0);
    const auto v = static_cast<uint16_t>(raw);
    f.data[byte] = static_cast<uint8_t>(v), f.data[byte + 1] = static_cast<uint8_t>(v >> 8);
}

uint8_t highNibble(uint8_t b) { return static_cast<uint8_t>(b >> 4); }

}  // namespace

BoschMmProtocol::BoschMmProtocol(const BoschMmLayout& layout)
    : layout_(layout), ids_(layout.ids.begin(), layout.ids.end()) {}

FrameOutcome BoschMmProtocol::accept(const can_frame& f, int64_t receiveNs, CanImuChannels& sample) {
    if (f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) return FrameOutcome::UnknownId;
    const auto it = std::find(layout_.ids.begin(), layout_.ids.end(), f.can_id & CAN_SFF_MASK);
    if (it == layout_.ids.end()) return FrameOutcome::UnknownId;
    const int index = static_cast<int>(it - layout_.ids.begin());
    const bool wasAssembling = next_ != 0;
    if (f.len != 8) {  // CAN_RAW's len: the DLC of a classic frame
        next_ = 0;
        dropped_ = index;
        droppedCounter_ = wasAssembling ? partial_.counter : static_cast<uint8_t>(f.data[6] & 0x0F);
        return FrameOutcome::WrongLength;
    }
    const uint8_t counter = layout_.fiveAxis ? 0 : static_cast<uint8_t>(f.data[6] & 0x0F);
    // The rest of a sample already dropped: TX3 after a broken TX2 of the same counter.
    if (index != 0 && !wasAssembling && dropped_ >= 0 && index > dropped_ && counter == droppedCounter_) {
        dropped_ = index;
        return FrameOutcome::Discarded;
    }
    dropped_ = -1;
    if (index == 0) {
        // TX1 always starts a sample; one still waiting for its TX2/TX3 is lost.
        partial_ = CanImuChannels{};
        partial_.counter = counter;
        partial_.firstFrameNs = receiveNs;
        partial_.hasPitch = !layout_.fiveAxis;
        allZero_ = true;
        next_ = 1;
    } else if (index != next_ || counter != partial_.counter) {
        next_ = 0;
        dropped_ = index, droppedCounter_ = counter;
        return FrameOutcome::Incomplete;
    } else {
        ++next_;
    }
    const double rate = rawAt(f, 0) * layout_.rateLsbDegS + layout_.rateOffsetDegS;
    const double accel = rawAt(f, 4) * layout_.accelLsbG + layout_.accelOffsetG;
    allZero_ = allZero_ && rawAt(f, 0) == 0 && rawAt(f, 4) == 0;
    if (!layout_.fiveAxis) partial_.status |= static_cast<uint8_t>(highNibble(f.data[2]) | highNibble(f.data[6]));
    switch (index) {
        case 0:
            partial_.yawDegS = rate, partial_.ayG = accel;
            // 0xFF: below −50 °C or a CRC error on the sensor's side.
            if (!layout_.fiveAxis && f.data[3] != 0xFF) partial_.temperatureC = f.data[3] - 50.0;
            break;
        case 1: partial_.rollDegS = rate, partial_.axG = accel; break;
        default:
            if (!layout_.fiveAxis) partial_.pitchDegS = rate;
            partial_.azG = accel;
            break;
    }
    // A TX1 that cut a sample short still starts the next one.
    if (next_ < 3) return index == 0 && wasAssembling ? FrameOutcome::Incomplete : FrameOutcome::Partial;
    next_ = 0;
    partial_.lastFrameNs = receiveNs;
    if (allZero_) return FrameOutcome::AllZero;
    sample = partial_;
    return FrameOutcome::Sample;
}

std::array<can_frame, 3> encodeBoschMm(const BoschMmLayout& layout, const CanImuChannels& s, uint8_t counter) {
    std::array<can_frame, 3> frames{};
    const double rates[3] = {s.yawDegS, s.rollDegS, s.pitchDegS};
    const double accels[3] = {s.ayG, s.axG, s.azG};
    for (int i = 0; i < 3; ++i) {
        can_frame& f = frames[i];
        f.can_id = layout.ids[i];
        f.len = 8;
        if (!(layout.fiveAxis && i == 2)) putRaw(f, 0, rates[i], layout.rateLsbDegS, layout.rateOffsetDegS);
        putRaw(f, 4, accels[i], layout.accelLsbG, layout.accelOffsetG);
        if (layout.fiveAxis) continue;
        f.data[2] = static_cast<uint8_t>((s.status & 0x0F) << 4);
        f.data[6] = static_cast<uint8_t>((counter & 0x0F) | ((s.status & 0x0F) << 4));
        if (i == 0) f.data[3] = std::isnan(s.temperatureC) ? 0xFF : static_cast<uint8_t>(std::clamp(s.temperatureC + 50, 0.0, 254.0));
    }
    return frames;
}

BoschMmLayout boschMmLayoutOf(const core::CanImuSettings& settings) {
    BoschMmLayout layout;
    std::copy_n(settings.ids.begin(), 3, layout.ids.begin());
    layout.rateLsbDegS = settings.rateLsbDegS, layout.rateOffsetDegS = settings.rateOffsetDegS;
    layout.accelLsbG = settings.accelLsbG, layout.accelOffsetG = settings.accelOffsetG;
    layout.fiveAxis = settings.protocol == "mm5.10";
    return layout;
}

std::unique_ptr<CanImuProtocol> makeCanImuProtocol(const core::CanImuSettings& settings) {
    return std::make_unique<BoschMmProtocol>(boschMmLayoutOf(settings));
}

}  // namespace livgm::drivers::canimu
