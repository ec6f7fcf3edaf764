// libFuzzer target for what the CAN IMU driver parses from the bus: struct can_frame records
// (16 bytes each, as CAN_RAW delivers them) through the Bosch MM7.10 / MM5.10 sample assembly
// and, for error frames, the bus-state decoding. The first byte picks the preset.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "../../drivers/canimu/bosch_mm_protocol.hpp"
#include "../../drivers/canimu/can_bus_state.hpp"

using namespace livgm::drivers::canimu;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    BoschMmLayout layout;
    layout.fiveAxis = data[0] & 1;
    BoschMmProtocol protocol(layout);
    CanBusState bus;
    int64_t now = 1'000'000;
    for (size_t at = 1; at + sizeof(can_frame) <= size; at += sizeof(can_frame)) {
        can_frame f;
        std::memcpy(&f, data + at, sizeof f);
        now += 1000;
        if (f.can_id & CAN_ERR_FLAG) {
            (void)bus.onErrorFrame(f);
            continue;
        }
        CanImuChannels s;
        if (protocol.accept(f, now, s) != FrameOutcome::Sample) continue;
        // A sample holds only what 16-bit channels at the preset's scaling can say.
        for (double rate : {s.rollDegS, s.pitchDegS, s.yawDegS})
            if (!(rate >= -163.84 && rate <= 163.84)) std::abort();
        for (double g : {s.axG, s.ayG, s.azG})
            if (!(g >= -4.1768 && g <= 4.18)) std::abort();
        if (s.status > 0x0F || s.lastFrameNs < s.firstFrameNs || s.counter > 0x0F) std::abort();
    }
    if (bus.busOffs() > bus.errorFrames() || bus.restarts() > bus.errorFrames()) std::abort();
    return 0;
}
