// SPDX-License-Identifier: MIT
#include "livgm/core/rig_description.hpp"
#include "livgm/core/units.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <set>

#include "livgm/core/config_map.hpp"

namespace livgm::core {
namespace {

const std::vector<std::string> kImuDrivers = {"sim", "canimu"};
const std::vector<std::string> kLidarDrivers = {"sim", "livox"};

bool isIpv4(const std::string& text) {
    int parts = 0, value = -1;
    for (char c : text + ".") {
        if (c == '.') {
            if (value < 0 || value > 255) return false;
            ++parts, value = -1;
        } else if (std::isdigit(static_cast<unsigned char>(c))) {
            value = (value < 0 ? 0 : value * 10) + (c - '0');
            if (value > 255) return false;
        } else {
            return false;
        }
    }
    return parts == 4;
}

SimulatedClock readSimulatedClock(ConfigMap& simulator) {
    SimulatedClock clock;
    if (auto c = simulator.optionalMap("clock")) {
        clock.driftPpm = c->optionalNumber("drift_ppm", -500, 500, 0);
        clock.offsetNs = static_cast<int64_t>(c->optionalNumber("offset_ms", -1000, 1000, 0) * 1e6);
        c->finish();
    }
    return clock;
}

std::string readIpv4(ConfigMap& map, const std::string& key, const std::string& fallback) {
    const std::string ip = map.optionalString(key, fallback);
    if (!ip.empty() && !isIpv4(ip))
        map.fail(key, "'" + ip + "' is not an IPv4 address like 192.168.1.50");
    return ip;
}

// A simulated IMU's turn-on bias from two optional keys of three numbers each, in °/s and mg
// (the units of data sheets), up to ten times the BMI088's typical offsets.
ImuTurnOnBias readTurnOnBias(ConfigMap& map, const std::string& gyroKey, const std::string& accelKey) {
    ImuTurnOnBias bias;
    const auto gyro = map.optionalNumbers(gyroKey, 3, -10, 10, {0, 0, 0});
    const auto accel = map.optionalNumbers(accelKey, 3, -200, 200, {0, 0, 0});
    for (int k = 0; k < 3; ++k) bias.gyro[k] = gyro[k] * kDegree, bias.accel[k] = accel[k] * kMilliG;
    return bias;
}

LivoxSettings readLivox(ConfigMap& map) {
    LivoxSettings livox;
    livox.broadcastCode = map.optionalString("broadcast_code", "");
    if (!livox.broadcastCode.empty() && livox.broadcastCode.size() != 15) {
        map.fail("broadcast_code",
                 "a broadcast code has 15 characters (the serial number and one digit, "
                 "printed on the device)");
    }
    livox.hostIp = readIpv4(map, "host_ip", "");
    livox.discoveryPort =
        static_cast<uint16_t>(map.optionalInteger("discovery_port", 1, 65535, 55000));
    livox.returnMode =
        map.optionalChoice("return_mode", {"single", "strongest", "dual", "triple"}, "single");
    livox.imu = map.optionalBool("imu", true);
    livox.imuFrameId = map.optionalString("imu_frame_id", livox.imuFrameId);
    if (auto sim = map.optionalMap("simulator")) {
        livox.simulator.enabled = true;
        livox.simulator.ip = readIpv4(*sim, "ip", livox.simulator.ip);
        livox.simulator.initSeconds =
            sim->optionalNumber("init_seconds", 0, 60, livox.simulator.initSeconds);
        livox.simulator.timeSync =
            sim->optionalChoice("time_sync", {"none", "ptp", "gps", "pps"}, livox.simulator.timeSync);
        livox.simulator.clock = readSimulatedClock(*sim);
        livox.simulator.imuNoise =
            sim->optionalChoice("imu_noise", {"none", "bmi088"}, livox.simulator.imuNoise);
        livox.simulator.imuBias = readTurnOnBias(*sim, "imu_gyro_bias_deg_s", "imu_accel_bias_mg");
        if (!livox.simulator.clock.ideal() && livox.simulator.timeSync != "none") {
            sim->fail("clock", "a device synced by " + livox.simulator.timeSync +
                                   " stamps in rig time: its own clock shows only with time_sync: none");
        }
        sim->finish();
    }
    return livox;
}


Duration millisecondsKey(ConfigMap& map, const std::string& key, double min, double max,
                         double fallback) {
    const double ms = map.optionalNumber(key, min, max, fallback);
    return Duration(static_cast<int64_t>(std::llround(ms * 1e6)));
}

LidarDescription readLidar(ConfigMap map) {
    LidarDescription lidar;
    lidar.name = map.requiredString("name");
    lidar.driver = map.requiredChoice("driver", kLidarDrivers);
    if (lidar.driver == "livox") lidar.livox = readLivox(map);
    if (lidar.driver == "sim") {
        lidar.model = map.optionalChoice("model", {"avia", "os1_128"}, lidar.model);
        if (lidar.model == "os1_128") {
            if (map.has("points_per_second")) {
                map.fail("points_per_second",
                         "the os1_128 model's rate follows from its 128 beams x 1024 columns "
                         "per scan; set scan_period_ms instead");
            }
            // The spinning model's own rate: 128 beams x 1024 columns per turn, a turn per scan.
            lidar.pointsPerSecond =
                128.0 * 1024 /
                core::toSeconds(millisecondsKey(map, "scan_period_ms", 10, 1000, 100));
            lidar.maxRangeM = 120;
            lidar.rangeNoiseM = 0.015;
        }
    }
    lidar.topicPrefix = map.optionalString("topic_prefix", lidar.topicPrefix);
    lidar.frameId = map.optionalString("frame_id", lidar.frameId);
    lidar.pointsPerSecond =
        map.optionalNumber("points_per_second", 1000, 2e6, lidar.pointsPerSecond);
    lidar.scanPeriod = millisecondsKey(map, "scan_period_ms", 10, 1000, 100);
    lidar.rangeNoiseM = map.optionalNumber("range_noise_m", 0, 1, lidar.rangeNoiseM);
    lidar.maxRangeM = map.optionalNumber("max_range_m", 1, 1000, lidar.maxRangeM);
    lidar.extrinsic = readExtrinsic(map);
    lidar.timeOffset = millisecondsKey(map, "time_offset_ms", -10000, 10000, 0);
    map.finish();
    return lidar;
}

std::vector<std::string> readAxes(ConfigMap& map, const std::string& key, const std::vector<std::string>& fallback,
                                  const std::set<std::string>& channels) {
    if (!map.has(key)) return fallback;
    const auto axes = map.optionalStrings(key, 3, fallback);
    std::set<std::string> seen;
    for (const auto& axis : axes) {
        const std::string channel = !axis.empty() && axis[0] == '-' ? axis.substr(1) : axis;
        if (!channels.count(channel)) {
            std::string names;
            for (const auto& c : channels) names += (names.empty() ? "" : ", ") + c;
            map.fail(key, "'" + axis + "' is not a channel of the sensor; use " + names + ", each optionally negated with '-'");
        }
        if (!seen.insert(channel).second) map.fail(key, "channel '" + channel + "' is used twice");
    }
    return axes;
}

CanImuSettings readCanImu(ConfigMap map, const std::string& protocolFallback) {
    CanImuSettings can;
    can.interface = map.requiredString("interface");
    const bool plain = std::all_of(can.interface.begin(), can.interface.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    });
    if (can.interface.empty() || can.interface.size() > 15 || !plain) {
        map.fail("interface", "a SocketCAN interface name has 1 to 15 letters, digits, '_', '-' or '.', e.g. can0");
    }
    can.protocol = map.optionalChoice("protocol", {"mm7.10", "mm5.10"}, protocolFallback);
    // The MM7.10 and MM5.10 run at 500 kbit/s or 1 Mbit/s.
    const auto bitrate = map.optionalInteger("bitrate", 125000, 1000000, can.bitrate);
    if (bitrate != 500000 && bitrate != 1000000) map.fail("bitrate", "the Bosch MM sensors run at 500000 or 1000000 bit/s");
    can.bitrate = static_cast<uint32_t>(bitrate);
    const auto ids = map.optionalNumbers("ids", 3, 0, 0x7FF, {0x174, 0x178, 0x17C});
    can.ids.clear();
    for (double id : ids) {
        if (id != std::floor(id)) map.fail("ids", "CAN IDs are whole numbers (0x000 to 0x7FF)");
        can.ids.push_back(static_cast<uint32_t>(id));
    }
    if (can.ids[0] == can.ids[1] || can.ids[1] == can.ids[2] || can.ids[0] == can.ids[2])
        map.fail("ids", "the three frames need three different IDs");
    // The five-axis MM5.10 measures no pitch rate: that axis reads "none" (zero, and its
    // covariance says unknown).
    const bool fiveAxis = can.protocol == "mm5.10";
    if (fiveAxis) can.gyroAxes = {"-roll", "none", "yaw"};
    can.gyroAxes = readAxes(map, "gyro_axes", can.gyroAxes,
                            fiveAxis ? std::set<std::string>{"roll", "yaw", "none"}
                                     : std::set<std::string>{"roll", "pitch", "yaw"});
    can.accelAxes = readAxes(map, "accel_axes", can.accelAxes, {"ax", "ay", "az"});
    can.rateLsbDegS = map.optionalNumber("rate_lsb_deg_s", 1e-6, 1, can.rateLsbDegS);
    can.rateOffsetDegS = map.optionalNumber("rate_offset_deg_s", -10000, 10000, can.rateOffsetDegS);
    can.accelLsbG = map.optionalNumber("accel_lsb_g", 1e-7, 1, can.accelLsbG);
    can.accelOffsetG = map.optionalNumber("accel_offset_g", -100, 100, can.accelOffsetG);
    can.lostAfterPeriods = map.optionalNumber("lost_after_periods", 1, 1000, can.lostAfterPeriods);
    if (auto sim = map.optionalMap("simulator")) {
        can.simulated = true;
        sim->finish();
    }
    map.finish();
    return can;
}

ImuDescription readImu(ConfigMap map) {
    ImuDescription imu;
    imu.name = map.requiredString("name");
    imu.driver = map.requiredChoice("driver", kImuDrivers);
    imu.topic = map.optionalString("topic", imu.topic);
    imu.frameId = map.optionalString("frame_id", imu.frameId);
    imu.rateHz = map.optionalNumber("rate_hz", 1, 4000, imu.rateHz);
    imu.gyroNoise = map.optionalNumber("gyro_noise_density", 0, 1, imu.gyroNoise);
    imu.accelNoise = map.optionalNumber("accel_noise_density", 0, 10, imu.accelNoise);
    imu.gyroBiasWalk = map.optionalNumber("gyro_bias_walk", 0, 1, imu.gyroBiasWalk);
    imu.accelBiasWalk = map.optionalNumber("accel_bias_walk", 0, 10, imu.accelBiasWalk);
    imu.turnOnBias = readTurnOnBias(map, "gyro_bias_deg_s", "accel_bias_mg");
    imu.extrinsic = readExtrinsic(map);
    imu.timeOffset = millisecondsKey(map, "time_offset_ms", -10000, 10000, 0);
    if (imu.driver == "canimu") {
        if (!map.has("can")) map.fail("can", "driver canimu needs a 'can:' section (interface, protocol, ids)");
        imu.can = readCanImu(map.requiredMap("can"), "mm7.10");
    }
    // A real IMU brings its own offsets; giving it one would be a setting that does nothing.
    const bool simulated = imu.driver == "sim" || imu.can.simulated;
    for (const char* key : {"gyro_bias_deg_s", "accel_bias_mg"}) {
        if (map.has(key) && !simulated)
            map.fail(key, "only a simulated IMU (driver sim, or canimu with a 'simulator:' in 'can:') takes a "
                          "turn-on bias: a real one has its own, which the LIO estimates; remove the key");
    }
    map.finish();
    return imu;
}

AravisSettings readAravis(ConfigMap& map) {
    AravisSettings a;
    a.device = map.optionalString("device", "");
    a.trigger = map.optionalChoice("trigger", {"free", "software", "line0"}, a.trigger);
    a.gain = map.optionalNumber("gain", 0, 1000, -1);
    if (auto roi = map.optionalMap("roi_offset")) {
        a.offsetX = static_cast<uint32_t>(roi->optionalInteger("x", 0, 8192, 0));
        a.offsetY = static_cast<uint32_t>(roi->optionalInteger("y", 0, 8192, 0));
        roi->finish();
    }
    a.binning = static_cast<uint32_t>(map.optionalInteger("binning", 1, 8, 1));
    a.packetSize = static_cast<uint32_t>(map.optionalInteger("packet_size", 0, 16384, 0));
    a.buffers = static_cast<uint32_t>(map.optionalInteger("buffers", 2, 64, a.buffers));
    a.whiteBalance = map.optionalChoice("white_balance", {"", "off", "once", "continuous"}, "");
    a.required = map.optionalBool("required", false);
    a.discoveryTimeoutS = map.optionalNumber("discovery_timeout_s", 0.1, 60, a.discoveryTimeoutS);
    a.lostAfterS = map.optionalNumber("lost_after_s", 0.1, 60, a.lostAfterS);
    if (auto sim = map.optionalMap("simulator")) {
        a.simulator.enabled = true;
        a.simulator.ip = readIpv4(*sim, "ip", a.simulator.ip);
        a.simulator.serial = sim->optionalString("serial", a.simulator.serial);
        a.simulator.missedTriggers = sim->optionalNumber("missed_triggers", 0, 0.5, 0);
        a.simulator.clock = readSimulatedClock(*sim);
        if (a.simulator.serial.empty() || a.simulator.serial.size() > 15) {
            sim->fail("serial", "a GigE Vision serial number has 1 to 15 characters");
        }
        sim->finish();
        if (a.device.empty()) a.device = a.simulator.ip;
    }
    if (auto preview = map.optionalMap("preview")) {
        a.previewQuality = static_cast<int>(preview->optionalInteger("quality", 1, 100, 80));
        a.previewRateHz = preview->optionalNumber("rate_hz", 0.1, 100, a.previewRateHz);
        preview->finish();
    }
    // A simulator stamps in rig time unless it is given a clock of its own.
    const bool simulatedOwnClock = a.simulator.enabled && !a.simulator.clock.ideal();
    const bool rigClock = a.simulator.enabled && !simulatedOwnClock;
    a.deviceClock = map.optionalChoice("device_clock", {"free", "rig"}, rigClock ? "rig" : "free");
    if (simulatedOwnClock && a.deviceClock == "rig") {
        map.fail("device_clock", "the simulated camera has a clock of its own (simulator.clock): device_clock: free");
    }
    return a;
}

L515Settings readL515(ConfigMap& map) {
    L515Settings l;
    l.device = map.optionalString("device", l.device);
    if (l.device != "auto" && l.device.rfind("/dev/", 0) != 0) {
        map.fail("device", "use auto (found by USB id) or a path under /dev, e.g. /dev/l515-depth");
    }
    l.serial = map.optionalString("serial", "");
    l.buffers = static_cast<uint32_t>(map.optionalInteger("buffers", 2, 32, l.buffers));
    l.lostAfterS = map.optionalNumber("lost_after_s", 0.1, 60, l.lostAfterS);
    if (auto sim = map.optionalMap("simulator")) {
        l.simulated = true;
        sim->finish();
    }
    return l;
}

// The L515's modes (drivers/l515/l515_formats.hpp has the same table for the driver and the fake).
void checkL515Mode(ConfigMap& map, const CameraDescription& c) {
    const bool color = c.encoding == "rgb8";
    if (c.encoding != "16UC1" && c.encoding != "mono8" && !color) {
        map.fail("encoding", "an L515 stream is 16UC1 (depth), mono8 (infrared) or rgb8 (colour)");
    }
    const std::vector<std::pair<uint32_t, uint32_t>> sizes =
        color ? std::vector<std::pair<uint32_t, uint32_t>>{{1920, 1080}, {1280, 720}, {960, 540}}
              : std::vector<std::pair<uint32_t, uint32_t>>{{1024, 768}, {640, 480}, {320, 240}};
    if (std::find(sizes.begin(), sizes.end(), std::pair{c.width, c.height}) == sizes.end()) {
        map.fail("width", std::string("the L515's ") + (color ? "colour" : "depth and infrared") +
                              " sizes are " + (color ? "1920x1080, 1280x720, 960x540" : "1024x768, 640x480, 320x240"));
    }
    if (std::abs(c.rateHz - 30) > 1e-9) map.fail("rate_hz", "the L515 streams at 30 frames per second only");
}

CameraDescription readCamera(ConfigMap map) {
    CameraDescription camera;
    camera.name = map.requiredString("name");
    camera.driver = map.requiredChoice("driver", {"sim", "aravis", "l515"});
    camera.topicPrefix = map.optionalString("topic_prefix", camera.topicPrefix);
    camera.frameId = map.optionalString("frame_id", camera.frameId);
    camera.width = static_cast<uint32_t>(map.requiredInteger("width", 16, 8192));
    camera.height = static_cast<uint32_t>(map.requiredInteger("height", 16, 8192));
    camera.rateHz = map.optionalNumber("rate_hz", 0.1, 500, camera.rateHz);
    camera.encoding =
        map.optionalChoice("encoding", {"bayer_rggb8", "mono8", "rgb8", "16UC1"}, camera.encoding);
    const auto k = map.requiredNumbers("intrinsics", 4, 0, 1e5);
    for (int i = 0; i < 4; ++i) camera.intrinsics[i] = k[i];
    if (k[0] <= 0 || k[1] <= 0) map.fail("intrinsics", "fx and fy must be positive");
    camera.distortion = map.optionalNumbers("distortion", 5, -10, 10, {0, 0, 0, 0, 0});
    camera.maxRangeM = map.optionalNumber("max_range_m", 0.1, 1000, camera.maxRangeM);
    camera.exposureUs = map.optionalNumber("exposure_us", 1, 1e6, camera.exposureUs);
    camera.shutter = map.optionalChoice("shutter", {"global", "rolling"}, camera.shutter);
    camera.lineTimeUs =
        map.optionalNumber("line_time_us", 0, 1000, camera.shutter == "rolling" ? 15 : 0);
    camera.extrinsic = readExtrinsic(map);
    camera.timeOffset = millisecondsKey(map, "time_offset_ms", -10000, 10000, 0);
    if (camera.driver == "aravis") {
        auto aravis = map.optionalMap("aravis");
        if (aravis) {
            camera.aravis = readAravis(*aravis);
            aravis->finish();
        }
        if (camera.encoding == "16UC1") {
            map.fail("encoding", "an Aravis camera delivers bayer_rggb8, mono8 or rgb8, not depth");
        }
    }
    if (camera.driver == "l515") {
        if (auto l515 = map.optionalMap("l515")) {
            camera.l515 = readL515(*l515);
            l515->finish();
        }
        checkL515Mode(map, camera);
    }
    map.finish();
    return camera;
}

WorldDescription readWorld(ConfigMap map) {
    WorldDescription world;
    world.scene = map.optionalString(
        "scene", world.scene);  // checked against sim/scenes/ when the world is built
    world.trajectory = map.optionalChoice("trajectory", {"circle_walk", "handheld_walk", "still"},
                                          world.trajectory);
    world.speedMps = map.optionalNumber("speed_mps", 0, 3, world.speedMps);
    world.seed = static_cast<uint64_t>(map.optionalInteger("seed", 0, INT64_MAX, 1));
    world.stillSeconds = map.optionalNumber("still_s", 0, 600, world.stillSeconds);
    map.finish();
    return world;
}

RigDescription readRig(ConfigMap root, const std::string& file) {
    RigDescription rig;
    rig.sourceFile = file;
    rig.name = root.requiredString("rig");
    for (char c : rig.name) {
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') {
            root.fail("rig", "use letters, digits, '-' and '_' only: it names session folders");
        }
    }
    root.optionalString("description", "");
    for (auto& m : root.optionalMapList("lidars")) rig.lidars.push_back(readLidar(std::move(m)));
    for (auto& m : root.optionalMapList("imus")) rig.imus.push_back(readImu(std::move(m)));
    for (auto& m : root.optionalMapList("cameras")) rig.cameras.push_back(readCamera(std::move(m)));
    if (auto world = root.optionalMap("world")) {
        rig.hasWorld = true;
        rig.world = readWorld(std::move(*world));
    }
    if (auto sync = root.optionalMap("sync")) rig.sync = readSyncDescription(*sync);
    root.finish();
    for (const auto& c : rig.cameras) {
        // On the hardware trigger the trigger sets the frame rate; a different rate_hz would be
        // a rate the camera never runs at.
        if (c.aravis.trigger == "line0" && rig.sync.cameraTrigger.enabled &&
            std::abs(c.rateHz - rig.sync.cameraTrigger.rateHz) > 1e-9) {
            root.fail("cameras", c.name + ": rate_hz " + std::to_string(static_cast<int>(c.rateHz)) +
                                     " differs from sync.camera_trigger.rate_hz " +
                                     std::to_string(rig.sync.cameraTrigger.rateHz) +
                                     ": on line0 the trigger sets the frame rate; make them equal");
        }
    }
    if (rig.lidars.empty() && rig.imus.empty() && rig.cameras.empty()) {
        root.fail("", "the rig has no devices; add entries under lidars:, imus: or cameras:");
    }
    const bool simulated = [&] {
        for (const auto& l : rig.lidars)
            if (l.driver == "sim" || l.livox.simulator.enabled) return true;
        for (const auto& i : rig.imus)
            if (i.driver == "sim" || i.can.simulated) return true;
        for (const auto& c : rig.cameras)
            if (c.driver == "sim" || c.aravis.simulator.enabled || c.l515.simulated) return true;
        return false;
    }();
    if (simulated && !rig.hasWorld) {
        root.fail("", "simulated devices need a 'world:' section (scene and trajectory)");
    }
    return rig;
}

