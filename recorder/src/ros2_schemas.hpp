// SPDX-License-Identifier: MIT
// ros2msg schema texts of the sensor_msgs types we record.
#pragma once

#include "livgm/recorder/ros2_encoding.hpp"

namespace livgm::recorder::schemas {

const Ros2Schema& pointCloud2();
const Ros2Schema& imu();
const Ros2Schema& image();
const Ros2Schema& compressedImage();
const Ros2Schema& cameraInfo();
const Ros2Schema& lidarStatus();
const Ros2Schema& scanInfo();
const Ros2Schema& cameraStatus();
const Ros2Schema& frameInfo();
const Ros2Schema& triggerEvent();
const Ros2Schema& syncStatus();
const Ros2Schema& imuStatus();

// The text of recorder/msg/LidarStatus.msg, generated at build time.
const char* lidarStatusMsg();
const char* scanInfoMsg();
const char* cameraStatusMsg();
const char* frameInfoMsg();
const char* triggerEventMsg();
const char* clockStateMsg();
const char* syncStatusMsg();
const char* imuStatusMsg();

}  // namespace livgm::recorder::schemas
