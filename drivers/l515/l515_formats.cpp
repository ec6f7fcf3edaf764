// SPDX-License-Identifier: MIT
#include "l515_formats.hpp"

#include <linux/videodev2.h>

#include <algorithm>
#include <cmath>

namespace livgm::drivers::l515 {

std::optional<StreamKind> streamKindOf(const std::string& encoding) {
    if (encoding == "16UC1") return StreamKind::Depth;
    if (encoding == "mono8") return StreamKind::Infrared;
    if (encoding == "rgb8") return StreamKind::Color;
    return std::nullopt;
}

const char* toString(StreamKind kind) {
    switch (kind) {
        case StreamKind::Depth: return "depth";
        case StreamKind::Infrared: return "infrared";
        case StreamKind::Color: return "colour";
    }
    return "?";
}

uint32_t fourccOf(StreamKind kind) {
    switch (kind) {
        case StreamKind::Depth: return V4L2_PIX_FMT_Z16;
        case StreamKind::Infrared: return V4L2_PIX_FMT_GREY;
        case StreamKind::Color: return V4L2_PIX_FMT_YUYV;
    }
    return 0;
}

uint32_t bytesPerPixelOf(uint32_t fourcc) { return fourcc == V4L2_PIX_FMT_GREY ? 1 : 2; }

std::string fourccText(uint32_t fourcc) {
    std::string text(4, '?');
    for (int i = 0; i < 4; ++i) {
        const char c = static_cast<char>((fourcc >> (8 * i)) & 0xFF);
        if (c >= 32 && c < 127) text[i] = c;
    }
    return text;
}

const std::vector<std::pair<uint32_t, uint32_t>>& l515Sizes(StreamKind kind) {
    static const std::vector<std::pair<uint32_t, uint32_t>> depth = {{1024, 768}, {640, 480}, {320, 240}};
    static const std::vector<std::pair<uint32_t, uint32_t>> color = {{1920, 1080}, {1280, 720}, {960, 540}};
    return kind == StreamKind::Color ? color : depth;
}

void quarterMillimetresToMillimetres(const uint16_t* raw, uint16_t* millimetres, size_t count) {
    // (raw + 2) / 4 rounds half up; the sum fits: 65535 + 2 is computed in 32 bits.
    for (size_t i = 0; i < count; ++i) millimetres[i] = static_cast<uint16_t>((uint32_t{raw[i]} + 2) / 4);
}

void rgbToYuyv(const uint8_t* rgb, uint8_t* yuyv, uint32_t width, uint32_t height) {
    const auto clampByte = [](double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
    const auto luma = [](const uint8_t* p) { return 16 + 0.2568 * p[0] + 0.5041 * p[1] + 0.0979 * p[2]; };
    for (uint32_t v = 0; v < height; ++v) {
        const uint8_t* in = rgb + static_cast<size_t>(v) * width * 3;
        uint8_t* out = yuyv + static_cast<size_t>(v) * width * 2;
        for (uint32_t u = 0; u + 1 < width; u += 2, in += 6, out += 4) {
            const double r = (in[0] + in[3]) / 2.0, g = (in[1] + in[4]) / 2.0, b = (in[2] + in[5]) / 2.0;
            out[0] = clampByte(luma(in));
            out[1] = clampByte(128 - 0.1482 * r - 0.2910 * g + 0.4392 * b);
            out[2] = clampByte(luma(in + 3));
            out[3] = clampByte(128 + 0.4392 * r - 0.3678 * g - 0.0714 * b);
        }
    }
}

}  // namespace livgm::drivers::l515
