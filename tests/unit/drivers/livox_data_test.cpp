// Avia data packets of every type, built byte by byte here (not with the simulator's encoder),
// and the time handling around them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "livgm/sync/min_delay_clock.hpp"
#include "../../../drivers/livox/data_packet.hpp"
#include "../../../drivers/livox/device_clock.hpp"
#include "../../../drivers/livox/scan_assembler.hpp"

namespace livgm::drivers::livox {
namespace {

template <typename T>
void put(std::vector<uint8_t>& out, T v) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.insert(out.end(), b, b + sizeof(T));
}

std::vector<uint8_t> header(uint8_t dataType, uint8_t timestampType = 0,
                            uint64_t stamp = 123456789) {
    std::vector<uint8_t> p = {5, 1, 1, 0};
    put<uint32_t>(p, 0x8200);
    p.push_back(timestampType);
    p.push_back(dataType);
    put<uint64_t>(p, stamp);
    return p;
}

void cartesian(std::vector<uint8_t>& p, int32_t x, int32_t y, int32_t z, uint8_t r,
               std::optional<uint8_t> tag) {
    put(p, x), put(p, y), put(p, z);
    p.push_back(r);
    if (tag) p.push_back(*tag);
}

struct Parsed {
    PacketError error;
    PacketHeader header;
    std::vector<PacketPoint> points;
    ImuRecord imu;
};

Parsed parse(const std::vector<uint8_t>& p) {
    Parsed out;
    out.error = parseDataPacket(p, out.header, out.points, out.imu);
    return out;
}

}  // namespace

TEST(LivoxData, CartesianTypes0And2) {
    auto p = header(0);
    cartesian(p, 1000, -2000, 500, 77, std::nullopt);
    cartesian(p, 0, 0, 0, 0, std::nullopt);  // no echo: skipped
    cartesian(p, 10, 20, 30, 1, std::nullopt);
    auto r = parse(p);
    ASSERT_EQ(r.error, PacketError::None);
    EXPECT_EQ(r.header.statusWord, 0x8200u);
    ASSERT_EQ(r.points.size(), 2u);
    EXPECT_FLOAT_EQ(r.points[0].x, 1.0f);
    EXPECT_FLOAT_EQ(r.points[0].y, -2.0f);
    EXPECT_FLOAT_EQ(r.points[0].z, 0.5f);
    EXPECT_EQ(r.points[0].reflectivity, 77);
    EXPECT_EQ(r.points[1].record, 2);  // the record index, for the point's time

    p = header(2);
    for (int i = 0; i < 96; ++i) cartesian(p, 1000 + i, 0, 0, 9, uint8_t(0x10));
    r = parse(p);
    ASSERT_EQ(r.error, PacketError::None);
    ASSERT_EQ(r.points.size(), 96u);
    EXPECT_EQ(p.size(), 1362u);  // the vendor's datagram size for type 2
    EXPECT_EQ(r.points[95].tag, 0x10);
    EXPECT_FLOAT_EQ(r.points[95].x, 1.095f);
}

TEST(LivoxData, SphericalTypes1And3) {
    auto p = header(3);
    put<uint32_t>(p, 2000), put<uint16_t>(p, 9000), put<uint16_t>(p, 9000), p.push_back(50),
        p.push_back(3);
    put<uint32_t>(p, 1000), put<uint16_t>(p, 0), put<uint16_t>(p, 0), p.push_back(5),
        p.push_back(0);
    auto r = parse(p);
    ASSERT_EQ(r.error, PacketError::None);
    ASSERT_EQ(r.points.size(), 2u);
    // theta is the zenith angle: 90° and azimuth 90° point along +y.
    EXPECT_NEAR(r.points[0].x, 0, 1e-6);
    EXPECT_NEAR(r.points[0].y, 2, 1e-6);
    EXPECT_NEAR(r.points[0].z, 0, 1e-6);
    EXPECT_EQ(r.points[0].tag, 3);
    EXPECT_NEAR(r.points[1].z, 1, 1e-6);  // zenith 0: straight up

    p = header(1);
    put<uint32_t>(p, 3000), put<uint16_t>(p, 4500), put<uint16_t>(p, 0), p.push_back(8);
    r = parse(p);
    ASSERT_EQ(r.points.size(), 1u);
    EXPECT_NEAR(r.points[0].x, 3 * std::sin(M_PI / 4), 1e-6);
    EXPECT_NEAR(r.points[0].z, 3 * std::cos(M_PI / 4), 1e-6);
}

