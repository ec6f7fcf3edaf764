// SPDX-License-Identifier: MIT
#include "data_packet.hpp"

#include "little_endian.hpp"

#include <cmath>
#include <cstring>
#include <ctime>

namespace livgm::drivers::livox {
namespace {

template <typename T>
T read(const uint8_t* p) { return readLittleEndian<T>(p); }

constexpr float kMm = 0.001f;
constexpr double kCentiDegree = M_PI / 18000.0;

void cartesian(const uint8_t* r, uint16_t record, std::vector<PacketPoint>& out, bool extended) {
    const int32_t x = read<int32_t>(r), y = read<int32_t>(r + 4), z = read<int32_t>(r + 8);
    if (x == 0 && y == 0 && z == 0) return;  // no echo
    out.push_back({x * kMm, y * kMm, z * kMm, r[12], extended ? r[13] : uint8_t{0}, record});
}

void spherical(uint32_t depthMm, uint16_t theta, uint16_t phi, uint8_t reflectivity, uint8_t tag, uint16_t record,
               std::vector<PacketPoint>& out) {
    if (depthMm == 0) return;
    const double d = depthMm * 1e-3, t = theta * kCentiDegree, p = phi * kCentiDegree;
    out.push_back({static_cast<float>(d * std::sin(t) * std::cos(p)), static_cast<float>(d * std::sin(t) * std::sin(p)),
                   static_cast<float>(d * std::cos(t)), reflectivity, tag, record});
}

}  // namespace

size_t recordSize(uint8_t type) {
    static constexpr size_t kSizes[] = {13, 9, 14, 10, 28, 16, 24, 42, 22};
    return type < 9 ? kSizes[type] : 0;
}

int returnsPerRecord(uint8_t type) {
    static constexpr int kReturns[] = {1, 1, 1, 1, 2, 2, 0, 3, 3};
    return type < 9 ? kReturns[type] : 0;
}

int recordsPerPacket(uint8_t type) {
    static constexpr int kRecords[] = {100, 100, 96, 96, 48, 48, 1, 30, 30};
    return type < 9 ? kRecords[type] : 0;
}

const char* toString(PacketError error) {
    switch (error) {
        case PacketError::None: return "ok";
        case PacketError::TooShort: return "shorter than the 18-byte packet header";
        case PacketError::UnknownDataType: return "unknown data type";
        case PacketError::BadLength: return "length is not a whole number of records";
    }
    return "unknown";
}

PacketError parseDataPacket(std::span<const uint8_t> d, PacketHeader& h, std::vector<PacketPoint>& points,
                            ImuRecord& imu) {
    points.clear();
    if (d.size() < kPacketHeaderSize) return PacketError::TooShort;
    h.version = d[0];
    h.slot = d[1];
    h.id = d[2];
    h.statusWord = read<uint32_t>(&d[4]);
    h.timestampType = static_cast<TimestampType>(d[8]);
    h.dataType = d[9];
    std::memcpy(h.timestamp.data(), &d[10], 8);
    const size_t size = recordSize(h.dataType);
    if (size == 0) return PacketError::UnknownDataType;
    const size_t body = d.size() - kPacketHeaderSize;
    if (body == 0 || body % size != 0) return PacketError::BadLength;
    const size_t count = body / size;
    const uint8_t* r = &d[kPacketHeaderSize];
    if (h.dataType == static_cast<uint8_t>(DataType::Imu)) {
        if (count != 1) return PacketError::BadLength;
        for (int i = 0; i < 3; ++i) imu.gyro[i] = read<float>(r + 4 * i), imu.accelG[i] = read<float>(r + 12 + 4 * i);
        return PacketError::None;
    }
    points.reserve(count * returnsPerRecord(h.dataType));
    for (size_t i = 0; i < count; ++i, r += size) {
        const auto record = static_cast<uint16_t>(i);
        switch (static_cast<DataType>(h.dataType)) {
            case DataType::Cartesian: cartesian(r, record, points, false); break;
            case DataType::ExtendedCartesian: cartesian(r, record, points, true); break;
            case DataType::DualCartesian:
            case DataType::TripleCartesian:
                for (int k = 0; k < returnsPerRecord(h.dataType); ++k) cartesian(r + 14 * k, record, points, true);
                break;
            case DataType::Spherical:
                spherical(read<uint32_t>(r), read<uint16_t>(r + 4), read<uint16_t>(r + 6), r[8], 0, record, points);
                break;
            case DataType::ExtendedSpherical:
                spherical(read<uint32_t>(r), read<uint16_t>(r + 4), read<uint16_t>(r + 6), r[8], r[9], record, points);
                break;
            case DataType::DualSpherical:
            case DataType::TripleSpherical:
                // One direction, then (depth u32, reflectivity, tag) per return.
                for (int k = 0; k < returnsPerRecord(h.dataType); ++k) {
                    const uint8_t* e = r + 4 + 6 * k;
                    spherical(read<uint32_t>(e), read<uint16_t>(r), read<uint16_t>(r + 2), e[4], e[5], record, points);
                }
                break;
            case DataType::Imu: break;
        }
    }
    return PacketError::None;
}

bool deviceTimeNs(const PacketHeader& h, int64_t& ns) {
    if (h.timestampType != TimestampType::Gps) {
        ns = static_cast<int64_t>(read<uint64_t>(h.timestamp.data()));
        return ns >= 0;
    }
    const auto utc = decodeUtcTime(h.timestamp);
    if (!utc) return false;
    ns = *utc;
    return true;
}

std::optional<int64_t> decodeUtcTime(std::span<const uint8_t, 8> t) {
    const uint32_t micros = read<uint32_t>(&t[4]);
    if (t[1] < 1 || t[1] > 12 || t[2] < 1 || t[2] > 31 || t[3] > 23 || micros >= 3'600'000'000u)
        return std::nullopt;
    tm utc{};
    utc.tm_year = 100 + t[0];
    utc.tm_mon = t[1] - 1;
    utc.tm_mday = t[2];
    utc.tm_hour = t[3];
    return static_cast<int64_t>(timegm(&utc)) * 1'000'000'000 + static_cast<int64_t>(micros) * 1000;
}

void encodePacketHeader(const PacketHeader& h, std::vector<uint8_t>& out) {
    out.push_back(h.version);
    out.push_back(h.slot);
    out.push_back(h.id);
    out.push_back(0);
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(h.statusWord >> (8 * i)));
    out.push_back(static_cast<uint8_t>(h.timestampType));
    out.push_back(h.dataType);
    out.insert(out.end(), h.timestamp.begin(), h.timestamp.end());
}

void encodeU64Timestamp(uint64_t ns, std::array<uint8_t, 8>& raw) { std::memcpy(raw.data(), &ns, 8); }

void encodeUtcTimestamp(int64_t utcNs, std::array<uint8_t, 8>& raw) {
    const time_t seconds = static_cast<time_t>(utcNs / 1'000'000'000);
    tm utc{};
    gmtime_r(&seconds, &utc);
    raw[0] = static_cast<uint8_t>(utc.tm_year - 100);
    raw[1] = static_cast<uint8_t>(utc.tm_mon + 1);
    raw[2] = static_cast<uint8_t>(utc.tm_mday);
    raw[3] = static_cast<uint8_t>(utc.tm_hour);
    const auto micros = static_cast<uint32_t>((utcNs % 3'600'000'000'000) / 1000);
    std::memcpy(&raw[4], &micros, 4);
}

}  // namespace livgm::drivers::livox
