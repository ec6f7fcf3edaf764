// SPDX-License-Identifier: MIT
// RigDescription: what a rig file under hw/rigs/ says about the devices, their topics,
// intrinsics and extrinsics, and (for simulated rigs) the world they see.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "livgm/core/stamp.hpp"
#include "livgm/core/status.hpp"
#include "livgm/core/sync_description.hpp"

namespace livgm::core {

// Where a sensor sits on the rig: body ← sensor, translation in metres, rotation as
// roll/pitch/yaw in degrees (applied yaw, then pitch, then roll: R = Rz·Ry·Rx).
struct Extrinsic {
    std::array<double, 3> translation{};
    std::array<double, 3> rotationRpyDeg{};
    bool given = false;  // false: the rig file has none (zero stands in; a consumer that needs
                         // the real one, as the trainer does, must refuse)
};

// A simulated device's free-running clock against rig time, for the sync tests (`clock:
// {drift_ppm, offset_ms}` in a simulator block): device = (rig − power-on) × (1 + drift) +
// offset. The device reports its power-on (rig time) among its counters, as the truth to
// hold the sync service's estimate against.
struct SimulatedClock {
    double driftPpm = 0;
    int64_t offsetNs = 0;
    bool ideal() const { return driftPpm == 0 && offsetNs == 0; }
    int64_t deviceNs(int64_t sincePowerOnNs) const {
        return static_cast<int64_t>(static_cast<double>(sincePowerOnNs) * (1 + driftPpm * 1e-6)) + offsetNs;
    }
};

// A simulated IMU's offsets at power-on, in its own frame: what a real MEMS IMU adds to every
// sample until an estimator learns it (the BMI088's data sheet gives ±1 °/s and ±20 mg as
// typical, unconfirmed here), and where its bias random walk starts. Zero by default, as the
// simulators were before 2026-12-25.
struct ImuTurnOnBias {
    std::array<double, 3> gyro{};   // rad/s
    std::array<double, 3> accel{};  // m/s²
};

// A simulated Avia that the recorder starts in-process, so the livox driver talks to it over
// real UDP on loopback exactly as it would to the device.
struct SimulatedAvia {
    bool enabled = false;
    std::string ip = "127.0.0.2";   // the device address it binds (<ip>:65000)
    double initSeconds = 2;         // how long it reports "initialising" before "normal"
    std::string timeSync = "none";  // the timestamps it sends: none | ptp | gps | pps
    SimulatedClock clock;           // of its timestamps with time_sync none
    // Its built-in IMU: bmi088 (the data sheet's white noise, as `sim world` writes it: a real
    // device's IMU is never exact) or none (the exact motion, to tell the IMU's noise from the
    // rest). Recordings with the noise map as the generated walk does since the LIO's plane fit
    // of 2026-12-24 (16 of them, README), so it is the default.
    std::string imuNoise = "bmi088";
    ImuTurnOnBias imuBias;  // of its built-in IMU, with either noise setting
};

// Settings of the livox driver (Livox SDK 1 over UDP).
struct LivoxSettings {
    std::string broadcastCode;  // empty: connect to the first device heard
    std::string hostIp;         // empty: the local address in the device's subnet
    uint16_t discoveryPort = 55000;
    std::string returnMode = "single";  // single (first) | strongest | dual | triple
    bool imu = true;                    // push the built-in IMU at 200 Hz on <prefix>/imu
    std::string imuFrameId = "livox_imu";
    SimulatedAvia simulator;
};

struct LidarDescription {
    std::string name;
    std::string driver;  // "sim" (in-process, from the synthetic world) or "livox"
    std::string model =
        "avia";  // driver sim: avia (rosette, 6 lasers) | os1_128 (spinning, 128 beams)
    std::string topicPrefix = "/livox";
    std::string frameId = "livox_frame";
    double pointsPerSecond = 240000;
    Duration scanPeriod = std::chrono::milliseconds(100);
    double rangeNoiseM = 0.02;
    double maxRangeM = 190;
    Extrinsic extrinsic;
    // Simulated devices: the device clock runs this far ahead of the rig clock, so its stamps
    // are late by it (sync and mapping are tested against it).
    Duration timeOffset{0};
    LivoxSettings livox;  // driver "livox" only
};

// An IMU on a CAN bus (driver "canimu", SocketCAN): the frames of a protocol preset, and how
// its channels map onto the IMU frame's axes.
struct CanImuSettings {
    std::string interface = "can0";  // SocketCAN interface name
    uint32_t bitrate = 1000000;      // the bus's, which the interface must be set up with (networkd)
    std::string protocol = "mm7.10";  // mm7.10 | mm5.10 (Bosch; shared/notes/camera-l515-can-sync.md §4)
    std::vector<uint32_t> ids = {0x174, 0x178, 0x17C};  // standard IDs of the preset's frames, in order
    // Each output axis (x, y, z of frame_id) takes one sensor channel, optionally negated:
    // rates roll | pitch | yaw, accelerations ax | ay | az. The Bosch ROS driver negates roll.
    std::vector<std::string> gyroAxes = {"-roll", "pitch", "yaw"};
    std::vector<std::string> accelAxes = {"ax", "ay", "az"};
    double rateLsbDegS = 0.005, rateOffsetDegS = -163.84;    // phys = raw x lsb + offset
    double accelLsbG = 0.000127465, accelOffsetG = -4.1768;
    double lostAfterPeriods = 3;  // silence this long (in sample periods): the IMU is lost
    bool simulated = false;       // `simulator:` present: the twin on a fake bus feeds the driver
};

struct ImuDescription {
    std::string name;
    std::string driver;  // "sim" (in-process, from the synthetic world) or "canimu"
    std::string topic = "/livox/imu";
    std::string frameId = "livox_imu";
    double rateHz = 200;
    double gyroNoise = 0;      // rad/s/√Hz, white noise density
    double accelNoise = 0;     // m/s²/√Hz
    double gyroBiasWalk = 0;   // rad/s²/√Hz, bias random walk
    double accelBiasWalk = 0;  // m/s³/√Hz
    ImuTurnOnBias turnOnBias;  // simulated IMUs only (driver sim, or canimu's simulator twin)
    Extrinsic extrinsic;
    Duration timeOffset{0};  // as for LidarDescription
    CanImuSettings can;      // driver "canimu" only
};

// A GenICam camera through Aravis (driver "aravis"): the MV-CA013 on USB3 Vision, its GigE
// siblings, and Aravis's fake GigE Vision camera in the tests.
struct AravisSettings {
    // Which camera: a serial number, a user id, "vendor-model-serial" or an IP address (the
    // form that needs no broadcast discovery); empty: the first found, and the log says which.
    std::string device;
    std::string trigger = "free";  // free (at rate_hz) | software (the driver fires it at
                                   // rate_hz) | line0 (the rig's hardware trigger)
    double gain = -1;              // dB (or raw units where the camera has only GainRaw); <0: as is
    uint32_t offsetX = 0, offsetY = 0;  // the region of interest: width and height above
    uint32_t binning = 1;
    uint32_t packetSize = 0;  // GigE Vision; 0: negotiated with the camera
    uint32_t buffers = 8;     // the stream's fixed pool
    std::string whiteBalance;  // "" leaves it | off | once | continuous (where present)
    bool required = false;     // absent at start: the recording refuses to start
    double discoveryTimeoutS = 5;
    double lostAfterS = 2;  // no frame and no answer this long: the camera is lost
    // Whose time the camera's frame timestamps are: "free" (its own clock: moved onto rig
    // time by the least-delayed offset, so late by the camera's smallest latency) or "rig" (a
    // camera synced to the rig clock by PTP, or the simulator).
    std::string deviceClock = "free";
    // The JPEG preview on <prefix>/image/compressed: quality 1-100 at this rate (0: off).
    int previewQuality = 0;
    double previewRateHz = 2;
    // A simulated MV-CA013 (drivers/sim/sim_gige_camera) that the recorder serves over GigE
    // Vision on `ip` with Aravis's fake-camera machinery, rendering the world; the driver
    // then talks to it as to the real camera.
    struct Simulator {
        bool enabled = false;
        std::string ip = "127.0.0.3";
        std::string serial = "SIMCA013";
        // The fraction of trigger edges the camera lets pass without exposing (a camera that
        // drops frames), drawn with a fixed seed: for the sync tests.
        double missedTriggers = 0;
        SimulatedClock clock;  // of its frame timestamps (then device_clock: free)
    } simulator;
};

// One stream of a RealSense L515 through uvcvideo and V4L2 (driver "l515"): the rig file's
// encoding picks the stream (16UC1 depth, rgb8 colour, mono8 infrared).
struct L515Settings {
    // Which node: "auto" (found by USB VID:PID in sysfs, the node that offers the stream's
    // format) or a path: the udev names of udev/99-livgm.rules (/dev/l515-depth,
    // /dev/l515-color) or a /dev/videoN.
    std::string device = "auto";
    std::string serial;       // "auto" with several L515s: the one with this USB serial
    uint32_t buffers = 4;     // the mmap ring
    double lostAfterS = 1;    // no frame this long: the stream is lost and reopened
    // `simulator:` present: the simulated L515 serves this stream through the V4L2 fake, and
    // the driver reads it as it reads the real node.
    bool simulated = false;
};

struct CameraDescription {
    std::string name;
    std::string driver;
    std::string topicPrefix = "/camera";
    std::string frameId = "camera";
    uint32_t width = 640;
    uint32_t height = 512;
    double rateHz = 10;
    std::string encoding = "bayer_rggb8";  // or rgb8, mono8; 16UC1 makes it a depth camera (mm)
    double maxRangeM = 1000;  // depth cameras: farther is 0 (no return), e.g. 9 m for the L515
    std::array<double, 4> intrinsics{};  // fx fy cx cy, pixels
    std::vector<double> distortion;      // plumb_bob: k1 k2 p1 p2 k3
    double exposureUs = 5000;
    std::string shutter = "global";  // global | rolling
    double lineTimeUs = 0;           // rolling shutter: readout time of one row
    Extrinsic extrinsic;
    Duration timeOffset{0};  // as for LidarDescription
    AravisSettings aravis;   // driver "aravis" only
    L515Settings l515;       // driver "l515" only
};

// The analytic world of simulated rigs: a scene and the path the rig walks through it.
struct WorldDescription {
    std::string scene = "box_room";          // a file sim/scenes/<scene>.yaml
    std::string trajectory = "circle_walk";  // circle_walk | handheld_walk | waypoints | still
    std::vector<double> waypoints;  // x1 y1 x2 y2 ...: replaces the scene's walk when given
    bool loop = true;
    double speedMps = 1.0;
    uint64_t seed = 1;
    // How long the rig stands still before it walks off (a walk then speeds up over 2 s): the
    // moment the LIO takes gravity and the gyro bias from. In a live recording it counts from
    // when every device streams, as an operator waits for the ready signal.
    double stillSeconds = 1.0;
};

struct RigDescription {
    std::string name;
    std::string sourceFile;
    std::vector<LidarDescription> lidars;
    std::vector<ImuDescription> imus;
    std::vector<CameraDescription> cameras;
    bool hasWorld = false;
    WorldDescription world;
    SyncDescription sync;  // enabled when the rig file has `sync:`
};

// Reads and validates a rig file. The error says which file, line and key, and what is
// accepted there.
Result<RigDescription> loadRigDescription(const std::string& path);

class ConfigMap;
// The optional `extrinsic: {translation: [...], rotation_rpy_deg: [...]}` of a mapping (zero
// when absent); other files that place a sensor on the rig read it the same way.
Extrinsic readExtrinsic(ConfigMap& parent);
Result<RigDescription> parseRigDescription(const std::string& yamlText, const std::string& name);

}  // namespace livgm::core