TEST(LivoxData, DualAndTripleReturns) {
    auto p = header(4);
    cartesian(p, 1000, 0, 0, 90, uint8_t(0x00));
    cartesian(p, 1500, 0, 0, 40, uint8_t(0x10));
    auto r = parse(p);
    ASSERT_EQ(r.error, PacketError::None);
    ASSERT_EQ(r.points.size(), 2u);
    EXPECT_EQ(r.points[0].record, r.points[1].record);  // one shot, two returns, one time
    EXPECT_FLOAT_EQ(r.points[1].x, 1.5f);

    p = header(7);
    for (int k = 0; k < 3; ++k) cartesian(p, 1000 * (k + 1), 0, 0, 10, uint8_t(k << 4));
    r = parse(p);
    ASSERT_EQ(r.points.size(), 3u);
    EXPECT_FLOAT_EQ(r.points[2].x, 3.0f);
    EXPECT_EQ(r.points[2].tag, 0x20);

    // Dual and triple spherical: one direction, then (depth, reflectivity, tag) per return.
    p = header(5);
    put<uint16_t>(p, 9000), put<uint16_t>(p, 0);
    put<uint32_t>(p, 1000), p.push_back(1), p.push_back(0);
    put<uint32_t>(p, 2000), p.push_back(2), p.push_back(0x10);
    r = parse(p);
    ASSERT_EQ(r.points.size(), 2u);
    EXPECT_NEAR(r.points[1].x, 2, 1e-6);
    EXPECT_EQ(r.points[1].reflectivity, 2);

    p = header(8);
    put<uint16_t>(p, 9000), put<uint16_t>(p, 18000);
    for (int k = 1; k <= 3; ++k) put<uint32_t>(p, 1000 * k), p.push_back(k), p.push_back(0);
    r = parse(p);
    ASSERT_EQ(r.points.size(), 3u);
    EXPECT_NEAR(r.points[2].x, -3, 1e-6);  // azimuth 180°
}

TEST(LivoxData, ImuType6InG) {
    auto p = header(6);
    for (float v : {0.1f, -0.2f, 0.3f, 0.0f, 0.0f, 1.0f}) put(p, v);
    const auto r = parse(p);
    ASSERT_EQ(r.error, PacketError::None);
    EXPECT_EQ(p.size(), 42u);
    EXPECT_FLOAT_EQ(r.imu.gyro[1], -0.2f);
    EXPECT_FLOAT_EQ(r.imu.accelG[2], 1.0f);
    EXPECT_TRUE(r.points.empty());
}

TEST(LivoxData, MalformedPacketsAreRefused) {
    EXPECT_EQ(parse(std::vector<uint8_t>(17)).error, PacketError::TooShort);
    auto p = header(9);
    p.resize(18 + 14);
    EXPECT_EQ(parse(p).error, PacketError::UnknownDataType);
    p = header(2);
    p.resize(18 + 13);  // not a whole record
    EXPECT_EQ(parse(p).error, PacketError::BadLength);
    EXPECT_EQ(parse(header(2)).error, PacketError::BadLength);  // no records at all
    p = header(6);
    p.resize(18 + 48);  // two IMU records: never sent
    EXPECT_EQ(parse(p).error, PacketError::BadLength);
}

TEST(LivoxTime, TimestampTypesDecode) {
    PacketHeader h;
    int64_t ns = 0;
    h.timestampType = TimestampType::Ptp;
    encodeU64Timestamp(1'797'000'000'123'456'789ull, h.timestamp);
    ASSERT_TRUE(deviceTimeNs(h, ns));
    EXPECT_EQ(ns, 1'797'000'000'123'456'789);

    // GPS: year-2000, month, day, hour, then microseconds since the start of that hour.
    h.timestampType = TimestampType::Gps;
    h.timestamp = {26, 12, 13, 13, 0, 0, 0, 0};
    const uint32_t micros = 25u * 60 * 1'000'000 + 1'500'000;  // 13:25:01.5
    std::memcpy(&h.timestamp[4], &micros, 4);
    ASSERT_TRUE(deviceTimeNs(h, ns));
    EXPECT_EQ(ns, 1'797'168'301'500'000'000);  // 2026-12-13T13:25:01.5Z
    std::array<uint8_t, 8> encoded{};
    encodeUtcTimestamp(ns, encoded);
    EXPECT_EQ(encoded, h.timestamp);
    h.timestamp[1] = 13;  // month 13
    EXPECT_FALSE(deviceTimeNs(h, ns));
}

