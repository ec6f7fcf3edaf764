// SPDX-License-Identifier: MIT
#include "sim_avia.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <array>
#include <cmath>
#include <cstring>

#include "../livox/control_frame.hpp"
#include "../livox/little_endian.hpp"
#include "../livox/status_word.hpp"

namespace livgm::drivers::sim {

using namespace livox;

using core::Status;
using core::StatusCode;

namespace {

constexpr int64_t kImuPeriodNs = 5'000'000;  // 200 Hz
constexpr auto kBroadcastPeriod = std::chrono::seconds(1);

uint8_t pointDataType(uint8_t returnMode, bool spherical) {
    const uint8_t base = returnMode == static_cast<uint8_t>(ReturnMode::Dual)     ? 4
                         : returnMode == static_cast<uint8_t>(ReturnMode::Triple) ? 7
                                                                                  : 2;
    return static_cast<uint8_t>(base + (spherical ? 1 : 0));
}

AviaStoredSettings factorySettings(uint32_t ip) {
    AviaStoredSettings s;
    s.ip = {static_cast<uint8_t>(ip >> 24), static_cast<uint8_t>(ip >> 16),
            static_cast<uint8_t>(ip >> 8), static_cast<uint8_t>(ip)};
    s.gateway = {s.ip[0], s.ip[1], s.ip[2], 1};
    return s;
}

uint32_t toAddress(const std::array<uint8_t, 4>& ip) {
    return uint32_t{ip[0]} << 24 | uint32_t{ip[1]} << 16 | uint32_t{ip[2]} << 8 | ip[3];
}

// A warning or an error anywhere in the status word (§7): what the device pushes about.
bool abnormal(uint32_t word) {
    const StatusWord w = StatusWord::decode(word);
    return w.system != 0 || w.temperature != 0 || w.voltage != 0 || w.motor != 0 || w.dirty != 0 ||
           w.firmwareError || w.fanWarning || w.endOfLife;
}

constexpr auto kAbnormalPushPeriod = std::chrono::milliseconds(100);  // the SDK's "10 Hz"

}  // namespace

SimAvia::SimAvia(SimAviaOptions options, std::shared_ptr<const World> world)
    : options_(std::move(options)),
      model_(aviaRosette, world, options_.extrinsic, 190, options_.rangeNoiseM,
             world->seed() * 31 + 5),
      imuModel_(aviaBuiltInImu(options_.extrinsic, options_.imuBias), world),
      boundIp_(options_.ip),
      // The device's free-running clock started "powering up" an arbitrary while ago.
      powerOn_(core::rigNow() - std::chrono::seconds(1234)),
      firmware_(factorySettings(options_.ip),
                AviaSessionSettings{static_cast<uint8_t>(options_.returnMode)}, options_.initSeconds) {}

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

uint32_t SimAvia::statusWord() const {
    StatusWord s;
    const bool pps = ppsEdgeFor(core::rigNow()).has_value();
    switch (options_.timeSync) {
        case TimestampType::Ptp:
            s.ptpOk = true, s.timeSync = TimeSyncSource::Ptp;
            break;
        case TimestampType::Gps:
            s.ppsOk = true, s.timeSync = TimeSyncSource::Gps;
            break;
        case TimestampType::Pps:
            s.ppsOk = true, s.timeSync = TimeSyncSource::Pps;
            if (!pps) s.ppsOk = false, s.timeSync = TimeSyncSource::Abnormal, s.system = 1;
            break;
        default:
            break;
    }
    {
        // PPS and a UTC command make GPS-type time (livox-sdk1-protocol.md §8).
        std::lock_guard lock(utcMutex_);
        if (utc_ && pps && options_.timeSync == TimestampType::Pps) s.timeSync = TimeSyncSource::Gps;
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
    const bool handshake = f.commandSet == 0 && f.commandId == general::kHandshake;
    CommandOutcome outcome;
    {
        std::lock_guard lock(mutex_);
        if (!handshake) {
            if (!connected_ || !(from == hostCommand_)) return;  // a device serves only its host
            lastHeartbeat_ = now;  // any command keeps the session alive
            // The handshake is accepted whatever its frame type (the vendor SDK sends it as an
            // ACK); anything else that is not a request gets no answer.
            if (f.type != FrameType::Command) return void(++ignored_);
        }
        outcome = firmware_.handle(f, {now, statusWord(), errorState_.load()});
        if (outcome.effect == CommandEffect::Connect) {
            const auto& ip = outcome.handshake.hostIp;
            const uint32_t hostIp = toAddress(ip);
            if (!mayReach(hostIp)) {
                outcome.ack = {1}, outcome.verdict = CommandVerdict::Refused;
            } else {
                hostData_ = {hostIp, outcome.handshake.dataPort};
                hostImu_ = {hostIp, outcome.handshake.imuPort};
                hostCommand_ = from;
                lastHeartbeat_ = now;
                connected_ = true;
            }
        }
    }
    switch (outcome.verdict) {
        case CommandVerdict::Done: break;
        case CommandVerdict::Refused: ++refused_; break;
        case CommandVerdict::BadLength: ++badLength_; break;
        case CommandVerdict::Unsupported: ++unsupported_; break;
        case CommandVerdict::Unknown: ++unknown_; break;
    }
    // The device has acted on a request by the time its ACK leaves.
    if (outcome.verdict == CommandVerdict::Done) apply(outcome);
    sendAck(f, outcome.ack, from);
}

void SimAvia::apply(const CommandOutcome& outcome) {
    switch (outcome.effect) {
        case CommandEffect::StartSampling: sampling_ = true; break;
        case CommandEffect::StopSampling: sampling_ = false; break;
        case CommandEffect::Disconnect:
            sampling_ = false;
            connected_ = false;
            break;
        case CommandEffect::Reboot: {
            std::lock_guard lock(mutex_);
            rebootAt_ = std::chrono::steady_clock::now() + outcome.rebootDelay;
            break;
        }
        case CommandEffect::UtcSync: {
            // The UTC names the PPS edge before the command (the vendor sends it 20–200 ms
            // after the edge). Without a PPS input the device has nothing to hang it on.
            takePpsEdges();
            const auto edge = ppsEdgeFor(core::rigNow());
            std::lock_guard lock(utcMutex_);
            if (edge) utc_ = UtcLatch{outcome.utcNs, *edge};
            break;
        }
        default: break;
    }
}

void SimAvia::reboot() {
    spdlog::info("{}: rebooting", name());
    ++reboots_;
    connected_ = false;
    sampling_ = false;
    {
        std::lock_guard lock(utcMutex_);
        utc_.reset();
    }
    std::lock_guard lock(mutex_);
    rebootAt_.reset();
    firmware_.powerUp();
    silentUntil_ = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(options_.bootSeconds));
    // A static IP set since the last boot takes effect now.
    const uint32_t stored = toAddress(firmware_.stored().ip);
    if (firmware_.stored().ipMode != 1 || stored == boundIp_) return;
    if (!mayReach(stored)) {
        spdlog::warn("{}: stays on {}: the simulator does not bind {} without --allow-non-loopback",
                     name(), net::formatIpv4(boundIp_), net::formatIpv4(stored));
        return;
    }
    auto command = net::UdpSocket::bind({stored, kDeviceCommandPort});
    auto data = net::UdpSocket::bind({stored, 0});
    if (!command.isOk() || !data.isOk()) {
        spdlog::warn("{}: stays on {}: {}", name(), net::formatIpv4(boundIp_),
                     (!command.isOk() ? command.status() : data.status()).message());
        return;
    }
    std::lock_guard sockets(socketMutex_);
    commandSocket_ = std::move(command).value();
    dataSocket_ = std::move(data).value();
    boundIp_ = stored;
    spdlog::info("{}: now at {}", name(), net::formatIpv4(stored));
}

void SimAvia::pushAbnormalStatus(std::chrono::steady_clock::time_point now) {
    // The vendor SDK's only device message listener; its header calls the push a 10 Hz
    // message. When the device sends it is not published: here on the change to a warning or
    // an error, then every 100 ms while it lasts, and once more on the way back to normal.
    net::Endpoint to;
    {
        std::lock_guard lock(mutex_);
        to = hostCommand_;
    }
    const uint32_t word = statusWord();
    const bool changed = word != lastPushedWord_;
    if (!abnormal(word) && !(changed && abnormal(lastPushedWord_))) {
        lastPushedWord_ = word;
        return;
    }
    if (!changed && now < nextPush_) return;
    std::vector<uint8_t> payload;
    appendLittleEndian<uint32_t>(payload, word);
    const ControlFrame push{FrameType::Message, pushSequence_++, 0, general::kAbnormalStatus, payload};
    (void)commandSocket_.sendTo(to, encodeFrame(push));
    ++abnormalPushes_;
    lastPushedWord_ = word;
    nextPush_ = now + kAbnormalPushPeriod;
}

void SimAvia::controlLoop() {
    std::array<uint8_t, 2048> buffer;
    auto nextBroadcast = std::chrono::steady_clock::now();
    while (!stop_) {
        const auto now = std::chrono::steady_clock::now();
        bool rebootDue = false, silent = false;
        {
            std::lock_guard lock(mutex_);
            if (connected_ && now - lastHeartbeat_ > options_.hostTimeout) {
                // The host went quiet: drop it and announce ourselves again.
                connected_ = false;
                sampling_ = false;
            }
            rebootDue = rebootAt_ && now >= *rebootAt_;
            silent = now < silentUntil_;
        }
        if (rebootDue) reboot();
        if (connected_) pushAbnormalStatus(now);
        if (!connected_ && !silent && now >= nextBroadcast) {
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
            if (std::chrono::steady_clock::now() < silentUntil_) continue;  // still booting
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
    const int64_t ns = t.nanoseconds();
    if (!options_.ppsFromSync) {
        if (options_.timeSync != TimestampType::Pps && options_.timeSync != TimestampType::Gps)
            return std::nullopt;  // no PPS wire
        return ns - ns % 1'000'000'000;
    }
    for (const int64_t edge : {lastPps_.load(), previousPps_.load()}) {
        if (edge != 0 && edge <= ns && ns - edge < 1'500'000'000) return edge;
    }
    return std::nullopt;
}

void SimAvia::stamp(PacketHeader& header, core::Stamp t) const {
    TimestampType type = timeSyncLost_ ? TimestampType::NoSync : options_.timeSync;
    const auto ppsEdge = ppsEdgeFor(t);
    // A PPS input that went silent: the counter has nothing to count from.
    if (type == TimestampType::Pps && !ppsEdge) type = TimestampType::NoSync;
    std::optional<UtcLatch> utc;
    {
        std::lock_guard lock(utcMutex_);
        utc = utc_;
    }
    if (utc && ppsEdge && (type == TimestampType::Pps || type == TimestampType::Gps)) {
        // The device counts PPS edges on from the one the UTC command named.
        const int64_t seconds = (*ppsEdge - utc->edgeNs + 500'000'000) / 1'000'000'000;
        header.timestampType = TimestampType::Gps;
        encodeUtcTimestamp(utc->utcNs + seconds * 1'000'000'000 + (t.nanoseconds() - *ppsEdge),
                           header.timestamp);
        return;
    }
    header.timestampType = type;
    switch (type) {
        case TimestampType::Ptp:
            encodeU64Timestamp(static_cast<uint64_t>(t.nanoseconds()), header.timestamp);
            break;
        case TimestampType::Gps:
            // PPS and GPRMC on the sync input, as the rig wires them: UTC is rig time.
            encodeUtcTimestamp(t.nanoseconds(), header.timestamp);
            break;
        case TimestampType::Pps:
            encodeU64Timestamp(static_cast<uint64_t>(t.nanoseconds() - *ppsEdge), header.timestamp);
            break;
        default:
            encodeU64Timestamp(static_cast<uint64_t>(options_.clock.deviceNs((t - powerOn_).count())),
                               header.timestamp);
            break;
    }
}

SimAvia::DataSnapshot SimAvia::snapshot() const {
    std::lock_guard lock(mutex_);
    return {firmware_.session(), firmware_.stored().slot, firmware_.stored().scanPattern,
            firmware_.measuring(std::chrono::steady_clock::now(), errorState_), hostData_, hostImu_};
}

void SimAvia::sendPoints(const DataSnapshot& s, core::Stamp start) {
    const bool spherical = s.session.spherical;
    takePpsEdges();
    PacketHeader header;
    header.slot = s.slot;
    header.dataType = pointDataType(s.session.returnMode, spherical);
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
        if (spherical && returns > 1) appendLittleEndian<uint16_t>(packet, theta), appendLittleEndian<uint16_t>(packet, phi);
        for (int r = 0; r < returns; ++r) {
            // Later returns of a solid surface come back from the same spot, weaker.
            const auto tag = static_cast<uint8_t>(r << 4);
            const auto refl = static_cast<uint8_t>(reflectivity >> r);
            if (!spherical) {
                for (int k = 0; k < 3; ++k)
                    appendLittleEndian<int32_t>(packet, static_cast<int32_t>(std::lround(p[k] * 1000)));
                packet.push_back(refl), packet.push_back(tag);
            } else {
                appendLittleEndian<uint32_t>(packet, static_cast<uint32_t>(std::lround(depth * 1000)));
                if (returns == 1) appendLittleEndian<uint16_t>(packet, theta), appendLittleEndian<uint16_t>(packet, phi);
                packet.push_back(refl), packet.push_back(tag);
            }
        }
    }
    if (uint32_t drop = toDrop_.load(); drop > 0 && toDrop_.compare_exchange_strong(drop, drop - 1))
        return;
    std::lock_guard sockets(socketMutex_);
    if (mayReach(s.data.address) && dataSocket_.sendTo(s.data, packet).isOk()) ++packets_;
}

void SimAvia::sendImu(const DataSnapshot& s, core::Stamp t) {
    if (!s.session.imuOn) return;
    // With imu_noise: bmi088 (the default) the BMI088's noise, as `sim world` writes it; with
    // none the exact motion (SimulatedAvia::imuNoise in rig_description.hpp).
    // Either way plus the rig file's turn-on offsets (imu_gyro_bias_deg_s, imu_accel_bias_mg).
    Eigen::Vector3d gyro, accel;
    if (options_.imuNoise) {
        const ImuMeasurementModel::Reading reading = imuModel_.measure(t);
        gyro = reading.gyro, accel = reading.accel;
    } else {
        const BodyMotion motion = model_.world().motionAt(t);
        gyro = motion.angularVelocity + Eigen::Vector3d(options_.imuBias.gyro.data());
        accel = motion.specificForce + Eigen::Vector3d(options_.imuBias.accel.data());
    }
    PacketHeader header;
    header.slot = s.slot;
    header.dataType = static_cast<uint8_t>(DataType::Imu);
    header.statusWord = statusWord();
    stamp(header, t);
    std::vector<uint8_t> packet;
    encodePacketHeader(header, packet);
    for (int k = 0; k < 3; ++k) appendLittleEndian<float>(packet, static_cast<float>(gyro[k]));
    for (int k = 0; k < 3; ++k) appendLittleEndian<float>(packet, static_cast<float>(accel[k] / core::kStandardGravity));
    std::lock_guard sockets(socketMutex_);
    if (mayReach(s.imu.address) && dataSocket_.sendTo(s.imu, packet).isOk()) ++imuPackets_;
}

void SimAvia::dataLoop() {
    std::optional<core::Stamp> nextPacket, nextImu;
    while (!stop_) {
        const DataSnapshot s = snapshot();
        // Sampling asked for, but the motor is off (power-saving, standby) or spinning up:
        // nothing is measured until the device is back in the normal state.
        if (!sampling_ || !s.measuring) {
            nextPacket.reset(), nextImu.reset();
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            continue;
        }
        if (s.scanPattern != patternInUse_) {
            model_.setPattern(s.scanPattern == 1 ? aviaRepetitiveLine : aviaRosette);
            patternInUse_ = s.scanPattern;
        }
        const core::Stamp now = core::rigNow();
        const int64_t period =
            recordsPerPacket(pointDataType(s.session.returnMode, s.session.spherical)) *
            kAviaPointIntervalNs;
        if (!nextPacket) nextPacket = now, nextImu = now;
        // A packet leaves once its last shot is measured; falling far behind (an overloaded
        // host) skips ahead, which the driver sees and counts as lost packets.
        if (now - *nextPacket > std::chrono::milliseconds(200)) *nextPacket = now;
        // The IMU first: on the device it is its own sensor and its packets do not wait for the
        // shots a loop iteration has to cast (up to milliseconds of ray casting here), which
        // would smear the least delay the host's clock model looks for.
        while (*nextImu <= now) {
            sendImu(s, *nextImu);
            *nextImu += core::Duration(kImuPeriodNs);
        }
        while (*nextPacket + core::Duration(period) <= now) {
            sendPoints(s, *nextPacket);
            *nextPacket += core::Duration(period);
        }
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
}

std::map<std::string, uint64_t> SimAvia::counters() const {
    return {{"clock_power_on_ns", static_cast<uint64_t>(powerOn_.nanoseconds())},  // its clock's truth
            {"broadcasts", broadcasts_.load()},
            {"packets_sent", packets_.load()},
            {"imu_sent", imuPackets_.load()},
            {"commands", commands_.load()},
            {"bad_frames", badFrames_.load()},
            {"commands_refused", refused_.load()},
            {"commands_bad_length", badLength_.load()},
            {"commands_unsupported", unsupported_.load()},
            {"commands_unknown", unknown_.load()},
            {"frames_ignored", ignored_.load()},
            {"abnormal_status_pushes", abnormalPushes_.load()},
            {"reboots", reboots_.load()}};
}

}  // namespace livgm::drivers::sim

namespace livgm::drivers {

using namespace livox;
using core::Status;
using core::StatusCode;
using sim::World;

std::string simulatedAviaCommandTable() {
    const auto size = [](int bytes) { return bytes < 0 ? std::string("list") : std::to_string(bytes) + " B"; };
    std::string out;
    for (const auto& c : sim::aviaCommands()) {
        char line[160];
        std::snprintf(line, sizeof line, "  %u/0x%02X  %-32s", c.set, c.id, c.name);
        out += line;
        out += c.supported ? "request " + size(c.requestBytes) + ", reply " + size(c.ackBytes)
                           : std::string("not on an Avia: answered with a failure");
        out += "\n";
    }
    return out;
}

core::ImuDescription aviaBuiltInImu(const core::Extrinsic& lidarExtrinsic, const core::ImuTurnOnBias& bias) {
    core::ImuDescription imu;
    imu.turnOnBias = bias;
    imu.rateHz = 200;
    imu.gyroNoise = 0.014 * M_PI / 180;
    imu.accelNoise = 175e-6 * core::kStandardGravity;
    imu.extrinsic = lidarExtrinsic;
    return imu;
}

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
    o.clock = spec.clock;
    o.imuNoise = spec.imuNoise;
    o.imuBias = spec.imuBias;
    return std::unique_ptr<SimulatedAvia>(std::make_unique<sim::SimAvia>(o, std::move(world)));
}

}  // namespace livgm::drivers
