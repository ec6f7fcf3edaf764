// Our CDR encoder against bytes produced by the reference serializer
// (tests/interop/make_cdr_golden.mjs, re-checked against the oracle by ctest's cdr_golden_oracle).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "livgm/recorder/ros2_encoding.hpp"

namespace livgm::recorder {
namespace {

std::vector<uint8_t> golden(const std::string& name) {
    std::ifstream in(LIVGM_SOURCE_DIR "/tests/unit/recorder/golden/" + name + ".hex");
    EXPECT_TRUE(in) << "missing golden file " << name;
    std::string hex;
    in >> hex;
    std::vector<uint8_t> bytes;
    for (size_t i = 0; i + 1 < hex.size(); i += 2)
        bytes.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
    return bytes;
}

core::Header header(const char* frame) {
    core::Header h;
    h.stamp = core::Stamp::fromNanoseconds(1'700'000'000'123'456'789);
    h.frameId = frame;
    return h;
}

}  // namespace

TEST(CdrGolden, Imu) {
    core::Imu imu;
    imu.header = header("livox_imu");
    imu.angularVelocity = {0.1, -0.2, 0.3};
    imu.linearAcceleration = {1, 2, 9.81};
    imu.angularVelocityCovariance = {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01};
    imu.linearAccelerationCovariance = {0.02, 0, 0, 0, 0.02, 0, 0, 0, 0.02};
    const auto bytes = encodeCdr(imu);
    EXPECT_EQ(bytes, golden("imu"));
    EXPECT_EQ(bytes.size(), 324u);
}

TEST(CdrGolden, PointCloud2) {
    core::PointCloud cloud;
    cloud.header = header("livox_frame");
    cloud.points = {{1.5f, -2.25f, 0.5f, 100, 0, 3, 0}, {10, 20, -3, 7, 16, 5, 4167}};
    EXPECT_EQ(encodeCdr(cloud), golden("point_cloud2"));
}

TEST(CdrGolden, Image) {
    core::Image image;
    image.header = header("camera");
    image.width = 4, image.height = 2, image.step = 4;
    image.encoding = "bayer_rggb8";
    image.data = {0, 1, 2, 3, 4, 5, 6, 7};
    EXPECT_EQ(encodeCdr(image), golden("image"));
    // The pieces the log writer appends: the pixels are the image's own, after the rest.
    const core::Payload payload = std::make_shared<const core::Image>(image);  // the tail's
    const auto pieces = encodeCdrPieces(payload);
    std::vector<uint8_t> joined = pieces.head;
    joined.insert(joined.end(), pieces.tail.begin(), pieces.tail.end());
    EXPECT_EQ(joined, golden("image"));
    EXPECT_EQ(pieces.tail.size(), 8u);
}

TEST(CdrGolden, CompressedImage) {
    core::CompressedImage image;
    image.header = header("camera");
    image.format = "jpeg";
    image.data = {1, 2, 3};
    EXPECT_EQ(encodeCdr(image), golden("compressed_image"));
    const core::Payload payload = std::make_shared<const core::CompressedImage>(image);
    const auto pieces = encodeCdrPieces(payload);
    std::vector<uint8_t> joined = pieces.head;
    joined.insert(joined.end(), pieces.tail.begin(), pieces.tail.end());
    EXPECT_EQ(joined, golden("compressed_image"));
    EXPECT_EQ(pieces.tail.size(), 3u);
    // Anything else is one piece.
    const auto imu = encodeCdrPieces(std::make_shared<const core::Imu>());
    EXPECT_TRUE(imu.tail.empty());
    EXPECT_EQ(imu.head, encodeCdr(core::Imu{}));
}

TEST(CdrGolden, CameraInfo) {
    core::CameraInfo info;
    info.header = header("camera");
    info.width = 640, info.height = 512;
    info.distortionModel = "plumb_bob";
    info.d = {0.1, -0.05, 0.001, 0.002, 0};
    info.k = {400, 0, 320, 0, 400, 256, 0, 0, 1};
    info.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info.p = {400, 0, 320, 0, 0, 400, 256, 0, 0, 0, 1, 0};
    EXPECT_EQ(encodeCdr(info), golden("camera_info"));
}

core::LidarStatus goldenStatus() {
    core::LidarStatus s;
    s.header = header("livox_frame");
    s.device = "3JEDJ0000000001";
    s.connected = true;
    s.workState = 1;
    s.statusWord = 0x8200;
    s.temperature = 1, s.motor = 2, s.dirty = 1;
    s.ppsOk = true, s.fanWarning = true;
    s.timeSyncSource = 2, s.systemStatus = 1, s.timestampType = 3;
    s.lastDeviceTimeNs = -5;
    s.packets = 25000, s.points = 2400000, s.lostPackets = 3, s.strangerDatagrams = 4, s.malformedDatagrams = 5;
    s.reconnects = 1;
    return s;
}

TEST(CdrGolden, LidarStatus) { EXPECT_EQ(encodeCdr(goldenStatus()), golden("lidar_status")); }

core::CameraStatus goldenCameraStatus() {
    core::CameraStatus s;
    s.header = header("camera");
    s.device = "Hikrobot MV-CA013-21UC 00K12345678";
    s.connected = true;
    s.triggerMode = "line0";
    s.frames = 3000, s.completed = 3002, s.failures = 2, s.underruns = 1, s.missingFrames = 4;
    s.timeouts = 1;
    s.missingPacketFrames = 1, s.missingPackets = 17, s.resentPackets = 16, s.reconnects = 1;
    s.lastFrameId = 2999, s.lastDeviceTimeNs = 123456789012, s.lastReceiveTimeNs = 1700000000123456789;
    s.clockOffsetNs = -42, s.temperatureC = 41.5;
    s.resendRequests = 18;
    return s;
}

TEST(CdrGolden, CameraStatus) {
    EXPECT_EQ(encodeCdr(goldenCameraStatus()), golden("camera_status"));
    const auto bytes = encodeCdr(goldenCameraStatus());
    const auto back = decodeCameraStatus(bytes);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->device, goldenCameraStatus().device);
    EXPECT_EQ(back->triggerMode, "line0");
    EXPECT_EQ(back->resentPackets, 16u);
    EXPECT_EQ(back->clockOffsetNs, -42);
    EXPECT_EQ(back->temperatureC, 41.5);
    EXPECT_EQ(back->resendRequests, 18u);
    // A log from before resend_requests ends at last_error, within the 8 bytes of padding and
    // the u64 before the end: it still decodes, with no requests; anything shorter does not.
    size_t oldEnd = 0;
    while (oldEnd < bytes.size() && !decodeCameraStatus(std::span(bytes).first(oldEnd))) ++oldEnd;
    EXPECT_GT(oldEnd + 16, bytes.size());
    EXPECT_LE(oldEnd + 8, bytes.size());
    for (size_t n = oldEnd; n < bytes.size(); ++n) {
        const auto cut = decodeCameraStatus(std::span(bytes).first(n));
        ASSERT_TRUE(cut.has_value()) << n;
        EXPECT_EQ(cut->resendRequests, 0u) << n;
        EXPECT_EQ(cut->resentPackets, 16u) << n;
    }
}

