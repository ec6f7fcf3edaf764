// SPDX-License-Identifier: MIT
// The field lists follow the ROS 2 message definitions (sensor_msgs, std_msgs, geometry_msgs,
// builtin_interfaces). Dependencies are appended the way rosbag2 does it: a line of 80 '=',
// then "MSG: <type as the field names it>", so Foxglove's parser resolves each reference.
#include "ros2_schemas.hpp"

#include <string>
#include <vector>

namespace livgm::recorder::schemas {
namespace {

constexpr const char* kHeader = "builtin_interfaces/Time stamp\nstring frame_id\n";
constexpr const char* kTime = "int32 sec\nuint32 nanosec\n";
constexpr const char* kQuaternion = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
constexpr const char* kVector3 = "float64 x\nfloat64 y\nfloat64 z\n";

struct Dependency {
    const char* name;
    const char* text;
};

Ros2Schema compose(const char* name, const char* top, const std::vector<Dependency>& deps) {
    std::string text = top;
    for (const auto& d : deps) {
        text += "\n" + std::string(80, '=') + "\nMSG: " + d.name + "\n" + d.text;
    }
    return {name, text};
}

const std::vector<Dependency> kHeaderDeps = {{"std_msgs/Header", kHeader},
                                             {"builtin_interfaces/Time", kTime}};

std::vector<Dependency> withHeader(std::vector<Dependency> deps) {
    deps.insert(deps.begin(), kHeaderDeps.begin(), kHeaderDeps.end());
    return deps;
}

}  // namespace

const Ros2Schema& pointCloud2() {
    static const Ros2Schema s = compose(
        "sensor_msgs/msg/PointCloud2",
        "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\n"
        "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
        withHeader({{"sensor_msgs/PointField",
                     "uint8 INT8 = 1\nuint8 UINT8 = 2\nuint8 INT16 = 3\nuint8 UINT16 = 4\n"
                     "uint8 INT32 = 5\nuint8 UINT32 = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n"
                     "string name\nuint32 offset\nuint8 datatype\nuint32 count\n"}}));
    return s;
}

const Ros2Schema& imu() {
    static const Ros2Schema s = compose(
        "sensor_msgs/msg/Imu",
        "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\n"
        "float64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\n"
        "float64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 linear_acceleration\n"
        "float64[9] linear_acceleration_covariance\n",
        withHeader(
            {{"geometry_msgs/Quaternion", kQuaternion}, {"geometry_msgs/Vector3", kVector3}}));
    return s;
}

const Ros2Schema& image() {
    static const Ros2Schema s =
        compose("sensor_msgs/msg/Image",
                "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\n"
                "uint8 is_bigendian\nuint32 step\nuint8[] data\n",
                kHeaderDeps);
    return s;
}

const Ros2Schema& compressedImage() {
    static const Ros2Schema s =
        compose("sensor_msgs/msg/CompressedImage",
                "std_msgs/Header header\nstring format\nuint8[] data\n", kHeaderDeps);
    return s;
}

const Ros2Schema& cameraInfo() {
    static const Ros2Schema s =
        compose("sensor_msgs/msg/CameraInfo",
                "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\n"
                "float64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\n"
                "uint32 binning_y\nsensor_msgs/RegionOfInterest roi\n",
                withHeader({{"sensor_msgs/RegionOfInterest",
                             "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\n"
                             "bool do_rectify\n"}}));
    return s;
}

const Ros2Schema& lidarStatus() {
    static const Ros2Schema s = compose("livgm_msgs/msg/LidarStatus", lidarStatusMsg(), kHeaderDeps);
    return s;
}

const Ros2Schema& cameraStatus() {
    static const Ros2Schema s =
        compose("livgm_msgs/msg/CameraStatus", cameraStatusMsg(), kHeaderDeps);
    return s;
}

const Ros2Schema& frameInfo() {
    static const Ros2Schema s = compose("livgm_msgs/msg/FrameInfo", frameInfoMsg(), kHeaderDeps);
    return s;
}

const Ros2Schema& triggerEvent() {
    static const Ros2Schema s = compose("livgm_msgs/msg/TriggerEvent", triggerEventMsg(), kHeaderDeps);
    return s;
}

const Ros2Schema& syncStatus() {
    static const Ros2Schema s = compose("livgm_msgs/msg/SyncStatus", syncStatusMsg(),
                                        withHeader({{"livgm_msgs/ClockState", clockStateMsg()}}));
    return s;
}

const Ros2Schema& imuStatus() {
    static const Ros2Schema s = compose("livgm_msgs/msg/ImuStatus", imuStatusMsg(), kHeaderDeps);
    return s;
}

const Ros2Schema& scanInfo() {
    static const Ros2Schema s = compose("livgm_msgs/msg/ScanInfo", scanInfoMsg(), kHeaderDeps);
    return s;
}

}  // namespace livgm::recorder::schemas

namespace livgm::recorder {

const std::string& ros2SensorQosYaml() {
    static const std::string kDurationMax = "    sec: 2147483647\n    nsec: 4294967295\n";
    static const std::string kYaml =
        "- history: 1\n  depth: 0\n  reliability: 2\n  durability: 2\n  deadline:\n" +
        kDurationMax + "  lifespan:\n" + kDurationMax +
        "  liveliness: 1\n  liveliness_lease_duration:\n" + kDurationMax +
        "  avoid_ros_namespace_conventions: false\n";
    return kYaml;
}

}  // namespace livgm::recorder
