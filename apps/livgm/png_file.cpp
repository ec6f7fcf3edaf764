// SPDX-License-Identifier: MIT
#include "png_file.hpp"

#include <zlib.h>

#include <fstream>

namespace livgm::apps {
namespace {

void putU32(std::vector<uint8_t>& out, uint32_t v) {
    for (int i = 3; i >= 0; --i)
        out.push_back(static_cast<uint8_t>(v >> (8 * i)));  // PNG is big-endian
}

void chunk(std::ofstream& out, const char* type, const std::vector<uint8_t>& data) {
    std::vector<uint8_t> bytes;
    putU32(bytes, static_cast<uint32_t>(data.size()));
    bytes.insert(bytes.end(), type, type + 4);
    bytes.insert(bytes.end(), data.begin(), data.end());
    putU32(bytes,
           static_cast<uint32_t>(crc32(0, bytes.data() + 4, static_cast<uInt>(bytes.size() - 4))));
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

core::Status writePng(const std::string& path, uint32_t width, uint32_t height, int channels,
                      const std::vector<uint8_t>& pixels) {
    std::vector<uint8_t> raw;
    raw.reserve((static_cast<size_t>(width) * channels + 1) * height);
    for (uint32_t y = 0; y < height; ++y) {
        raw.push_back(0);  // filter: none
        const auto* row = pixels.data() + static_cast<size_t>(y) * width * channels;
        raw.insert(raw.end(), row, row + static_cast<size_t>(width) * channels);
    }
    uLongf size = compressBound(static_cast<uLong>(raw.size()));
    std::vector<uint8_t> packed(size);
    if (compress2(packed.data(), &size, raw.data(), static_cast<uLong>(raw.size()), 3) != Z_OK) {
        return core::Status(core::StatusCode::Internal, "PNG compression failed for " + path);
    }
    packed.resize(size);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) return core::Status(core::StatusCode::IoError, "cannot write " + path);
    const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    out.write(reinterpret_cast<const char*>(signature), 8);
    std::vector<uint8_t> header;
    putU32(header, width);
    putU32(header, height);
    header.insert(header.end(), {8, static_cast<uint8_t>(channels == 3 ? 2 : 0), 0, 0, 0});
    chunk(out, "IHDR", header);
    chunk(out, "IDAT", packed);
    chunk(out, "IEND", {});
    if (!out.flush()) return core::Status(core::StatusCode::IoError, "writing " + path + " failed");
    return core::Status::ok();
}

std::vector<uint8_t> rgbFromBayerRggb(uint32_t width, uint32_t height, uint32_t step,
                                      const std::vector<uint8_t>& bayer) {
    std::vector<uint8_t> rgb(static_cast<size_t>(width) * height * 3);
    for (uint32_t y = 0; y + 1 < height; y += 2) {
        for (uint32_t x = 0; x + 1 < width; x += 2) {
            const uint8_t* top = &bayer[static_cast<size_t>(y) * step + x];
            const uint8_t* bottom = top + step;
            const uint8_t r = top[0], g = static_cast<uint8_t>((top[1] + bottom[0] + 1) / 2),
                          b = bottom[1];
            for (uint32_t dy = 0; dy < 2; ++dy) {
                for (uint32_t dx = 0; dx < 2; ++dx) {
                    uint8_t* out = &rgb[((static_cast<size_t>(y) + dy) * width + x + dx) * 3];
                    out[0] = r, out[1] = g, out[2] = b;
                }
            }
        }
    }
    return rgb;
}

}  // namespace livgm::apps
