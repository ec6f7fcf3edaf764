#include "livgm/core/rig_description.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>

namespace livgm::core {
namespace {

const char* kMinimalRig = R"(rig: bench
world:
  scene: box_room
imus:
  - name: imu
    driver: sim
    rate_hz: 200
)";

std::string errorOf(const std::string& yaml) {
    const auto r = parseRigDescription(yaml, "rig.yaml");
    EXPECT_FALSE(r.isOk()) << "accepted:\n" << yaml;
    if (r.isOk()) return "";
    EXPECT_EQ(r.status().code(), StatusCode::InvalidInput);
    return r.status().message();
}

}  // namespace

TEST(RigDescription, LoadsTheSimulatedRigOfTheReadme) {
    const auto rig = loadRigDescription(LIVGM_SOURCE_DIR "/hw/rigs/sim.yaml");
    ASSERT_TRUE(rig.isOk()) << rig.status().message();
    EXPECT_EQ(rig->name, "sim");
    ASSERT_EQ(rig->lidars.size(), 1u);
    EXPECT_EQ(rig->lidars[0].pointsPerSecond, 240000);
    EXPECT_EQ(rig->lidars[0].scanPeriod, std::chrono::milliseconds(100));
    ASSERT_EQ(rig->imus.size(), 1u);
    EXPECT_EQ(rig->imus[0].rateHz, 200);
    ASSERT_EQ(rig->cameras.size(), 1u);
    EXPECT_EQ(rig->cameras[0].width, 640u);
    EXPECT_EQ(rig->cameras[0].encoding, "bayer_rggb8");
    EXPECT_TRUE(rig->hasWorld);
}

TEST(RigDescription, TheSimulatedRigRunsTheSyncServiceOnAFakeChip) {
    const auto rig = loadRigDescription(LIVGM_SOURCE_DIR "/hw/rigs/sim.yaml");
    ASSERT_TRUE(rig.isOk()) << rig.status().message();
    const auto& s = rig->sync;
    EXPECT_TRUE(s.enabled);
    EXPECT_EQ(s.gpioChip, "fake");
    EXPECT_TRUE(s.cameraTrigger.enabled);
    EXPECT_EQ(s.cameraTrigger.rateHz, 10u);
    EXPECT_EQ(s.cameraTrigger.widthNs, 1'000'000);
    EXPECT_TRUE(s.pps.enabled);
    EXPECT_EQ(s.pps.widthNs, 100'000'000);
    ASSERT_EQ(s.captures.size(), 1u);
    EXPECT_EQ(s.captures[0].fakeSource, 17u);
    EXPECT_EQ(s.realtimePriority, 80);
}

TEST(RigDescription, SyncSettingsAreChecked) {
    const std::string base = std::string(kMinimalRig) + "sync:\n  gpio_chip: fake\n";
    EXPECT_NE(errorOf(base + "  gprmc: {port: /dev/ttyUSB0}\n").find("add `pps:` too"), std::string::npos);
    EXPECT_NE(errorOf(base + "  camera_trigger: {line: 3}\n  pps: {line: 3}\n").find("used twice"), std::string::npos);
    EXPECT_NE(errorOf(base + "  camera_trigger: {line: 3, rate_hz: 5000}\n").find("rate_hz"), std::string::npos);
    EXPECT_NE(errorOf(base + "  camera_trigger: {line: 3, rate_hz: 30, width_us: 40000}\n").find("shorter than its period"),
              std::string::npos);
    EXPECT_NE(errorOf(base + "  capture: [{name: x, line: 4, edges: sideways}]\n").find("rising"), std::string::npos);
    EXPECT_NE(errorOf(base + "  pps: {line: 2, widht_ms: 100}\n").find("widht_ms"), std::string::npos);
    EXPECT_NE(errorOf(base + "  pps: {line: 2}\n  cpu: 5000\n").find("cpu"), std::string::npos);
    const auto pinned = parseRigDescription(base + "  pps: {line: 2}\n  cpu: 1\n", "rig.yaml");
    ASSERT_TRUE(pinned.isOk()) << pinned.status().message();
    EXPECT_EQ(pinned->sync.cpu, 1);
    EXPECT_NE(errorOf(std::string(kMinimalRig) + "sync:\n  pps: {line: 2}\n").find("gpio_chip"), std::string::npos);
    EXPECT_NE(errorOf(std::string(kMinimalRig) + "sync:\n  gpio_chip: /dev/gpiochip0\n  capture: [{name: x, line: 4, fake_source: 1}]\n")
                  .find("fake_source needs gpio_chip: fake"),
              std::string::npos);
}

