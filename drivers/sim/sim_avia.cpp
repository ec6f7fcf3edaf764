// SPDX-License-Identifier: MIT
#include "sim_avia.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <array>
#include <cmath>
#include <cstring>

#include "../livox/control_frame.hpp"
#include "../livox/status_word.hpp"

namespace livgm::drivers::sim {

using namespace livox;

using core::Status;
using core::StatusCode;

namespace {

constexpr double kGravity = 9.80665;
constexpr int64_t kImuPeriodNs = 5'000'000;  // 200 Hz
constexpr auto kBroadcastPeriod = std::chrono::seconds(1);

uint8_t pointDataType(uint8_t returnMode, bool spherical) {
    const uint8_t base = returnMode == static_cast<uint8_t>(ReturnMode::Dual)     ? 4
                         : returnMode == static_cast<uint8_t>(ReturnMode::Triple) ? 7
                                                                                  : 2;
    return static_cast<uint8_t>(base + (spherical ? 1 : 0));
}

template <typename T>
void put(std::vector<uint8_t>& out, T v) {
    uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    out.insert(out.end(), bytes, bytes + sizeof(T));
}

}  // namespace

SimAvia::SimAvia(SimAviaOptions options, std::shared_ptr<const World> world)
    : options_(std::move(options)),
      model_(aviaRosette, world, options_.extrinsic, 190, options_.rangeNoiseM,
             world->seed() * 31 + 5),
      // The device's free-running clock started "powering up" an arbitrary while ago.
      powerOn_(core::rigNow() - std::chrono::seconds(1234)),
      returnMode_(static_cast<uint8_t>(options_.returnMode)) {}

SimAvia::~SimAvia() { (void)stop(); }

bool SimAvia::mayReach(uint32_t address) const {
    return options_.allowNonLoopback || net::isLoopback(address);
}

Status SimAvia::configure(core::Bus& bus) {
    if (options_.ppsFromSync) ppsInput_ = bus.subscribe(name() + " pps input", 64, 0, {"/sync/trigger"});
    if (!mayReach(options_.host.address)) {
        return Status(StatusCode::InvalidInput,
                      "the simulated Avia sends only to loopback addresses; " +
                          net::formatIpv4(options_.host.address) + " needs --allow-non-loopback");
    }
    auto command = net::UdpSocket::bind({options_.ip, kDeviceCommandPort});
    if (!command.isOk())
        return Status(StatusCode::IoError, name() + ": " + command.status().message());
    auto data = net::UdpSocket::bind({options_.ip, 0});
    if (!data.isOk()) return Status(StatusCode::IoError, name() + ": " + data.status().message());
    commandSocket_ = std::move(command).value();
    dataSocket_ = std::move(data).value();
    state_ = DeviceState::Configured;
    return Status::ok();
}

Status SimAvia::start() {
    if (state_ != DeviceState::Configured)
        return Status(StatusCode::Internal, name() + ": start needs configure");
    stop_ = false;
    state_ = DeviceState::Running;
    control_ = std::thread([this] { controlLoop(); });
    data_ = std::thread([this] { dataLoop(); });
    return Status::ok();
}

Status SimAvia::stop() {
    stop_ = true;
    if (control_.joinable()) control_.join();
    if (data_.joinable()) data_.join();
    if (state_ == DeviceState::Running) state_ = DeviceState::Configured;
    return Status::ok();
}

WorkState SimAvia::workState() const {
    if (errorState_) return WorkState::Error;
    std::lock_guard lock(mutex_);
    const auto sinceConnect = std::chrono::steady_clock::now() - connectedAt_;
    return sinceConnect < std::chrono::duration<double>(options_.initSeconds)
               ? WorkState::Initialising
               : WorkState::Normal;
}

uint32_t SimAvia::statusWord() const {
    StatusWord s;
    switch (options_.timeSync) {
        case TimestampType::Ptp:
            s.ptpOk = true, s.timeSync = TimeSyncSource::Ptp;
            break;
        case TimestampType::Gps:
            s.ppsOk = true, s.timeSync = TimeSyncSource::Gps;
            break;
        case TimestampType::Pps:
            s.ppsOk = true, s.timeSync = TimeSyncSource::Pps;
            if (options_.ppsFromSync && !ppsEdgeFor(core::rigNow())) {
                s.ppsOk = false, s.timeSync = TimeSyncSource::Abnormal, s.system = 1;
            }
            break;
        default:
            break;
    }
    if (timeSyncLost_)
        s.ppsOk = s.ptpOk = false, s.timeSync = TimeSyncSource::Abnormal, s.system = 1;
    if (errorState_) s.motor = 2, s.system = 2;
    return s.encode();
}

void SimAvia::sendAck(const ControlFrame& request, std::vector<uint8_t> payload,
                      const net::Endpoint& to) {
    const ControlFrame ack{FrameType::Ack, request.sequence, request.commandSet, request.commandId,
                           std::move(payload)};
    (void)commandSocket_.sendTo(to, encodeFrame(ack));
}

void SimAvia::handleCommand(const ControlFrame& f, const net::Endpoint& from) {
    ++commands_;
    const auto now = std::chrono::steady_clock::now();
    const bool general = f.commandSet == 0;
    if (general && f.commandId == general::kHandshake) {
        // Accepted whatever its frame type: the vendor SDK sends it as an ACK.
        const auto h = decodeHandshake(f.payload);
        const uint32_t hostIp = h ? (uint32_t{h->hostIp[0]} << 24 | uint32_t{h->hostIp[1]} << 16 |
                                     uint32_t{h->hostIp[2]} << 8 | h->hostIp[3])
                                  : 0;
        if (!h || !mayReach(hostIp)) return sendAck(f, {1}, from);
        {
            std::lock_guard lock(mutex_);
            hostData_ = {hostIp, h->dataPort};
            hostImu_ = {hostIp, h->imuPort};
            hostCommand_ = from;
            connectedAt_ = lastHeartbeat_ = now;
        }
        connected_ = true;
        return sendAck(f, {0}, from);
    }
    {
        std::lock_guard lock(mutex_);
        if (!connected_ || !(from == hostCommand_)) return;  // a device serves only its host
        lastHeartbeat_ = now;                                // any command keeps the session alive
    }
    if (f.type != FrameType::Command) return;
    if (general) {
        switch (f.commandId) {
            case general::kDeviceInfo:
                return sendAck(f, {0, 3, 8, 0, 0}, from);  // firmware 03.08.00.00
            case general::kHeartbeat: {
                const WorkState s = workState();
                const auto elapsed = std::chrono::duration<double>(now - connectedAt_).count();
                const uint32_t progress = static_cast<uint32_t>(
                    std::min(99.0, 100 * elapsed / std::max(options_.initSeconds, 1e-3)));
                std::vector<uint8_t> p = {0, static_cast<uint8_t>(s), 0};
                put<uint32_t>(p, s == WorkState::Initialising ? progress : statusWord());
                return sendAck(f, p, from);
            }
            case general::kSampling: {
                const bool on = !f.payload.empty() && f.payload[0] == 1;
                if (on && workState() != WorkState::Normal) return sendAck(f, {1}, from);
                sampling_ = on;
                return sendAck(f, {0}, from);
            }
            case general::kCoordinateSystem: {
                std::lock_guard lock(mutex_);
                spherical_ = !f.payload.empty() && f.payload[0] == 1;
                break;
            }
            case general::kDisconnect:
                sampling_ = false;
                connected_ = false;
                break;
            case general::kWriteConfig:
                return sendAck(f, {0, 0, 0, 0}, from);
            default:
                break;
        }
        return sendAck(f, {0}, from);
    }
    if (f.commandSet == 1) {
        std::lock_guard lock(mutex_);
        switch (f.commandId) {
            case lidar::kSetReturnMode:
                if (f.payload.empty() || f.payload[0] > 3) return sendAck(f, {1}, from);
                returnMode_ = f.payload[0];
                return sendAck(f, {0}, from);
            case lidar::kGetReturnMode:
                return sendAck(f, {0, returnMode_}, from);
            case lidar::kSetImuRate:
                imuOn_ = !f.payload.empty() && f.payload[0] == 1;
                return sendAck(f, {0}, from);
            case lidar::kGetImuRate:
                return sendAck(f, {0, static_cast<uint8_t>(imuOn_)}, from);
            case lidar::kReadExtrinsic:
                return sendAck(f, std::vector<uint8_t>(25, 0), from);
            default:
                return sendAck(f, {0}, from);
        }
    }
    sendAck(f, {1}, from);  // an unknown command set
}

void SimAvia::controlLoop() {
    std::array<uint8_t, 2048> buffer;
    auto nextBroadcast = std::chrono::steady_clock::now();
    while (!stop_) {
        const auto now = std::chrono::steady_clock::now();
        if (connected_) {
            std::lock_guard lock(mutex_);
            if (now - lastHeartbeat_ > options_.hostTimeout) {
                // The host went quiet: drop it and announce ourselves again.
                connected_ = false;
                sampling_ = false;
            }
        }
        if (!connected_ && now >= nextBroadcast) {
            nextBroadcast = now + kBroadcastPeriod;
            const ControlFrame b{FrameType::Message, broadcastSequence_++, 0, general::kBroadcast,
                                 encodeBroadcast({options_.broadcastCode, kDeviceTypeAvia})};
            (void)commandSocket_.sendTo(options_.host, encodeFrame(b));
            ++broadcasts_;
        }
        pollfd p{commandSocket_.fd(), POLLIN, 0};
        ::poll(&p, 1, 20);
        net::Endpoint from;
        while (auto n = commandSocket_.receive(buffer, from)) {
            ControlFrame frame;
            if (*n > buffer.size() ||
                parseFrame(std::span(buffer).first(*n), frame) != FrameError::None) {
                ++badFrames_;
                continue;
            }
            handleCommand(frame, from);
        }
    }
}

void SimAvia::takePpsEdges() {
    if (!ppsInput_) return;
    while (auto m = ppsInput_->pop(std::chrono::milliseconds(0))) {
        const auto* e = std::get_if<std::shared_ptr<const core::TriggerEvent>>(&m->payload);
        if (!e || (*e)->line != "pps" || (*e)->edge != 1) continue;
        previousPps_ = lastPps_.load();
        lastPps_ = (*e)->header.stamp.nanoseconds();
    }
}

std::optional<int64_t> SimAvia::ppsEdgeFor(core::Stamp t) const {
    for (const int64_t edge : {lastPps_.load(), previousPps_.load()}) {
        if (edge != 0 && edge <= t.nanoseconds() && t.nanoseconds() - edge < 1'500'000'000) return edge;
    }
    return std::nullopt;
}

void SimAvia::stamp(PacketHeader& header, core::Stamp t) const {
    TimestampType type = timeSyncLost_ ? TimestampType::NoSync : options_.timeSync;
    // A PPS input that went silent: the counter has nothing to count from.
    const auto ppsEdge = options_.ppsFromSync ? ppsEdgeFor(t) : std::nullopt;
    if (type == TimestampType::Pps && options_.ppsFromSync && !ppsEdge) type = TimestampType::NoSync;
    header.timestampType = type;
    switch (type) {
        case TimestampType::Ptp:
            encodeU64Timestamp(static_cast<uint64_t>(t.nanoseconds()), header.timestamp);
            break;
        case TimestampType::Gps:
            encodeUtcTimestamp(t.nanoseconds(), header.timestamp);
            break;
        case TimestampType::Pps: {
            const int64_t since = ppsEdge ? t.nanoseconds() - *ppsEdge : t.nanoseconds() % 1'000'000'000;
            encodeU64Timestamp(static_cast<uint64_t>(since), header.timestamp);
            break;
        }
        default:
            encodeU64Timestamp(static_cast<uint64_t>((t - powerOn_).count()), header.timestamp);
            break;
    }
}

void SimAvia::sendPoints(core::Stamp start) {
    uint8_t mode;
    bool spherical;
    net::Endpoint to;
    {
        std::lock_guard lock(mutex_);
        mode = returnMode_, spherical = spherical_, to = hostData_;
    }
    takePpsEdges();
    PacketHeader header;
    header.dataType = pointDataType(mode, spherical);
    header.statusWord = statusWord();
    stamp(header, start);
    std::vector<uint8_t> packet;
    packet.reserve(1400);
    encodePacketHeader(header, packet);
    const int records = recordsPerPacket(header.dataType);
    const int returns = returnsPerRecord(header.dataType);
    for (int i = 0; i < records; ++i, ++shot_) {
        const auto shot = model_.measure(shot_, start + core::Duration(i * kAviaPointIntervalNs));
        const Eigen::Vector3d p = shot ? shot->point : Eigen::Vector3d::Zero();
        const uint8_t reflectivity =
            shot ? static_cast<uint8_t>(std::lround(255 * shot->reflectivity)) : 0;
        const double depth = p.norm();
        const auto theta = static_cast<uint16_t>(
            depth > 0 ? std::lround(std::acos(p.z() / depth) * 18000 / M_PI) : 0);
        double phiDeg = std::atan2(p.y(), p.x()) * 180 / M_PI;
        if (phiDeg < 0) phiDeg += 360;
        const auto phi = static_cast<uint16_t>(std::lround(phiDeg * 100) % 36000);
        if (spherical && returns > 1) put<uint16_t>(packet, theta), put<uint16_t>(packet, phi);
        for (int r = 0; r < returns; ++r) {
            // Later returns of a solid surface come back from the same spot, weaker.
            const auto tag = static_cast<uint8_t>(r << 4);
            const auto refl = static_cast<uint8_t>(reflectivity >> r);
            if (!spherical) {
                for (int k = 0; k < 3; ++k)
                    put<int32_t>(packet, static_cast<int32_t>(std::lround(p[k] * 1000)));
                packet.push_back(refl), packet.push_back(tag);
            } else {
                put<uint32_t>(packet, static_cast<uint32_t>(std::lround(depth * 1000)));
                if (returns == 1) put<uint16_t>(packet, theta), put<uint16_t>(packet, phi);
                packet.push_back(refl), packet.push_back(tag);
            }
        }
    }
    if (uint32_t drop = toDrop_.load(); drop > 0 && toDrop_.compare_exchange_strong(drop, drop - 1))
        return;
    if (mayReach(to.address) && dataSocket_.sendTo(to, packet).isOk()) ++packets_;
}

void SimAvia::sendImu(core::Stamp t) {
    net::Endpoint to;
    {
        std::lock_guard lock(mutex_);
        if (!imuOn_) return;
        to = hostImu_;
    }
    const BodyMotion motion = model_.world().motionAt(t);
    PacketHeader header;
    header.dataType = static_cast<uint8_t>(DataType::Imu);
    header.statusWord = statusWord();
    stamp(header, t);
    std::vector<uint8_t> packet;
    encodePacketHeader(header, packet);
    for (int k = 0; k < 3; ++k) put<float>(packet, static_cast<float>(motion.angularVelocity[k]));
    for (int k = 0; k < 3; ++k)
        put<float>(packet, static_cast<float>(motion.specificForce[k] / kGravity));
    if (mayReach(to.address) && dataSocket_.sendTo(to, packet).isOk()) ++imuPackets_;
}

void SimAvia::dataLoop() {
    std::optional<core::Stamp> nextPacket, nextImu;
    while (!stop_) {
        if (!sampling_) {
            nextPacket.reset(), nextImu.reset();
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            continue;
        }
        const core::Stamp now = core::rigNow();
        uint8_t mode;
        bool spherical;
        {
            std::lock_guard lock(mutex_);
            mode = returnMode_, spherical = spherical_;
        }
        const int64_t period =
            recordsPerPacket(pointDataType(mode, spherical)) * kAviaPointIntervalNs;
        if (!nextPacket) nextPacket = now, nextImu = now;
        // A packet leaves once its last shot is measured; falling far behind (an overloaded
        // host) skips ahead, which the driver sees and counts as lost packets.
        if (now - *nextPacket > std::chrono::milliseconds(200)) *nextPacket = now;
        while (*nextPacket + core::Duration(period) <= now) {
            sendPoints(*nextPacket);
            *nextPacket += core::Duration(period);
        }
        while (*nextImu <= now) {
            sendImu(*nextImu);
            *nextImu += core::Duration(kImuPeriodNs);
        }
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
}

std::map<std::string, uint64_t> SimAvia::counters() const {
    return {{"broadcasts", broadcasts_.load()},
            {"packets_sent", packets_.load()},
            {"imu_sent", imuPackets_.load()},
            {"commands", commands_.load()},
            {"bad_frames", badFrames_.load()}};
}

}  // namespace livgm::drivers::sim

namespace livgm::drivers {

using namespace livox;
using core::Status;
using core::StatusCode;
using sim::World;

core::Result<std::unique_ptr<SimulatedAvia>> createSimulatedAvia(
    const SimulatedAviaSpec& spec, const core::WorldDescription& world, core::Stamp worldOrigin) {
    auto made = World::fromDescription(world, worldOrigin);
    if (!made.isOk()) return made.status();
    return createSimulatedAvia(spec, std::move(made).value());
}

core::Result<std::unique_ptr<SimulatedAvia>> createSimulatedAvia(
    const SimulatedAviaSpec& spec, std::shared_ptr<const sim::World> world) {
    const auto bad = [](const std::string& what) { return Status(StatusCode::InvalidInput, what); };
    const auto ip = net::parseIpv4(spec.ip);
    const auto host = net::parseIpv4(spec.hostIp);
    if (!ip) return bad("'" + spec.ip + "' is not an IPv4 address");
    if (!host) return bad("'" + spec.hostIp + "' is not an IPv4 address");
    if (spec.broadcastCode.size() != 15) {
        return bad("a broadcast code has 15 characters; '" + spec.broadcastCode + "' has " +
                   std::to_string(spec.broadcastCode.size()));
    }
    sim::SimAviaOptions o;
    o.name = spec.name;
    o.ip = *ip;
    o.host = {*host, spec.discoveryPort};
    o.broadcastCode = spec.broadcastCode;
    o.returnMode = spec.returnMode == "dual"     ? ReturnMode::Dual
                   : spec.returnMode == "triple" ? ReturnMode::Triple
                                                 : ReturnMode::First;
    o.initSeconds = spec.initSeconds;
    o.timeSync = spec.timeSync == "ptp"   ? TimestampType::Ptp
                 : spec.timeSync == "gps" ? TimestampType::Gps
                 : spec.timeSync == "pps" ? TimestampType::Pps
                                          : TimestampType::NoSync;
    o.allowNonLoopback = spec.allowNonLoopback;
    o.hostTimeout = spec.hostTimeout;
    o.extrinsic = spec.extrinsic;
    o.rangeNoiseM = spec.rangeNoiseM;
    o.ppsFromSync = spec.ppsFromSync;
    return std::unique_ptr<SimulatedAvia>(std::make_unique<sim::SimAvia>(o, std::move(world)));
}

}  // namespace livgm::drivers
