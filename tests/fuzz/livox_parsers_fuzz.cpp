// libFuzzer target for everything that parses datagrams from the network in the Livox driver:
// control frames and their payloads, data packets of every type, their timestamps, and the
// scan assembly that consumes them. The first byte picks the parser.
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const std::span<const uint8_t> rest(data + 1, size - 1);
    (data[0] & 1) ? dataPacket(rest) : controlFrame(rest);
    return 0;
}
