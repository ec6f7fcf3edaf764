// SPDX-License-Identifier: MIT
// The L515's streams as V4L2 shows them under uvcvideo (shared/notes/camera-l515-can-sync.md §3):
// which fourcc each carries, the sizes the camera offers, and the conversions from its raw units
// to the message encodings of DESIGN.md §5 (depth 16UC1 in millimetres, colour rgb8).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace livgm::drivers::l515 {

enum class StreamKind { Depth, Infrared, Color };

// The stream a rig-file camera entry asks for, from its encoding: 16UC1 depth, mono8 infrared,
// rgb8 colour; empty for any other encoding.
std::optional<StreamKind> streamKindOf(const std::string& encoding);
const char* toString(StreamKind kind);

// The fourcc a stream's node delivers: 'Z16 ' (depth), 'GREY' (infrared), 'YUYV' (colour).
uint32_t fourccOf(StreamKind kind);
uint32_t bytesPerPixelOf(uint32_t fourcc);
// "Z16 ", "YUYV": the four characters, unprintable ones as '?'.
std::string fourccText(uint32_t fourcc);

// The sizes the L515 offers for a stream at its fixed 30 frames per second, largest first:
// depth and infrared 1024x768, 640x480, 320x240; colour 1920x1080, 1280x720, 960x540.
const std::vector<std::pair<uint32_t, uint32_t>>& l515Sizes(StreamKind kind);
constexpr double kL515FrameRateHz = 30;

// The L515's depth unit is fixed at 0.25 mm per count (Intel, librealsense#8058). Published
// depth is whole millimetres, rounded to nearest; 0 stays 0 (no return).
constexpr double kL515DepthUnitMm = 0.25;
void quarterMillimetresToMillimetres(const uint16_t* raw, uint16_t* millimetres, size_t count);

// Packs rgb8 into YUYV (4:2:2, BT.601 limited range, chroma of each pixel pair averaged): what
// the simulated L515 sends, the inverse of the conversion the driver does with OpenCV.
void rgbToYuyv(const uint8_t* rgb, uint8_t* yuyv, uint32_t width, uint32_t height);

}  // namespace livgm::drivers::l515