// The simulated rig's faults for the sync tests: read where they apply, refused where they
// could not mean anything.
TEST(RigDescription, SimulatedFaultsAreReadAndRefusedWhereTheyCannotApply) {
    const std::string sync = "sync:\n  gpio_chip: fake\n  camera_trigger: {line: 17}\n";
    const std::string faults = "  fake_faults: {lost_edges: 0.03, duplicated_edges: 0.02, spurious_edges: 0.05, seed: 9}\n";
    const auto rig = parseRigDescription(std::string(kMinimalRig) + sync + faults, "rig.yaml");
    ASSERT_TRUE(rig.isOk()) << rig.status().message();
    EXPECT_EQ(rig->sync.fakeFaults.lostEdges, 0.03);
    EXPECT_EQ(rig->sync.fakeFaults.duplicatedEdges, 0.02);
    EXPECT_EQ(rig->sync.fakeFaults.spuriousEdges, 0.05);
    EXPECT_EQ(rig->sync.fakeFaults.seed, 9u);
    EXPECT_NE(errorOf(std::string(kMinimalRig) + "sync:\n  gpio_chip: /dev/gpiochip0\n  camera_trigger: {line: 17}\n" + faults)
                  .find("fake chip's edges only"),
              std::string::npos);
    EXPECT_NE(errorOf(std::string(kMinimalRig) + "sync:\n  gpio_chip: fake\n" + faults).find("add `camera_trigger:`"),
              std::string::npos);
    EXPECT_NE(errorOf(std::string(kMinimalRig) + sync + "  fake_faults: {lost_edges: 0.9}\n").find("lost_edges"),
              std::string::npos);

    const std::string lidar = R"(lidars:
  - name: avia
    driver: livox
    broadcast_code: "SIMAVIA00000001"
)";
    const auto clocked = parseRigDescription(
        std::string(kMinimalRig) + lidar + "    simulator: {clock: {drift_ppm: 50, offset_ms: 3}}\n", "rig.yaml");
    ASSERT_TRUE(clocked.isOk()) << clocked.status().message();
    EXPECT_EQ(clocked->lidars[0].livox.simulator.clock.driftPpm, 50);
    EXPECT_EQ(clocked->lidars[0].livox.simulator.clock.offsetNs, 3'000'000);
    EXPECT_NE(errorOf(std::string(kMinimalRig) + lidar + "    simulator: {time_sync: ptp, clock: {drift_ppm: 50}}\n")
                  .find("its own clock shows only with time_sync: none"),
              std::string::npos);

    const std::string camera = R"(cameras:
  - name: cam
    driver: aravis
    width: 640
    height: 512
    intrinsics: [400, 400, 320, 256]
)";
    const auto own = parseRigDescription(
        std::string(kMinimalRig) + camera + "    aravis: {simulator: {missed_triggers: 0.01, clock: {drift_ppm: -50}}}\n",
        "rig.yaml");
    ASSERT_TRUE(own.isOk()) << own.status().message();
    EXPECT_EQ(own->cameras[0].aravis.simulator.missedTriggers, 0.01);
    EXPECT_EQ(own->cameras[0].aravis.deviceClock, "free");  // its clock is its own
    EXPECT_NE(errorOf(std::string(kMinimalRig) + camera +
                      "    aravis: {device_clock: rig, simulator: {clock: {drift_ppm: -50}}}\n")
                  .find("device_clock: free"),
              std::string::npos);
}

TEST(RigDescription, ACameraOnTheTriggerRunsAtTheTriggersRate) {
    auto yaml = std::string(kMinimalRig) + R"(cameras:
  - name: cam
    driver: aravis
    rate_hz: 20
    width: 640
    height: 512
    intrinsics: [400, 400, 320, 256]
    aravis: {trigger: line0, device: 127.0.0.1}
sync:
  gpio_chip: fake
  camera_trigger: {line: 17, rate_hz: 10}
)";
    EXPECT_NE(errorOf(yaml).find("on line0 the trigger sets the frame rate"), std::string::npos);
}

