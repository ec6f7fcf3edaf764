// SPDX-License-Identifier: MIT
#include "livgm/recorder/ros2_encoding.hpp"

#include <cstring>

#include "cdr_reader.hpp"
#include "cdr_writer.hpp"
#include "ros2_schemas.hpp"

namespace livgm::recorder {
namespace {

void putHeader(CdrWriter& w, const core::Header& h) {
    w.put<int32_t>(h.stamp.rosSeconds());
    w.put<uint32_t>(h.stamp.rosNanoseconds());
    w.string(h.frameId);
}

void putVector3(CdrWriter& w, const core::Vector3& v) { w.put(v.x), w.put(v.y), w.put(v.z); }

struct PointFieldSpec {
    const char* name;
    uint32_t offset;
    uint8_t datatype;  // sensor_msgs/PointField: UINT8=2 UINT32=6 FLOAT32=7
};

constexpr PointFieldSpec kPointFields[] = {
    {"x", 0, 7},    {"y", 4, 7},     {"z", 8, 7},  {"intensity", 12, 7},
    {"tag", 16, 2}, {"line", 17, 2}, {"t", 18, 6},
};

}  // namespace

std::vector<uint8_t> encodeCdr(const core::PointCloud& cloud) {
    const size_t n = cloud.points.size();
    CdrWriter w(n * kPointStep + 256);
    putHeader(w, cloud.header);
    w.put<uint32_t>(1);  // height: unordered cloud
    w.put<uint32_t>(static_cast<uint32_t>(n));
    w.put<uint32_t>(std::size(kPointFields));
    for (const auto& f : kPointFields) {
        w.string(f.name);
        w.put<uint32_t>(f.offset);
        w.put<uint8_t>(f.datatype);
        w.put<uint32_t>(1);
    }
    w.put<uint8_t>(0);  // is_bigendian
    w.put<uint32_t>(kPointStep);
    w.put<uint32_t>(static_cast<uint32_t>(n * kPointStep));
    std::vector<uint8_t> data(n * kPointStep);
    uint8_t* out = data.data();
    for (const auto& p : cloud.points) {
        std::memcpy(out + 0, &p.x, 4);
        std::memcpy(out + 4, &p.y, 4);
        std::memcpy(out + 8, &p.z, 4);
        std::memcpy(out + 12, &p.intensity, 4);
        out[16] = p.tag;
        out[17] = p.line;
        std::memcpy(out + 18, &p.offsetNs, 4);
        out += kPointStep;
    }
    w.byteSequence(data);
    w.put<uint8_t>(1);  // is_dense: the driver never writes invalid points
    return w.take();
}

std::vector<uint8_t> encodeCdr(const core::Imu& imu) {
    CdrWriter w(320);
    putHeader(w, imu.header);
    // No orientation estimate: identity quaternion and covariance[0] = -1, per sensor_msgs/Imu.
    w.put(0.0), w.put(0.0), w.put(0.0), w.put(1.0);
    std::array<double, 9> noOrientation{};
    noOrientation[0] = -1;
    w.fixedArray<double>(noOrientation);
    putVector3(w, imu.angularVelocity);
    w.fixedArray<double>(imu.angularVelocityCovariance);
    putVector3(w, imu.linearAcceleration);
    w.fixedArray<double>(imu.linearAccelerationCovariance);
    return w.take();
}

namespace {

// Everything of an Image up to its pixels, the sequence length included: the pixels follow.
std::vector<uint8_t> beforePixels(const core::Image& image, size_t reserve) {
    CdrWriter w(reserve);
    putHeader(w, image.header);
    w.put<uint32_t>(image.height);
    w.put<uint32_t>(image.width);
    w.string(image.encoding);
    w.put<uint8_t>(0);
    w.put<uint32_t>(image.step);
    w.put<uint32_t>(static_cast<uint32_t>(image.data.size()));
    return w.take();
}

std::vector<uint8_t> beforePixels(const core::CompressedImage& image, size_t reserve) {
    CdrWriter w(reserve);
    putHeader(w, image.header);
    w.string(image.format);
    w.put<uint32_t>(static_cast<uint32_t>(image.data.size()));
    return w.take();
}

template <typename AnImage>
std::vector<uint8_t> withPixels(const AnImage& image) {
    std::vector<uint8_t> out = beforePixels(image, image.data.size() + 128);
    out.insert(out.end(), image.data.begin(), image.data.end());
    return out;
}

}  // namespace

std::vector<uint8_t> encodeCdr(const core::Image& image) { return withPixels(image); }

std::vector<uint8_t> encodeCdr(const core::CompressedImage& image) { return withPixels(image); }

std::vector<uint8_t> encodeCdr(const core::CameraInfo& info) {
    CdrWriter w(400);
    putHeader(w, info.header);
    w.put<uint32_t>(info.height);
    w.put<uint32_t>(info.width);
    w.string(info.distortionModel);
    w.sequence<double>(info.d);
    w.fixedArray<double>(info.k);
    w.fixedArray<double>(info.r);
    w.fixedArray<double>(info.p);
    w.put<uint32_t>(0);                              // binning_x
    w.put<uint32_t>(0);                              // binning_y
    for (int i = 0; i < 4; ++i) w.put<uint32_t>(0);  // roi: the full image
    w.put<uint8_t>(0);                               // do_rectify
    return w.take();
}

std::vector<uint8_t> encodeCdr(const core::LidarStatus& s) {
    CdrWriter w(256);
    putHeader(w, s.header);
    w.string(s.device);
    w.put<uint8_t>(s.connected);
    w.put<uint8_t>(s.workState);
    w.put<uint8_t>(s.initProgress);
    w.put<uint32_t>(s.statusWord);
    for (uint8_t v : {s.temperature, s.voltage, s.motor, s.dirty}) w.put<uint8_t>(v);
    for (bool v : {s.firmwareError, s.ppsOk, s.ptpOk, s.fanWarning, s.selfHeating, s.endOfLife})
        w.put<uint8_t>(v);
    w.put<uint8_t>(s.timeSyncSource);
    w.put<uint8_t>(s.systemStatus);
    w.put<uint8_t>(s.timestampType);
    w.put<int64_t>(s.lastDeviceTimeNs);
    for (uint64_t v : {s.packets, s.points, s.lostPackets, s.strangerDatagrams,
                       s.malformedDatagrams, s.reconnects}) {
        w.put<uint64_t>(v);
    }
    return w.take();
}

// Field order is recorder/msg/CameraStatus.msg's.
std::vector<uint8_t> encodeCdr(const core::CameraStatus& s) {
    CdrWriter w(256);
    putHeader(w, s.header);
    w.string(s.device);
    w.put<uint8_t>(s.connected);
    w.string(s.triggerMode);
    for (uint64_t v : {s.frames, s.completed, s.failures, s.underruns, s.missingFrames, s.timeouts,
                       s.missingPacketFrames, s.aborted, s.sizeMismatches, s.malformed,
                       s.missingPackets, s.resentPackets, s.reconnects}) {
        w.put<uint64_t>(v);
    }
    w.put<uint32_t>(s.lastFrameId);
    w.put<int64_t>(s.lastDeviceTimeNs);
    w.put<int64_t>(s.lastReceiveTimeNs);
    w.put<int64_t>(s.clockOffsetNs);
    w.put<double>(s.temperatureC);
    w.string(s.lastError);
    w.put<uint64_t>(s.resendRequests);
    return w.take();
}

// Field order is recorder/msg/ImuStatus.msg's.
std::vector<uint8_t> encodeCdr(const core::ImuStatus& s) {
    CdrWriter w(256);
    putHeader(w, s.header);
    w.string(s.device);
    w.put<uint8_t>(s.connected);
    w.string(s.busState);
    for (uint64_t v : {s.samples, s.frames, s.incompleteSamples, s.wrongLengthFrames, s.unknownFrames,
                       s.zeroSamples, s.flaggedSamples, s.errorFrames, s.busOffs, s.restarts, s.overflows,
                       s.lostLinks}) {
        w.put<uint64_t>(v);
    }
    w.put<uint8_t>(s.lastStatusBits);
    w.put<double>(s.temperatureC);
    w.put<int64_t>(s.lastReceiveTimeNs);
    w.string(s.lastError);
    return w.take();
}

std::vector<uint8_t> encodeCdr(const core::FrameInfo& info) {
    CdrWriter w(64);
    putHeader(w, info.header);
    w.put<uint32_t>(info.frameId);
    w.put<int64_t>(info.deviceTimeNs);
    w.put<int64_t>(info.firstPacketTimeNs);
    w.put<int64_t>(info.clockOffsetNs);
    w.put<uint8_t>(info.triggerMatched);
    w.put<uint32_t>(info.triggerSequence);
    return w.take();
}

std::vector<uint8_t> encodeCdr(const core::TriggerEvent& e) {
    CdrWriter w(96);
    putHeader(w, e.header);
    w.string(e.line);
    w.put<uint8_t>(e.edge);
    w.put<uint32_t>(e.sequence);
    w.put<int64_t>(e.rawTimeNs);
    w.put<uint8_t>(e.generated);
    return w.take();
}

// Field order is recorder/msg/SyncStatus.msg's (and ClockState.msg's for each clock).
std::vector<uint8_t> encodeCdr(const core::SyncStatus& s) {
    CdrWriter w(256 + 96 * s.clocks.size());
    putHeader(w, s.header);
    w.put<uint32_t>(static_cast<uint32_t>(s.clocks.size()));
    for (const auto& c : s.clocks) {
        w.string(c.name);
        w.put<uint8_t>(c.valid);
        w.put<int64_t>(c.offsetNs);
        w.put<int64_t>(c.referenceDeviceNs);
        w.put<double>(c.driftPpm);
        w.put<double>(c.uncertaintyNs);
        for (uint64_t v : {c.pairs, c.outliers, c.resets}) w.put<uint64_t>(v);
    }
    w.put<uint8_t>(s.realtimePriority);
    for (uint64_t v : {s.triggerEdges, s.ppsEdges, s.nmeaSentences, s.missedEdges}) w.put<uint64_t>(v);
    w.put<int64_t>(s.lastLatenessNs);
    w.put<int64_t>(s.maxLatenessNs);
    for (uint64_t v : {s.capturedEdges, s.framesMatched, s.framesUnmatched}) w.put<uint64_t>(v);
    w.put<uint8_t>(s.ptpEnabled);
    w.put<uint8_t>(s.ptpReachable);
    w.string(s.ptpPortState);
    w.put<uint8_t>(s.ptpMasterPresent);
    w.put<int64_t>(s.ptpOffsetNs);
    w.put<int64_t>(s.ptpPathDelayNs);
    w.string(s.lastError);
    return w.take();
}

std::vector<uint8_t> encodeCdr(const core::ScanInfo& info) {
    CdrWriter w(64);
    putHeader(w, info.header);
    w.put<uint32_t>(info.points);
    w.put<uint32_t>(info.packets);
    w.put<uint32_t>(info.lostPackets);
    return w.take();
}

namespace {

core::Header readHeader(CdrReader& r) {
    core::Header h;
    const int32_t sec = r.get<int32_t>();
    const uint32_t nanosec = r.get<uint32_t>();
    h.stamp = core::Stamp::fromNanoseconds(int64_t{sec} * 1'000'000'000 + nanosec);
    h.frameId = r.string();
    return h;
}

core::Vector3 readVector3(CdrReader& r) {
    core::Vector3 v;
    v.x = r.get<double>(), v.y = r.get<double>(), v.z = r.get<double>();
    return v;
}

}  // namespace

std::optional<core::PointCloud> decodePointCloud(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::PointCloud cloud;
    cloud.header = readHeader(r);
    const uint32_t height = r.get<uint32_t>(), width = r.get<uint32_t>();
    const uint32_t fields = r.get<uint32_t>();
    for (uint32_t i = 0; i < fields && r.ok(); ++i) {
        r.string(), r.get<uint32_t>(), r.get<uint8_t>(), r.get<uint32_t>();
    }
    r.get<uint8_t>();
    const uint32_t step = r.get<uint32_t>();
    r.get<uint32_t>();
    const auto data = r.byteSequence();
    if (!r.ok() || step != kPointStep || data.size() != static_cast<size_t>(height) * width * step)
        return std::nullopt;
    cloud.points.resize(static_cast<size_t>(height) * width);
    const uint8_t* in = data.data();
    for (auto& p : cloud.points) {
        std::memcpy(&p.x, in, 4), std::memcpy(&p.y, in + 4, 4), std::memcpy(&p.z, in + 8, 4);
        std::memcpy(&p.intensity, in + 12, 4);
        p.tag = in[16], p.line = in[17];
        std::memcpy(&p.offsetNs, in + 18, 4);
        in += kPointStep;
    }
    return cloud;
}

std::optional<core::Imu> decodeImu(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::Imu imu;
    imu.header = readHeader(r);
    double skip[13];
    r.fixedArray(skip, 4 + 9);  // orientation and its covariance: not used
    imu.angularVelocity = readVector3(r);
    r.fixedArray(imu.angularVelocityCovariance.data(), 9);
    imu.linearAcceleration = readVector3(r);
    r.fixedArray(imu.linearAccelerationCovariance.data(), 9);
    if (!r.ok()) return std::nullopt;
    return imu;
}

std::optional<core::Image> decodeImage(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::Image image;
    image.header = readHeader(r);
    image.height = r.get<uint32_t>();
    image.width = r.get<uint32_t>();
    image.encoding = r.string();
    r.get<uint8_t>();
    image.step = r.get<uint32_t>();
    const auto data = r.byteSequence();
    if (!r.ok() || data.size() != static_cast<size_t>(image.step) * image.height)
        return std::nullopt;
    image.data.assign(data.begin(), data.end());
    return image;
}

std::optional<core::LidarStatus> decodeLidarStatus(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::LidarStatus s;
    s.header = readHeader(r);
    s.device = r.string();
    s.connected = r.get<uint8_t>();
    s.workState = r.get<uint8_t>();
    s.initProgress = r.get<uint8_t>();
    s.statusWord = r.get<uint32_t>();
    for (uint8_t* v : {&s.temperature, &s.voltage, &s.motor, &s.dirty}) *v = r.get<uint8_t>();
    for (bool* v :
         {&s.firmwareError, &s.ppsOk, &s.ptpOk, &s.fanWarning, &s.selfHeating, &s.endOfLife}) {
        *v = r.get<uint8_t>();
    }
    s.timeSyncSource = r.get<uint8_t>();
    s.systemStatus = r.get<uint8_t>();
    s.timestampType = r.get<uint8_t>();
    s.lastDeviceTimeNs = r.get<int64_t>();
    for (uint64_t* v : {&s.packets, &s.points, &s.lostPackets, &s.strangerDatagrams,
                        &s.malformedDatagrams, &s.reconnects}) {
        *v = r.get<uint64_t>();
    }
    if (!r.ok()) return std::nullopt;
    return s;
}

std::optional<core::CameraStatus> decodeCameraStatus(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::CameraStatus s;
    s.header = readHeader(r);
    s.device = r.string();
    s.connected = r.get<uint8_t>();
    s.triggerMode = r.string();
    for (uint64_t* v : {&s.frames, &s.completed, &s.failures, &s.underruns, &s.missingFrames, &s.timeouts,
                        &s.missingPacketFrames, &s.aborted, &s.sizeMismatches, &s.malformed,
                        &s.missingPackets, &s.resentPackets, &s.reconnects}) {
        *v = r.get<uint64_t>();
    }
    s.lastFrameId = r.get<uint32_t>();
    s.lastDeviceTimeNs = r.get<int64_t>();
    s.lastReceiveTimeNs = r.get<int64_t>();
    s.clockOffsetNs = r.get<int64_t>();
    s.temperatureC = r.get<double>();
    s.lastError = r.string();
    if (!r.ok()) return std::nullopt;
    // Logs written before resend_requests end here.
    const uint64_t resendRequests = r.get<uint64_t>();
    if (r.ok()) s.resendRequests = resendRequests;
    return s;
}

std::optional<core::ImuStatus> decodeImuStatus(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::ImuStatus s;
    s.header = readHeader(r);
    s.device = r.string();
    s.connected = r.get<uint8_t>();
    s.busState = r.string();
    for (uint64_t* v : {&s.samples, &s.frames, &s.incompleteSamples, &s.wrongLengthFrames, &s.unknownFrames,
                        &s.zeroSamples, &s.flaggedSamples, &s.errorFrames, &s.busOffs, &s.restarts, &s.overflows,
                        &s.lostLinks}) {
        *v = r.get<uint64_t>();
    }
    s.lastStatusBits = r.get<uint8_t>();
    s.temperatureC = r.get<double>();
    s.lastReceiveTimeNs = r.get<int64_t>();
    s.lastError = r.string();
    if (!r.ok()) return std::nullopt;
    return s;
}

std::optional<core::CompressedImage> decodeCompressedImage(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::CompressedImage image;
    image.header = readHeader(r);
    image.format = r.string();
    const auto data = r.byteSequence();
    if (!r.ok()) return std::nullopt;
    image.data.assign(data.begin(), data.end());
    return image;
}

std::optional<core::CameraInfo> decodeCameraInfo(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::CameraInfo info;
    info.header = readHeader(r);
    info.height = r.get<uint32_t>();
    info.width = r.get<uint32_t>();
    info.distortionModel = r.string();
    const uint32_t n = r.get<uint32_t>();
    if (!r.ok() || n > 64) return std::nullopt;  // plumb_bob has 5, rational_polynomial 8
    info.d.resize(n);
    r.fixedArray(info.d.data(), n);
    r.fixedArray(info.k.data(), 9);
    r.fixedArray(info.r.data(), 9);
    r.fixedArray(info.p.data(), 12);
    for (int i = 0; i < 6; ++i) r.get<uint32_t>();  // binning and roi: we write zeros
    r.get<uint8_t>();
    if (!r.ok()) return std::nullopt;
    return info;
}

std::optional<core::FrameInfo> decodeFrameInfo(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::FrameInfo info;
    info.header = readHeader(r);
    info.frameId = r.get<uint32_t>();
    info.deviceTimeNs = r.get<int64_t>();
    info.firstPacketTimeNs = r.get<int64_t>();
    info.clockOffsetNs = r.get<int64_t>();
    if (!r.ok()) return std::nullopt;
    // Logs written before the sync service end here.
    const bool matched = r.get<uint8_t>() != 0;
    const uint32_t sequence = r.get<uint32_t>();
    if (r.ok()) info.triggerMatched = matched, info.triggerSequence = sequence;
    return info;
}

std::optional<core::TriggerEvent> decodeTriggerEvent(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::TriggerEvent e;
    e.header = readHeader(r);
    e.line = r.string();
    e.edge = r.get<uint8_t>();
    e.sequence = r.get<uint32_t>();
    e.rawTimeNs = r.get<int64_t>();
    e.generated = r.get<uint8_t>() != 0;
    if (!r.ok()) return std::nullopt;
    return e;
}

std::optional<core::SyncStatus> decodeSyncStatus(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::SyncStatus s;
    s.header = readHeader(r);
    const uint32_t n = r.get<uint32_t>();
    if (!r.ok() || n > 256) return std::nullopt;  // a rig has a handful of clocks
    for (uint32_t i = 0; i < n && r.ok(); ++i) {
        core::ClockState c;
        c.name = r.string();
        c.valid = r.get<uint8_t>() != 0;
        c.offsetNs = r.get<int64_t>();
        c.referenceDeviceNs = r.get<int64_t>();
        c.driftPpm = r.get<double>();
        c.uncertaintyNs = r.get<double>();
        c.pairs = r.get<uint64_t>();
        c.outliers = r.get<uint64_t>();
        c.resets = r.get<uint64_t>();
        s.clocks.push_back(std::move(c));
    }
    s.realtimePriority = r.get<uint8_t>() != 0;
    s.triggerEdges = r.get<uint64_t>();
    s.ppsEdges = r.get<uint64_t>();
    s.nmeaSentences = r.get<uint64_t>();
    s.missedEdges = r.get<uint64_t>();
    s.lastLatenessNs = r.get<int64_t>();
    s.maxLatenessNs = r.get<int64_t>();
    s.capturedEdges = r.get<uint64_t>();
    s.framesMatched = r.get<uint64_t>();
    s.framesUnmatched = r.get<uint64_t>();
    s.ptpEnabled = r.get<uint8_t>() != 0;
    s.ptpReachable = r.get<uint8_t>() != 0;
    s.ptpPortState = r.string();
    s.ptpMasterPresent = r.get<uint8_t>() != 0;
    s.ptpOffsetNs = r.get<int64_t>();
    s.ptpPathDelayNs = r.get<int64_t>();
    s.lastError = r.string();
    if (!r.ok()) return std::nullopt;
    return s;
}

std::optional<core::ScanInfo> decodeScanInfo(std::span<const uint8_t> cdr) {
    CdrReader r(cdr);
    core::ScanInfo info;
    info.header = readHeader(r);
    info.points = r.get<uint32_t>();
    info.packets = r.get<uint32_t>();
    info.lostPackets = r.get<uint32_t>();
    if (!r.ok()) return std::nullopt;
    return info;
}

namespace {
template <typename T>
std::optional<core::Payload> shared(std::optional<T> decoded, core::Stamp receiveTime) {
    if (!decoded) return std::nullopt;
    decoded->header.receiveTime = receiveTime;
    return core::Payload(std::make_shared<const T>(std::move(*decoded)));
}
}  // namespace

std::optional<core::Payload> decodePayload(const std::string& schema,
                                           std::span<const uint8_t> cdr, core::Stamp received) {
    if (schema == schemas::pointCloud2().name) return shared(decodePointCloud(cdr), received);
    if (schema == schemas::imu().name) return shared(decodeImu(cdr), received);
    if (schema == schemas::image().name) return shared(decodeImage(cdr), received);
    if (schema == schemas::compressedImage().name)
        return shared(decodeCompressedImage(cdr), received);
    if (schema == schemas::cameraInfo().name) return shared(decodeCameraInfo(cdr), received);
    if (schema == schemas::lidarStatus().name) return shared(decodeLidarStatus(cdr), received);
    if (schema == schemas::scanInfo().name) return shared(decodeScanInfo(cdr), received);
    if (schema == schemas::cameraStatus().name) return shared(decodeCameraStatus(cdr), received);
    if (schema == schemas::frameInfo().name) return shared(decodeFrameInfo(cdr), received);
    if (schema == schemas::triggerEvent().name) return shared(decodeTriggerEvent(cdr), received);
    if (schema == schemas::syncStatus().name) return shared(decodeSyncStatus(cdr), received);
    if (schema == schemas::imuStatus().name) return shared(decodeImuStatus(cdr), received);
    return std::nullopt;
}

std::vector<uint8_t> encodeCdr(const core::Payload& payload) {
    return std::visit([](const auto& p) { return encodeCdr(*p); }, payload);
}

CdrPieces encodeCdrPieces(const core::Payload& payload) {
    if (const auto* image = std::get_if<std::shared_ptr<const core::Image>>(&payload))
        return {beforePixels(**image, 128), (*image)->data};
    if (const auto* image = std::get_if<std::shared_ptr<const core::CompressedImage>>(&payload))
        return {beforePixels(**image, 128), (*image)->data};
    return {encodeCdr(payload), {}};
}

namespace {

// One overload per payload type: a type added to core::Payload without a schema fails to compile.
const Ros2Schema& schemaOf(const core::PointCloud&) { return schemas::pointCloud2(); }
const Ros2Schema& schemaOf(const core::Imu&) { return schemas::imu(); }
const Ros2Schema& schemaOf(const core::Image&) { return schemas::image(); }
const Ros2Schema& schemaOf(const core::CompressedImage&) { return schemas::compressedImage(); }
const Ros2Schema& schemaOf(const core::CameraInfo&) { return schemas::cameraInfo(); }
const Ros2Schema& schemaOf(const core::LidarStatus&) { return schemas::lidarStatus(); }
const Ros2Schema& schemaOf(const core::ScanInfo&) { return schemas::scanInfo(); }
const Ros2Schema& schemaOf(const core::CameraStatus&) { return schemas::cameraStatus(); }
const Ros2Schema& schemaOf(const core::FrameInfo&) { return schemas::frameInfo(); }
const Ros2Schema& schemaOf(const core::TriggerEvent&) { return schemas::triggerEvent(); }
const Ros2Schema& schemaOf(const core::SyncStatus&) { return schemas::syncStatus(); }
const Ros2Schema& schemaOf(const core::ImuStatus&) { return schemas::imuStatus(); }

}  // namespace

const Ros2Schema& ros2SchemaOf(const core::Payload& payload) {
    return std::visit([](const auto& p) -> const Ros2Schema& { return schemaOf(*p); }, payload);
}

}  // namespace livgm::recorder
