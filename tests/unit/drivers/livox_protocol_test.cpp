// Livox SDK 1 framing and commands against the vectors of shared/notes/livox-sdk1-protocol.md
// (frames captured from the vendor SDK or quoted from its users).
#include <gtest/gtest.h>

#include <sstream>

#include "../../../drivers/livox/commands.hpp"
#include "../../../drivers/livox/control_frame.hpp"
#include "../../../drivers/livox/livox_crc.hpp"
#include "../../../drivers/livox/status_word.hpp"

namespace livgm::drivers::livox {
namespace {

std::vector<uint8_t> hex(const std::string& text) {
    std::vector<uint8_t> bytes;
    std::istringstream in(text);
    std::string byte;
    while (in >> byte) bytes.push_back(static_cast<uint8_t>(std::stoi(byte, nullptr, 16)));
    return bytes;
}

struct Vector {
    const char* what;
    const char* bytes;
    FrameType type;
    uint16_t sequence;
    uint8_t set, id;
    const char* payload;
};

// The broadcast below has a 16-byte code field ("3JEDJ0000000001" and its NUL), as the length
// 0x22 and the CRC32 say; the hex in the notes carries one '30' too many.
const Vector kVectors[] = {
    {"return mode", "AA 01 10 00 00 00 00 B8 09 01 06 00 01 B5 A0 43", FrameType::Command, 0, 1, 6, "00"},
    {"handshake", "aa 01 19 00 01 02 00 b0 31 00 01 7f 00 00 01 c1 da cd d8 c1 da 39 89 65 a8", FrameType::Ack, 2, 0,
     1, "7f 00 00 01 c1 da cd d8 c1 da"},
    {"device info", "aa 01 0f 00 00 03 00 6c fd 00 02 da e4 56 36", FrameType::Command, 3, 0, 2, ""},
    {"heartbeat", "aa 01 0f 00 00 05 00 bc a9 00 03 a4 08 e9 da", FrameType::Command, 5, 0, 3, ""},
    {"start sampling", "aa 01 10 00 00 06 00 68 5d 00 04 01 b4 5f 19 a9", FrameType::Command, 6, 0, 4, "01"},
    {"broadcast",
     "aa 01 22 00 02 00 00 59 7e 00 00 33 4a 45 44 4a 30 30 30 30 30 30 30 30 30 31 00 07 00 00 db 0c ed f0",
     FrameType::Message, 0, 0, 0, "33 4a 45 44 4a 30 30 30 30 30 30 30 30 30 31 00 07 00 00"},
};

}  // namespace

TEST(LivoxFrames, TheVendorsFramesParse) {
    for (const auto& v : kVectors) {
        ControlFrame f;
        ASSERT_EQ(parseFrame(hex(v.bytes), f), FrameError::None) << v.what;
        EXPECT_EQ(f.type, v.type) << v.what;
        EXPECT_EQ(f.sequence, v.sequence) << v.what;
        EXPECT_EQ(f.commandSet, v.set) << v.what;
        EXPECT_EQ(f.commandId, v.id) << v.what;
        EXPECT_EQ(f.payload, hex(v.payload)) << v.what;
    }
}

TEST(LivoxFrames, OurFramesAreTheVendorsBytes) {
    for (const auto& v : kVectors) {
        const ControlFrame f{v.type, v.sequence, v.set, v.id, hex(v.payload)};
        EXPECT_EQ(encodeFrame(f), hex(v.bytes)) << v.what;
    }
}

TEST(LivoxCrc, HeaderCrcOverItselfIsZero) {
    // The property the vendor's stream parser relies on.
    const auto frame = hex(kVectors[3].bytes);
    EXPECT_EQ(crc16(std::span(frame).first(9)), 0);
    EXPECT_EQ(crc16(std::span(frame).first(7)), 0xA9BC);
    EXPECT_EQ(crc32(std::span(frame).first(11)), 0xDAE908A4u);
}

TEST(LivoxFrames, DamageIsNamed) {
    const auto good = hex(kVectors[4].bytes);
    ControlFrame f;
    EXPECT_EQ(parseFrame(std::span(good).first(10), f), FrameError::TooShort);
    auto bad = good;
    bad[0] = 0xAB;
    EXPECT_EQ(parseFrame(bad, f), FrameError::BadStart);
    bad = good, bad[5] ^= 1;
    EXPECT_EQ(parseFrame(bad, f), FrameError::BadHeaderCrc);
    bad = good, bad[11] ^= 1;
    EXPECT_EQ(parseFrame(bad, f), FrameError::BadFrameCrc);
    bad = good, bad.push_back(0);
    EXPECT_EQ(parseFrame(bad, f), FrameError::BadLength);
    ControlFrame weird{static_cast<FrameType>(7), 1, 0, 3, {}};
    EXPECT_EQ(parseFrame(encodeFrame(weird), f), FrameError::BadType);
}

TEST(LivoxCommands, PayloadsRoundTrip) {
    const auto b = decodeBroadcast(encodeBroadcast({"3JEDJ0000000001", 7}));
    ASSERT_TRUE(b);
    EXPECT_EQ(b->broadcastCode, "3JEDJ0000000001");
    EXPECT_EQ(b->deviceType, 7);
    EXPECT_FALSE(decodeBroadcast(std::vector<uint8_t>(18)).has_value());

    const auto h = decodeHandshake(hex(kVectors[1].payload));
    ASSERT_TRUE(h);
    EXPECT_EQ(h->hostIp, (std::array<uint8_t, 4>{127, 0, 0, 1}));
    EXPECT_EQ(h->dataPort, 56001);
    EXPECT_EQ(h->commandPort, 55501);
    EXPECT_EQ(h->imuPort, 56001);
    EXPECT_EQ(encodeHandshake(*h), hex(kVectors[1].payload));

    const auto beat = decodeHeartbeatAck(encodeHeartbeatAck({0, WorkState::Normal, 0, 0x8200}));
    ASSERT_TRUE(beat);
    EXPECT_EQ(beat->state, WorkState::Normal);
    EXPECT_EQ(beat->progressOrStatus, 0x8200u);
    // The vendor SDK reads 7 bytes without looking; a short or nonsensical reply is refused.
    EXPECT_FALSE(decodeHeartbeatAck(std::vector<uint8_t>{0, 1, 0}).has_value());
    EXPECT_FALSE(decodeHeartbeatAck(std::vector<uint8_t>{0, 9, 0, 0, 0, 0, 0}).has_value());
}

TEST(LivoxStatusWord, DecodesEveryField) {
    // 0x8200, seen next to GPS timestamps in a vendor issue: PPS OK, synced to GPS.
    const StatusWord gps = StatusWord::decode(0x8200);
    EXPECT_TRUE(gps.ppsOk);
    EXPECT_EQ(gps.timeSync, TimeSyncSource::Gps);
    EXPECT_EQ(gps.system, 0);
    EXPECT_EQ(gps.encode(), 0x8200u);

    StatusWord all;
    all.temperature = 2, all.voltage = 1, all.motor = 2, all.dirty = 1, all.firmwareError = true;
    all.endOfLife = true, all.fanWarning = true, all.selfHeating = true, all.ptpOk = true;
    all.timeSync = TimeSyncSource::Abnormal, all.system = 2;
    const StatusWord back = StatusWord::decode(all.encode());
    EXPECT_EQ(back.temperature, 2);
    EXPECT_EQ(back.voltage, 1);
    EXPECT_EQ(back.motor, 2);
    EXPECT_EQ(back.dirty, 1);
    EXPECT_TRUE(back.firmwareError && back.endOfLife && back.fanWarning && back.selfHeating && back.ptpOk);
    EXPECT_FALSE(back.ppsOk);
    EXPECT_EQ(back.timeSync, TimeSyncSource::Abnormal);
    EXPECT_EQ(back.system, 2);
    EXPECT_EQ(all.encode() >> 30, 2u);
}

}  // namespace livgm::drivers::livox