TEST(LivoxTime, PpsCounterWrapsOntoWholeSeconds) {
    DeviceClock clock(std::make_shared<sync::MinDelayClock>());
    const int64_t second = 1'797'168'301'000'000'000;
    // Received 2 ms after measurement; the counter restarts at each PPS edge.
    auto t = clock.toRig(TimestampType::Pps, 999'000'000,
                         core::Stamp::fromNanoseconds(second + 999'000'000 + 2'000'000));
    EXPECT_EQ(t->nanoseconds(), second + 999'000'000);
    t = clock.toRig(TimestampType::Pps, 1'000'000,
                    core::Stamp::fromNanoseconds(second + 1'001'000'000 + 2'000'000));
    EXPECT_EQ(t->nanoseconds(), second + 1'001'000'000);
    EXPECT_EQ(clock.ppsWraps(), 1u);
    // A PPS counter never runs past its second; a huge one is a malformed packet (found by
    // fuzzing).
    EXPECT_FALSE(clock.toRig(TimestampType::Pps, INT64_MAX, core::Stamp::fromNanoseconds(second))
                     .has_value());
    EXPECT_FALSE(clock.toRig(TimestampType::NoSync, INT64_MAX, core::Stamp::fromNanoseconds(second))
                     .has_value());
}

TEST(LivoxTime, NoSyncUsesTheLeastDelayedOffset) {
    DeviceClock clock(std::make_shared<sync::MinDelayClock>());
    const int64_t base = 1'797'168'301'000'000'000;
    // Device time 10 s after power-up; transport delays 5 ms, then 1 ms, then 3 ms.
    clock.toRig(TimestampType::NoSync, 10'000'000'000,
                core::Stamp::fromNanoseconds(base + 5'000'000));
    clock.toRig(TimestampType::NoSync, 10'100'000'000,
                core::Stamp::fromNanoseconds(base + 100'000'000 + 1'000'000));
    const auto t = clock.toRig(TimestampType::NoSync, 10'200'000'000,
                               core::Stamp::fromNanoseconds(base + 203'000'000));
    EXPECT_EQ(t->nanoseconds(), base + 200'000'000 + 1'000'000);
}

TEST(LivoxLoss, GapsOverOnePointEightPeriodsCountAsLost) {
    PacketGapDetector gaps(400'000);
    core::Stamp t = core::Stamp::fromNanoseconds(1'000'000'000);
    EXPECT_EQ(gaps.observe(t), 0u);
    EXPECT_EQ(gaps.observe(t += std::chrono::nanoseconds(400'000)), 0u);
    EXPECT_EQ(gaps.observe(t += std::chrono::nanoseconds(700'000)), 0u);    // 1.75 periods: jitter
    EXPECT_EQ(gaps.observe(t += std::chrono::nanoseconds(1'200'000)), 2u);  // 3 periods: 2 missing
    // A jump of the device clock by hours is a re-sync, not billions of lost packets (found by
    // fuzzing).
    EXPECT_EQ(gaps.observe(t += std::chrono::hours(5000)), 0u);
    EXPECT_EQ(gaps.observe(t += std::chrono::nanoseconds(400'000)), 0u);
}

TEST(ScanAssembler, CutsScansOnTheRigClockWithPerPointOffsets) {
    ScanAssembler assembler(std::chrono::milliseconds(100), "livox_frame", 6);
    std::vector<std::shared_ptr<core::PointCloud>> done;
    std::vector<PacketPoint> points(96);
    for (uint16_t i = 0; i < 96; ++i) points[i].record = i, points[i].x = 1;
    const int64_t start = 1'797'168'301'050'000'000;  // half way through a 100 ms window
    for (int k = 0; k < 250; ++k) {
        assembler.addPacket(core::Stamp::fromNanoseconds(start + k * 400'032), points, 4167,
                            k == 100 ? 3 : 0, done);
    }
    ASSERT_GE(done.size(), 1u);
    const auto& first = *done[0];
    EXPECT_EQ(first.header.stamp.nanoseconds(), start);  // the first point's time
    EXPECT_EQ(first.points.front().offsetNs, 0u);
    EXPECT_LT(first.points.back().offsetNs, 50'000'000u);  // the window ends at the 100 ms mark
    EXPECT_EQ(first.points[7].line, 1);                    // record 7 is laser 7 mod 6
    ASSERT_EQ(done.size(), 1u);
    // The scan in progress starts with the first point at or after the 100 ms boundary.
    const auto rest = assembler.flush();
    ASSERT_TRUE(rest);
    const int64_t boundary = 1'797'168'301'100'000'000;
    EXPECT_GE(rest->header.stamp.nanoseconds(), boundary);
    EXPECT_LT(rest->header.stamp.nanoseconds(), boundary + 4167);
    EXPECT_EQ(first.points.size() + rest->points.size(), 250u * 96u);  // nothing lost or doubled
    EXPECT_EQ(first.lostPackets + rest->lostPackets, 3u);
    EXPECT_EQ(assembler.flush(), nullptr);
}

TEST(ScanAssembler, AHoleAcrossAScanBoundaryIsCountedInTheScansThatLostThePoints) {
    ScanAssembler assembler(std::chrono::milliseconds(100), "livox_frame", 6);
    std::vector<std::shared_ptr<core::PointCloud>> done;
    std::vector<PacketPoint> points(96);
    for (uint16_t i = 0; i < 96; ++i) points[i].record = i, points[i].x = 1;
    const int64_t start = 1'797'168'301'050'000'000;  // the window ends 50 ms (125 packets) later
    for (int k = 0; k < 250; ++k) {
        if (k >= 123 && k < 128)
            continue;  // packets 123 and 124 fall before the boundary, 125-127 after
        assembler.addPacket(core::Stamp::fromNanoseconds(start + k * 400'032), points, 4167,
                            k == 128 ? 5 : 0, done);
    }
    ASSERT_EQ(done.size(), 1u);
    const auto rest = assembler.flush();
    ASSERT_TRUE(rest);
    EXPECT_EQ(done[0]->lostPackets, 2u);
    EXPECT_EQ(done[0]->points.size(), 123u * 96u);
    EXPECT_EQ(rest->lostPackets, 3u);
    EXPECT_EQ(rest->points.size(), (250u - 128u) * 96u);
}

}  // namespace livgm::drivers::livox