TEST(RigDescription, LoadsTheSimulatedRigWithAnL515) {
    const auto rig = loadRigDescription(LIVGM_SOURCE_DIR "/hw/rigs/sim_l515.yaml");
    ASSERT_TRUE(rig.isOk()) << rig.status().message();
    ASSERT_EQ(rig->cameras.size(), 3u);
    EXPECT_EQ(rig->cameras[1].encoding, "16UC1");
    EXPECT_EQ(rig->cameras[1].width, 1024u);
    EXPECT_EQ(rig->cameras[1].maxRangeM, 9);
    EXPECT_EQ(rig->cameras[2].shutter, "rolling");
    EXPECT_EQ(rig->cameras[2].topicPrefix, "/l515/color");
    EXPECT_EQ(rig->cameras[1].driver, "l515");
    EXPECT_TRUE(rig->cameras[1].l515.simulated);
    EXPECT_EQ(rig->cameras[1].l515.device, "auto");
}

TEST(RigDescription, AnL515StreamMustBeAModeTheCameraHas) {
    const std::string head = R"(
rig: t
cameras:
  - name: depth
    driver: l515
    intrinsics: [1, 1, 1, 1]
    rate_hz: 30
)";
    EXPECT_NE(errorOf(head + "    width: 800\n    height: 600\n    encoding: 16UC1\n").find("1024x768, 640x480, 320x240"),
              std::string::npos);
    EXPECT_NE(errorOf(head + "    width: 1024\n    height: 768\n    encoding: bayer_rggb8\n").find("16UC1 (depth)"),
              std::string::npos);
    EXPECT_NE(errorOf(head + "    width: 1280\n    height: 720\n    encoding: rgb8\n    l515: {device: video2}\n")
                  .find("a path under /dev"),
              std::string::npos);
    EXPECT_NE(errorOf(head + "    width: 1280\n    height: 720\n    encoding: rgb8\n    l515: {buffer: 4}\n").find("buffer"),
              std::string::npos);
    const auto ok = parseRigDescription(head + "    width: 1280\n    height: 720\n    encoding: rgb8\n    l515: {device: /dev/l515-color, serial: f0000001}\n", "t.yaml");
    ASSERT_TRUE(ok.isOk()) << ok.status().message();
    EXPECT_EQ(ok->cameras[0].l515.device, "/dev/l515-color");
    EXPECT_FALSE(ok->cameras[0].l515.simulated);
}

TEST(RigDescription, LoadsTheRealL515Rig) {
    const auto rig = loadRigDescription(LIVGM_SOURCE_DIR "/hw/rigs/l515.yaml");
    ASSERT_TRUE(rig.isOk()) << rig.status().message();
    ASSERT_EQ(rig->cameras.size(), 2u);
    EXPECT_EQ(rig->cameras[0].driver, "l515");
    EXPECT_EQ(rig->cameras[0].encoding, "16UC1");
    EXPECT_EQ(rig->cameras[1].encoding, "rgb8");
    EXPECT_FALSE(rig->cameras[0].l515.simulated);
    EXPECT_EQ(rig->imus[0].can.interface, "can0");
    EXPECT_EQ(rig->imus[0].can.bitrate, 1000000u);
    EXPECT_FALSE(rig->hasWorld);
}

TEST(RigDescription, LoadsTheRealAviaRig) {
    const auto rig = loadRigDescription(LIVGM_SOURCE_DIR "/hw/rigs/avia.yaml");
    ASSERT_TRUE(rig.isOk()) << rig.status().message();
    ASSERT_EQ(rig->lidars.size(), 1u);
    EXPECT_EQ(rig->lidars[0].driver, "livox");
    EXPECT_EQ(rig->lidars[0].livox.discoveryPort, 55000);
    EXPECT_FALSE(rig->lidars[0].livox.simulator.enabled);
    EXPECT_FALSE(rig->hasWorld);  // a real rig needs no simulated world
}

TEST(RigDescription, TheRigsCanImuIsAnMm710WithHexIdsAndItsAxes) {
    const auto real = loadRigDescription(LIVGM_SOURCE_DIR "/hw/rigs/avia.yaml");
    ASSERT_TRUE(real.isOk()) << real.status().message();
    ASSERT_EQ(real->imus.size(), 1u);
    const CanImuSettings& can = real->imus[0].can;
    EXPECT_EQ(real->imus[0].driver, "canimu");
    EXPECT_EQ(can.interface, "can0");
    EXPECT_EQ(can.bitrate, 1000000u);
    EXPECT_EQ(can.ids, (std::vector<uint32_t>{0x174, 0x178, 0x17C}));
    EXPECT_EQ(can.gyroAxes, (std::vector<std::string>{"-roll", "pitch", "yaw"}));
    EXPECT_FALSE(can.simulated);
    const auto sim = loadRigDescription(LIVGM_SOURCE_DIR "/hw/rigs/sim.yaml");
    ASSERT_TRUE(sim.isOk());
    EXPECT_TRUE(sim->imus[0].can.simulated);
}