TEST(CdrGolden, ImuStatus) {
    core::ImuStatus s;
    s.header = header("imu");
    s.device = "can0 mm7.10", s.connected = true, s.busState = "error-passive";
    s.samples = 6000, s.frames = 18003, s.incompleteSamples = 2, s.wrongLengthFrames = 1, s.unknownFrames = 3;
    s.zeroSamples = 4, s.flaggedSamples = 5, s.errorFrames = 6, s.busOffs = 1, s.restarts = 1, s.overflows = 7;
    s.lostLinks = 2, s.lastStatusBits = 4, s.temperatureC = 36.5, s.lastReceiveTimeNs = 1700000000123456789;
    s.lastError = "can0: bus-off";
    const auto bytes = encodeCdr(s);
    EXPECT_EQ(bytes, golden("imu_status"));
    const auto back = decodeImuStatus(bytes);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->busState, "error-passive");
    EXPECT_EQ(back->lostLinks, 2u);
    EXPECT_EQ(back->temperatureC, 36.5);
    EXPECT_EQ(back->lastError, s.lastError);
    for (size_t n = 0; n < bytes.size(); n += 7) {
        EXPECT_FALSE(decodeImuStatus(std::span(bytes).first(n)).has_value()) << n;
    }
}

TEST(CdrGolden, FrameInfo) {
    core::FrameInfo info;
    info.header = header("camera");
    info.frameId = 65001, info.deviceTimeNs = 123456789012, info.firstPacketTimeNs = 1700000000131456789;
    info.clockOffsetNs = 1699999876543210987;
    info.triggerMatched = true, info.triggerSequence = 4242;
    const auto bytes = encodeCdr(info);
    EXPECT_EQ(bytes, golden("frame_info"));
    const auto back = decodeFrameInfo(bytes);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->frameId, 65001u);
    EXPECT_EQ(back->clockOffsetNs, 1699999876543210987);
    EXPECT_TRUE(back->triggerMatched);
    EXPECT_EQ(back->triggerSequence, 4242u);
    // A log written before the trigger fields existed still reads, without a match.
    const auto old = decodeFrameInfo(std::span(bytes).first(bytes.size() - 8));
    ASSERT_TRUE(old.has_value());
    EXPECT_FALSE(old->triggerMatched);
    EXPECT_FALSE(decodeFrameInfo(std::span(bytes).first(bytes.size() - 9)).has_value());
}

