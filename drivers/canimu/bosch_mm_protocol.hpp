// SPDX-License-Identifier: MIT
// The Bosch MM7.10 and MM5.10 inertial sensors on CAN (shared/notes/camera-l515-can-sync.md §4):
// three standard-ID frames per sample, Intel byte order, unsigned 16-bit channels scaled as
// phys = raw × lsb + offset.
//   TX1 (0x174): yaw rate bytes 0–1, its status byte 2 high nibble, temperature byte 3 (°C + 50),
//                ay bytes 4–5, message counter byte 6 low nibble, ay status byte 6 high nibble
//   TX2 (0x178): roll rate, its status, ax, counter, ax status (same places)
//   TX3 (0x17C): pitch rate, its status, az, counter, az status
// Byte 7 is a CRC whose algorithm is unconfirmed: it is kept, not checked. The MM5.10 documents
// only the channels (no pitch rate; TX3 carries az): counters and status are taken as absent and
// a sample is TX1, TX2, TX3 in a row.
#pragma once

#include <array>

#include "can_imu_protocol.hpp"

namespace livgm::drivers::canimu {

struct BoschMmLayout {
    std::array<uint32_t, 3> ids{0x174, 0x178, 0x17C};
    double rateLsbDegS = 0.005, rateOffsetDegS = -163.84;
    double accelLsbG = 0.000127465, accelOffsetG = -4.1768;
    bool fiveAxis = false;  // MM5.10
};

class BoschMmProtocol final : public CanImuProtocol {
  public:
    explicit BoschMmProtocol(const BoschMmLayout& layout);
    const std::vector<uint32_t>& ids() const override { return ids_; }
    FrameOutcome accept(const can_frame& frame, int64_t receiveNs, CanImuChannels& sample) override;

  private:
    const BoschMmLayout layout_;
    const std::vector<uint32_t> ids_;
    int next_ = 0;  // the frame index the sample being assembled waits for
    // The last frame index (and counter) of a sample dropped, so its later frames are not
    // counted as another loss; -1: none.
    int dropped_ = -1;
    uint8_t droppedCounter_ = 0;
    CanImuChannels partial_;
    bool allZero_ = true;
};

// The layout of the rig file's `can:` settings (IDs, scaling, MM5.10 or MM7.10).
BoschMmLayout boschMmLayoutOf(const core::CanImuSettings& settings);

// The three frames of one sample, as the sensor sends them: for the simulated twin and tests.
std::array<can_frame, 3> encodeBoschMm(const BoschMmLayout& layout, const CanImuChannels& sample, uint8_t counter);

}  // namespace livgm::drivers::canimu