TEST(RigDescription, CanImuSettingsAreChecked) {
    const std::string base = "rig: r\nimus:\n  - name: imu\n    driver: canimu\n";
    EXPECT_NE(errorOf(base).find("driver canimu needs a 'can:' section"), std::string::npos);
    const std::string can = base + "    can:\n      interface: can0\n";
    EXPECT_NE(errorOf(can + "      ids: [0x174, 0x174, 0x17C]\n").find("three different IDs"), std::string::npos);
    EXPECT_NE(errorOf(can + "      ids: [0x174, 0x178, 0x800]\n").find("out of range [0, 2047]"), std::string::npos);
    EXPECT_NE(errorOf(can + "      gyro_axes: [roll, pitch, heading]\n").find("'heading' is not a channel"),
              std::string::npos);
    EXPECT_NE(errorOf(can + "      accel_axes: [ax, -ax, az]\n").find("channel 'ax' is used twice"), std::string::npos);
    EXPECT_NE(errorOf(can + "      bitrate: 250000\n").find("500000 or 1000000"), std::string::npos);
    EXPECT_NE(errorOf(can + "      protocol: mm9\n").find("'mm9' is not one of: mm7.10, mm5.10"), std::string::npos);
    EXPECT_NE(errorOf(can + "      baud: 1000000\n").find("can.baud: unknown key"), std::string::npos);
    EXPECT_NE(errorOf(can + "      simulator: {}\n").find("need a 'world:' section"), std::string::npos);
    // The five-axis MM5.10 has no pitch rate: that axis reads "none".
    const auto five = parseRigDescription(can + "      protocol: mm5.10\n", "rig.yaml");
    ASSERT_TRUE(five.isOk()) << five.status().message();
    EXPECT_EQ(five->imus[0].can.gyroAxes, (std::vector<std::string>{"-roll", "none", "yaw"}));
}

TEST(RigDescription, LivoxSettingsAreChecked) {
    const std::string base = "rig: r\nlidars:\n  - name: a\n    driver: livox\n";
    EXPECT_NE(errorOf(base + "    return_mode: quad\n")
                  .find("'quad' is not one of: single, strongest, dual, triple"),
              std::string::npos);
    EXPECT_NE(errorOf(base + "    host_ip: 192.168.1\n")
                  .find("host_ip: '192.168.1' is not an IPv4 address"),
              std::string::npos);
    EXPECT_NE(errorOf(base + "    discovery_port: 70000\n").find("out of range [1, 65535]"),
              std::string::npos);
    EXPECT_NE(errorOf(base + "    simulator: {ip: 127.0.0.2, speed: 3}\n")
                  .find("simulator.speed: unknown key"),
              std::string::npos);
    EXPECT_NE(errorOf(base + "    simulator: {ip: 127.0.0.2}\n").find("need a 'world:' section"),
              std::string::npos);
    EXPECT_NE(errorOf(base + "    simulator: {imu_noise: loud}\n").find("'loud' is not one of: none, bmi088"),
              std::string::npos);
}

TEST(RigDescription, TheSimulatedAviasImuHasTheBmi088NoiseUnlessAnExactOneIsAskedFor) {
    const auto rig = loadRigDescription(LIVGM_SOURCE_DIR "/hw/rigs/sim.yaml");
    ASSERT_TRUE(rig.isOk()) << rig.status().message();
    EXPECT_EQ(rig.value().lidars.front().livox.simulator.imuNoise, "bmi088");
    std::string yaml = kMinimalRig;
    yaml += "lidars:\n  - name: avia\n    driver: livox\n    simulator: {ip: 127.0.0.2}\n";
    const auto unsaid = parseRigDescription(yaml, "rig.yaml");
    ASSERT_TRUE(unsaid.isOk()) << unsaid.status().message();
    EXPECT_EQ(unsaid.value().lidars.front().livox.simulator.imuNoise, "bmi088");
    yaml = kMinimalRig;
    yaml += "lidars:\n  - name: avia\n    driver: livox\n    simulator: {imu_noise: none}\n";
    const auto exact = parseRigDescription(yaml, "rig.yaml");
    ASSERT_TRUE(exact.isOk()) << exact.status().message();
    EXPECT_EQ(exact.value().lidars.front().livox.simulator.imuNoise, "none");
}

