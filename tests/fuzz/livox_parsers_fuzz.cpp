// libFuzzer target for everything that parses datagrams from the network in the Livox driver:
// control frames and their payloads, data packets of every type, their timestamps, and the
// scan assembly that consumes them; and the simulated Avia's command handling, which parses
// what any host sends it. The first byte picks: odd a data packet, 2 (mod 4) a sequence of
// commands for the simulator's firmware, else a control frame.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "livgm/sync/min_delay_clock.hpp"
#include "../../drivers/livox/commands.hpp"
#include "../../drivers/livox/control_frame.hpp"
#include "../../drivers/livox/data_packet.hpp"
#include "../../drivers/livox/device_clock.hpp"
#include "../../drivers/livox/scan_assembler.hpp"
#include "../../drivers/livox/status_word.hpp"
#include "../../drivers/sim/avia_firmware.hpp"

using namespace livgm::drivers::livox;

namespace {

void controlFrame(std::span<const uint8_t> d) {
    ControlFrame f;
    if (parseFrame(d, f) != FrameError::None) return;
    // A frame that parses re-encodes to the same bytes (for the version byte we write).
    if (d[1] == 1 && encodeFrame(f) != std::vector<uint8_t>(d.begin(), d.end())) std::abort();
    (void)decodeBroadcast(f.payload);
    (void)decodeHandshake(f.payload);
    if (auto beat = decodeHeartbeatAck(f.payload)) (void)StatusWord::decode(beat->progressOrStatus);
}

void dataPacket(std::span<const uint8_t> d) {
    static DeviceClock clock(std::make_shared<livgm::sync::MinDelayClock>());
    static PacketGapDetector gaps(400'000);
    static ScanAssembler assembler(std::chrono::milliseconds(100), "fuzz", 6);
    PacketHeader header;
    std::vector<PacketPoint> points;
    ImuRecord imu;
    if (parseDataPacket(d, header, points, imu) != PacketError::None) return;
    // Never more returns than the records the datagram holds.
    const size_t records = (d.size() - kPacketHeaderSize) / recordSize(header.dataType);
    if (points.size() > records * static_cast<size_t>(returnsPerRecord(header.dataType))) std::abort();
    int64_t ns = 0;
    if (!deviceTimeNs(header, ns)) return;
    const auto mapped = clock.toRig(header.timestampType, ns, livgm::core::Stamp::fromNanoseconds(1'797'000'000'000'000'000));
    if (!mapped) return;
    const auto stamp = *mapped;
    std::vector<std::shared_ptr<livgm::core::PointCloud>> done;
    assembler.addPacket(stamp, points, kAviaPointIntervalNs, gaps.observe(stamp), done);
    (void)StatusWord::decode(header.statusWord);
}

// Commands as {set, id, length, payload} in a row, through one fresh firmware, so that a write
// can meet the read after it. Every reply must keep the command's layout.
void simulatorCommands(std::span<const uint8_t> d) {
    using namespace livgm::drivers::sim;
    AviaFirmware firmware(AviaStoredSettings{}, AviaSessionSettings{}, 0.5);
    auto now = FirmwareClock::time_point{} + std::chrono::hours(1);
    size_t at = 0;
    while (d.size() - at >= 3) {
        ControlFrame f;
        f.commandSet = d[at], f.commandId = d[at + 1];
        const size_t length = std::min<size_t>(d[at + 2], d.size() - at - 3);
        f.payload.assign(d.begin() + at + 3, d.begin() + at + 3 + length);
        at += 3 + length;
        now += std::chrono::milliseconds(50);
        const CommandOutcome out = firmware.handle(f, {now, 0, false});
        if (out.ack.empty() || out.ack[0] > 1) std::abort();
        if ((out.verdict == CommandVerdict::Done) != (out.ack[0] == 0)) std::abort();
        const AviaCommand* known = findAviaCommand(f.commandSet, f.commandId);
        if (known && known->supported && known->ackBytes >= 0 &&
            out.ack.size() != static_cast<size_t>(known->ackBytes))
            std::abort();
        if (!known || !known->supported) {
            if (out.ack.size() != 1) std::abort();
        }
        // A successful read lists 5 bytes (key, length, u8 value) per key asked for.
        if (known && f.commandId == general::kReadConfig && f.commandSet == 0 && out.ack[0] == 0 &&
            out.ack.size() != 4 + 5u * f.payload[0])
            std::abort();
        (void)firmware.workState(now, false);
        (void)firmware.progress(now);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const std::span<const uint8_t> rest(data + 1, size - 1);
    if (data[0] & 1)
        dataPacket(rest);
    else if (data[0] & 2)
        simulatorCommands(rest);
    else
        controlFrame(rest);
    return 0;
}