// Config parsing is the one place exceptions are used; they stop here (DESIGN.md §8).
template <typename LoadRoot>
Result<RigDescription> readGuarded(const std::string& name, LoadRoot loadRoot) {
    try {
        return readRig(loadRoot(), name);
    } catch (const ConfigError& e) {
        return Status(StatusCode::InvalidInput, e.what());
    } catch (const YAML::Exception& e) {
        return Status(StatusCode::InvalidInput, name + ": " + e.what());
    }
}

}  // namespace

Extrinsic readExtrinsic(ConfigMap& parent) {
    Extrinsic extrinsic;
    auto map = parent.optionalMap("extrinsic");
    if (!map) return extrinsic;
    const auto t = map->requiredNumbers("translation", 3, -100, 100);
    const auto r = map->requiredNumbers("rotation_rpy_deg", 3, -360, 360);
    for (int i = 0; i < 3; ++i) extrinsic.translation[i] = t[i], extrinsic.rotationRpyDeg[i] = r[i];
    extrinsic.given = true;
    map->finish();
    return extrinsic;
}

Result<RigDescription> parseRigDescription(const std::string& yamlText, const std::string& name) {
    return readGuarded(name, [&] { return ConfigMap::loadString(yamlText, name); });
}

Result<RigDescription> loadRigDescription(const std::string& path) {
    return readGuarded(path, [&] { return ConfigMap::loadFile(path); });
}

}  // namespace livgm::core