// A simulated IMU can be given the offsets a real one has at power-on, in the data sheets'
// units; a real IMU cannot (it has its own), and the file says so rather than ignore the key.
TEST(RigDescription, ASimulatedImuTakesATurnOnBiasAndARealOneRefusesIt) {
    std::string yaml = kMinimalRig;
    yaml += "    gyro_bias_deg_s: [0.5, -1, 0]\n    accel_bias_mg: [20, 0, -10]\n";
    yaml += "lidars:\n  - name: avia\n    driver: livox\n";
    yaml += "    simulator: {imu_gyro_bias_deg_s: [0, 0, 2], imu_accel_bias_mg: [-5, 0, 0]}\n";
    const auto rig = parseRigDescription(yaml, "rig.yaml");
    ASSERT_TRUE(rig.isOk()) << rig.status().message();
    const auto& imu = rig->imus[0].turnOnBias;
    EXPECT_NEAR(imu.gyro[0], 0.5 * M_PI / 180, 1e-12);
    EXPECT_NEAR(imu.gyro[1], -M_PI / 180, 1e-12);
    EXPECT_NEAR(imu.accel[0], 20 * 9.80665e-3, 1e-12);
    EXPECT_NEAR(imu.accel[2], -10 * 9.80665e-3, 1e-12);
    const auto& avia = rig->lidars[0].livox.simulator.imuBias;
    EXPECT_NEAR(avia.gyro[2], 2 * M_PI / 180, 1e-12);
    EXPECT_NEAR(avia.accel[0], -5 * 9.80665e-3, 1e-12);
    // Left out: none, as before.
    const auto plain = parseRigDescription(kMinimalRig, "rig.yaml");
    ASSERT_TRUE(plain.isOk());
    EXPECT_EQ(plain->imus[0].turnOnBias.gyro, (std::array<double, 3>{0, 0, 0}));

    EXPECT_NE(errorOf(std::string(kMinimalRig) + "    accel_bias_mg: [500, 0, 0]\n").find("out of range [-200, 200]"),
              std::string::npos);
    EXPECT_NE(errorOf(std::string(kMinimalRig) + "    gyro_bias_deg_s: [1, 2]\n").find("gyro_bias_deg_s"),
              std::string::npos);
    const std::string real = "rig: r\nimus:\n  - name: imu\n    driver: canimu\n    gyro_bias_deg_s: [1, 0, 0]\n"
                             "    can:\n      interface: can0\n";
    EXPECT_NE(errorOf(real).find("only a simulated IMU"), std::string::npos);
}

TEST(RigDescription, AravisCameraSettingsAreReadAndChecked) {
    const std::string base =
        "rig: r\ncameras:\n  - name: c\n    driver: aravis\n    width: 1280\n    height: 1024\n"
        "    intrinsics: [800, 800, 640, 512]\n";
    const auto rig = parseRigDescription(
        base + "    aravis: {device: '192.168.10.20', trigger: line0, gain: 6, binning: 2, "
               "roi_offset: {x: 8, y: 4}, required: true, lost_after_s: 1.5}\n",
        "rig.yaml");
    ASSERT_TRUE(rig.isOk()) << rig.status().message();
    const auto& a = rig->cameras[0].aravis;
    EXPECT_EQ(a.device, "192.168.10.20");
    EXPECT_EQ(a.trigger, "line0");
    EXPECT_EQ(a.gain, 6);
    EXPECT_EQ(a.binning, 2u);
    EXPECT_EQ(a.offsetX, 8u);
    EXPECT_EQ(a.offsetY, 4u);
    EXPECT_TRUE(a.required);
    EXPECT_EQ(a.lostAfterS, 1.5);
    // Without the block: the first camera found, free running, not required.
    const auto plain = parseRigDescription(base, "rig.yaml");
    ASSERT_TRUE(plain.isOk()) << plain.status().message();
    EXPECT_EQ(plain->cameras[0].aravis.device, "");
    EXPECT_EQ(plain->cameras[0].aravis.trigger, "free");
    EXPECT_FALSE(plain->cameras[0].aravis.required);
    EXPECT_NE(errorOf(base + "    aravis: {trigger: line1}\n").find("'line1' is not one of: free, software, line0"),
              std::string::npos);
    EXPECT_NE(errorOf(base + "    aravis: {exposure: 5}\n").find("aravis.exposure: unknown key"),
              std::string::npos);
    EXPECT_NE(errorOf(base + "    encoding: 16UC1\n").find("not depth"), std::string::npos);
}