TEST(CdrGolden, TriggerEvent) {
    core::TriggerEvent e;
    e.header = header("camera_trigger");
    e.line = "camera_trigger", e.edge = 1, e.sequence = 77, e.rawTimeNs = 1700000000100000000, e.generated = true;
    const auto bytes = encodeCdr(e);
    EXPECT_EQ(bytes, golden("trigger_event"));
    const auto back = decodeTriggerEvent(bytes);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->line, "camera_trigger");
    EXPECT_EQ(back->sequence, 77u);
    EXPECT_EQ(back->rawTimeNs, 1700000000100000000);
    EXPECT_TRUE(back->generated);
    for (size_t n = 0; n < bytes.size(); n += 5) EXPECT_FALSE(decodeTriggerEvent(std::span(bytes).first(n))) << n;
}

TEST(CdrGolden, SyncStatus) {
    core::SyncStatus s;
    s.header = header("sync");
    s.clocks.push_back({"lidar/avia", true, 1699999990123456789, 9876543210, 49.75, 812.5, 250000, 1, 0});
    s.clocks.push_back({"gpio/gpiochip0", false, 0, 0, 0, -1, 0, 0, 2});
    s.realtimePriority = true, s.triggerEdges = 36000, s.ppsEdges = 1200, s.nmeaSentences = 1199, s.missedEdges = 3;
    s.lastLatenessNs = 41000, s.maxLatenessNs = -7, s.capturedEdges = 35999;
    s.framesMatched = 35990, s.framesUnmatched = 9;
    s.ptpEnabled = true, s.ptpReachable = true, s.ptpPortState = "MASTER", s.ptpMasterPresent = true;
    s.ptpOffsetNs = -250, s.ptpPathDelayNs = 2880;
    const auto bytes = encodeCdr(s);
    EXPECT_EQ(bytes, golden("sync_status"));
    const auto back = decodeSyncStatus(bytes);
    ASSERT_TRUE(back.has_value());
    ASSERT_EQ(back->clocks.size(), 2u);
    EXPECT_EQ(back->clocks[0].name, "lidar/avia");
    EXPECT_EQ(back->clocks[0].driftPpm, 49.75);
    EXPECT_EQ(back->clocks[1].uncertaintyNs, -1);
    EXPECT_EQ(back->framesUnmatched, 9u);
    EXPECT_EQ(back->ptpPortState, "MASTER");
    EXPECT_EQ(back->ptpPathDelayNs, 2880);
    for (size_t n = 0; n < bytes.size(); n += 7) EXPECT_FALSE(decodeSyncStatus(std::span(bytes).first(n))) << n;
}

TEST(CdrGolden, ScanInfo) {
    core::ScanInfo info;
    info.header = header("livox_frame");
    info.points = 23998, info.packets = 250, info.lostPackets = 2;
    EXPECT_EQ(encodeCdr(info), golden("scan_info"));
}

TEST(CdrDecode, LidarStatusReadsBackWhatWasWritten) {
    const auto bytes = encodeCdr(goldenStatus());
    const auto back = decodeLidarStatus(bytes);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->device, "3JEDJ0000000001");
    EXPECT_EQ(back->header.stamp, goldenStatus().header.stamp);
    EXPECT_EQ(back->header.frameId, "livox_frame");
    EXPECT_EQ(back->motor, 2);
    EXPECT_TRUE(back->fanWarning);
    EXPECT_EQ(back->lastDeviceTimeNs, -5);
    EXPECT_EQ(back->reconnects, 1u);
    // Truncated or foreign payloads are refused, never read past their end.
    for (size_t n = 0; n < bytes.size(); n += 7) {
        EXPECT_FALSE(decodeLidarStatus(std::span(bytes).first(n)).has_value()) << n;
    }
}

TEST(Ros2Schemas, NameTheirDependenciesAsTheFieldsReferenceThem) {
    // Foxglove's parser rejects "MSG: std_msgs/msg/Header" for a field typed std_msgs/Header.
    const auto& text = ros2SchemaOf(std::make_shared<const core::Imu>()).text;
    EXPECT_NE(text.find("\n" + std::string(80, '=') + "\nMSG: std_msgs/Header\n"),
              std::string::npos);
    EXPECT_EQ(text.find("MSG: std_msgs/msg/"), std::string::npos);
    EXPECT_EQ(ros2SchemaOf(std::make_shared<const core::PointCloud>()).name,
              "sensor_msgs/msg/PointCloud2");
}

}  // namespace livgm::recorder
