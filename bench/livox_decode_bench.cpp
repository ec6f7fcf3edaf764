// Packet decoding plus scan assembly of the Livox driver, on one core, in points per second and
// as a ratio to the Avia's real 240 000 points/s (the target is at least 100x). A plain copy of
// the same datagrams is measured beside it as the machine's baseline.
#include <benchmark/benchmark.h>

#include <cstring>
#include <random>

#include "livgm/sync/min_delay_clock.hpp"
#include "../drivers/livox/data_packet.hpp"
#include "../drivers/livox/device_clock.hpp"
#include "../drivers/livox/scan_assembler.hpp"

using namespace livgm::drivers::livox;

namespace {

constexpr double kAviaPointsPerSecond = 240000;

// One second of single-return Avia traffic: 2 500 packets of 96 extended Cartesian records.
std::vector<std::vector<uint8_t>> oneSecondOfPackets(uint8_t dataType) {
    std::mt19937 random(7);
    std::uniform_int_distribution<int32_t> mm(-20000, 20000);
    const int records = recordsPerPacket(dataType);
    const int64_t period = records * kAviaPointIntervalNs;
    std::vector<std::vector<uint8_t>> packets;
    for (int64_t t = 0; t < 1'000'000'000; t += period) {
        PacketHeader h;
        h.dataType = dataType;
        encodeU64Timestamp(static_cast<uint64_t>(5'000'000'000 + t), h.timestamp);
        std::vector<uint8_t> p;
        encodePacketHeader(h, p);
        for (int i = 0; i < records * returnsPerRecord(dataType); ++i) {
            for (int k = 0; k < 3; ++k) {
                const int32_t v = mm(random);
                const auto* b = reinterpret_cast<const uint8_t*>(&v);
                p.insert(p.end(), b, b + 4);
            }
            p.push_back(static_cast<uint8_t>(i)), p.push_back(0);
        }
        packets.push_back(std::move(p));
    }
    return packets;
}

void decodeAndAssemble(benchmark::State& state, uint8_t dataType) {
    const auto packets = oneSecondOfPackets(dataType);
    DeviceClock clock(std::make_shared<livgm::sync::MinDelayClock>());
    PacketGapDetector gaps(recordsPerPacket(dataType) * kAviaPointIntervalNs);
    ScanAssembler assembler(std::chrono::milliseconds(100), "livox_frame", 6);
    std::vector<PacketPoint> points;
    std::vector<std::shared_ptr<livgm::core::PointCloud>> scans;
    int64_t total = 0, shift = 0;
    const int64_t hostEpoch = 1'797'000'000'000'000'000;
    for (auto _ : state) {
        for (const auto& p : packets) {
            PacketHeader header;
            ImuRecord imu;
            if (parseDataPacket(p, header, points, imu) != PacketError::None) state.SkipWithError("bad packet");
            int64_t ns = 0;
            deviceTimeNs(header, ns);
            // Received 1 ms after measurement, on a host clock far from the device's.
            const auto received = livgm::core::Stamp::fromNanoseconds(hostEpoch + ns + shift + 1'000'000);
            const auto stamp = clock.toRig(header.timestampType, ns + shift, received).value();
            assembler.addPacket(stamp, points, kAviaPointIntervalNs, gaps.observe(stamp), scans);
            total += static_cast<int64_t>(points.size());
        }
        if (scans.size() < 9) state.SkipWithError("one second of traffic must give 10 scans");
        scans.clear();  // the bus would take them here
        shift += 1'000'000'000;  // the next second of the same traffic
    }
    state.SetItemsProcessed(total);
    state.counters["points_per_second"] = benchmark::Counter(static_cast<double>(total), benchmark::Counter::kIsRate);
    state.counters["ratio_to_avia"] =
        benchmark::Counter(static_cast<double>(total) / kAviaPointsPerSecond, benchmark::Counter::kIsRate);
}

void copyBaseline(benchmark::State& state) {
    const auto packets = oneSecondOfPackets(2);
    std::vector<uint8_t> sink(2048);
    int64_t total = 0;
    for (auto _ : state) {
        for (const auto& p : packets) {
            std::memcpy(sink.data(), p.data(), p.size());
            benchmark::DoNotOptimize(sink.data());
            total += 96;
        }
    }
    state.counters["points_per_second"] = benchmark::Counter(static_cast<double>(total), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(decodeAndAssemble, single_return_type2, uint8_t{2})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decodeAndAssemble, dual_return_type4, uint8_t{4})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decodeAndAssemble, triple_return_type7, uint8_t{7})->Unit(benchmark::kMillisecond);
BENCHMARK(copyBaseline)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
