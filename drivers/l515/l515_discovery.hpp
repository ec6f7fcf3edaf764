// SPDX-License-Identifier: MIT
// Finding the L515's video nodes without librealsense: walk /sys/class/video4linux, keep the
// nodes whose USB device is an L515 (VID:PID 8086:0b64; 0b3d pre-production, 0b68 the L535),
// read the interface number, the node index (0: the stream, 1: its metadata node) and the
// camera's USB serial, and sort them numerically (video10 after video2), as librealsense does.
// Which node carries which stream is then asked of the node itself (VIDIOC_ENUM_FMT).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "l515_formats.hpp"
#include "video_device.hpp"

namespace livgm::drivers::l515 {

struct VideoNodeInfo {
    std::string devicePath;  // /dev/videoN
    std::string name;        // the node's name in sysfs ("Intel(R) RealSense(TM) 515")
    uint16_t vendor = 0, product = 0;
    int interfaceNumber = -1;
    int index = 0;           // 0 for a capture node, 1 for the metadata node after it
    std::string serial;      // the USB device's serial number
};

// "usb:v8086p0B64d0100dcEFdsc02dp01ic0Eisc01ip00in00" -> {0x8086, 0x0b64}.
std::optional<std::pair<uint16_t, uint16_t>> parseUsbModalias(std::string_view modalias);
bool isL515(uint16_t vendor, uint16_t product);

// The L515 nodes under `sysRoot` (normally "/sys"); device paths under `devRoot` ("/dev").
std::vector<VideoNodeInfo> findL515Nodes(const std::string& sysRoot, const std::string& devRoot);

// The pixel formats a node offers (VIDIOC_ENUM_FMT), or why it would not say.
core::Result<std::vector<uint32_t>> offeredFormats(VideoDevice& device);

// `node` if it is a streaming capture node that offers the stream's fourcc; else why not.
core::Result<std::unique_ptr<VideoDevice>> checkL515Node(StreamKind kind, std::unique_ptr<VideoDevice> node);

// Opens the node of `kind`: `device` is a path (/dev/l515-depth, /dev/video2), or "auto" (the
// first L515 node, of the camera with `serial` when one is given, that offers the stream's
// fourcc). The error lists what was found, so the operator sees which camera or node is off.
core::Result<std::unique_ptr<VideoDevice>> openL515Node(StreamKind kind, const std::string& device,
                                                        const std::string& serial, const std::string& sysRoot,
                                                        const std::string& devRoot, const VideoDeviceOpener& open);

}  // namespace livgm::drivers::l515