TEST(RigDescription, ATypoInAKeyNamesTheKeyTheLineAndTheLikelyFix) {
    std::string yaml = kMinimalRig;
    yaml.replace(yaml.find("rate_hz"), 7, "rate_hzz");
    const std::string e = errorOf(yaml);
    EXPECT_NE(e.find("rig.yaml:7:"), std::string::npos) << e;
    EXPECT_NE(e.find("imus[0].rate_hzz"), std::string::npos) << e;
    EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean 'rate_hz'"), std::string::npos) << e;
}

TEST(RigDescription, AKeySetTwiceNamesBothLines) {
    std::string yaml = kMinimalRig;
    yaml.replace(yaml.find("    rate_hz: 200\n"), 16, "    rate_hz: 200\n    rate_hz: 400\n");
    const std::string e = errorOf(yaml);
    EXPECT_NE(e.find("rig.yaml:8: imus[0].rate_hz is set twice (also on line 7)"), std::string::npos) << e;
}

TEST(RigDescription, AWrongTypeIsAnError) {
    std::string yaml = kMinimalRig;
    yaml.replace(yaml.find("200"), 3, "fast");
    const std::string e = errorOf(yaml);
    EXPECT_NE(e.find("rig.yaml:7: imus[0].rate_hz: expected a number, found 'fast'"),
              std::string::npos)
        << e;
}

TEST(RigDescription, AnOutOfRangeNumberSaysTheRange) {
    std::string yaml = kMinimalRig;
    yaml.replace(yaml.find("200"), 3, "-3");
    const std::string e = errorOf(yaml);
    EXPECT_NE(e.find("imus[0].rate_hz: -3 is out of range [1, 4000]"), std::string::npos) << e;
}

TEST(RigDescription, AMissingRequiredValueIsAnError) {
    std::string yaml = kMinimalRig;
    yaml.erase(yaml.find("    driver: sim\n"), 16);
    const std::string e = errorOf(yaml);
    EXPECT_NE(e.find("imus[0].driver: required value is missing"), std::string::npos) << e;
    EXPECT_NE(e.find("rig.yaml:5:"), std::string::npos) << e;  // the entry that lacks it
}

TEST(RigDescription, AnUnknownDriverListsTheKnownOnes) {
    std::string yaml = kMinimalRig;
    yaml.replace(yaml.find("driver: sim"), 11, "driver: bmi088");
    EXPECT_NE(errorOf(yaml).find("'bmi088' is not one of: sim"), std::string::npos);
}

TEST(RigDescription, SimulatedDevicesNeedAWorld) {
    std::string yaml = kMinimalRig;
    yaml.erase(yaml.find("world:"), std::string("world:\n  scene: box_room\n").size());
    EXPECT_NE(errorOf(yaml).find("need a 'world:' section"), std::string::npos);
}

TEST(RigDescription, EmptyBrokenAndDevicelessFilesAreErrors) {
    EXPECT_NE(errorOf("").find("the file is empty"), std::string::npos);
    EXPECT_NE(errorOf("rig: [unclosed\n").find("not valid YAML"), std::string::npos);
    EXPECT_NE(errorOf("- a\n- b\n").find("must be a mapping"), std::string::npos);
    EXPECT_NE(errorOf("rig: x\n").find("no devices"), std::string::npos);
    EXPECT_NE(errorOf("rig: a/b\nimus: []\n").find("letters, digits"), std::string::npos);
}

TEST(RigDescription, AMissingFileSaysSo) {
    const auto r = loadRigDescription("/nonexistent/rig.yaml");
    ASSERT_FALSE(r.isOk());
    EXPECT_NE(r.status().message().find("/nonexistent/rig.yaml: cannot open"), std::string::npos);
}

TEST(RigDescription, ListsOfTheWrongLengthAreErrors) {
    const std::string yaml = std::string(kMinimalRig) +
                             "    extrinsic: {translation: [0, 0], rotation_rpy_deg: [0, 0, 0]}\n";
    EXPECT_NE(errorOf(yaml).find("imus[0].extrinsic.translation: expected 3 numbers, found 2"),
              std::string::npos);
}

}  // namespace livgm::core
