// SPDX-License-Identifier: MIT
#include "compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

namespace livgm::recorder {

using core::Result;
using core::Status;
using core::StatusCode;

const char* compressionName(Compression compression) {
    switch (compression) {
        case Compression::None:
            return "";
        case Compression::Zstd:
            return "zstd";
        case Compression::Lz4:
            return "lz4";
    }
    return "";
}

bool compressionFromName(const std::string& name, Compression& out) {
    if (name.empty() || name == "none")
        out = Compression::None;
    else if (name == "zstd")
        out = Compression::Zstd;
    else if (name == "lz4")
        out = Compression::Lz4;
    else
        return false;
    return true;
}

Status compressAppend(Compression compression, std::span<const uint8_t> data, int zstdLevel,
                      std::vector<uint8_t>& out) {
    const size_t at = out.size();
    switch (compression) {
        case Compression::None:
            out.insert(out.end(), data.begin(), data.end());
            return Status::ok();
        case Compression::Zstd: {
            out.resize(at + ZSTD_compressBound(data.size()));
            const size_t n =
                ZSTD_compress(out.data() + at, out.size() - at, data.data(), data.size(), zstdLevel);
            if (ZSTD_isError(n)) {
                out.resize(at);
                return Status(StatusCode::Internal,
                              std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
            }
            out.resize(at + n);
            return Status::ok();
        }
        case Compression::Lz4: {
            LZ4F_preferences_t prefs{};
            prefs.frameInfo.contentSize = data.size();  // lets readers size their buffer
            out.resize(at + LZ4F_compressFrameBound(data.size(), &prefs));
            const size_t n = LZ4F_compressFrame(out.data() + at, out.size() - at, data.data(),
                                                data.size(), &prefs);
            if (LZ4F_isError(n)) {
                out.resize(at);
                return Status(StatusCode::Internal,
                              std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
            }
            out.resize(at + n);
            return Status::ok();
        }
    }
    return Status(StatusCode::Internal, "unknown compression");
}

namespace {

Result<std::vector<uint8_t>> decompressLz4Frame(std::span<const uint8_t> data, uint64_t size) {
    LZ4F_dctx* context = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION))) {
        return Status(StatusCode::Internal, "cannot create an lz4 decompression context");
    }
    std::vector<uint8_t> out(size);
    size_t produced = 0;
    size_t consumed = 0;
    size_t hint = 1;
    while (hint != 0 && consumed < data.size()) {
        size_t outSize = out.size() - produced;
        size_t inSize = data.size() - consumed;
        hint = LZ4F_decompress(context, out.data() + produced, &outSize, data.data() + consumed,
                               &inSize, nullptr);
        if (LZ4F_isError(hint)) {
            LZ4F_freeDecompressionContext(context);
            return Status(StatusCode::Corrupt,
                          std::string("lz4 chunk does not decompress: ") + LZ4F_getErrorName(hint));
        }
        produced += outSize;
        consumed += inSize;
        if (outSize == 0 && inSize == 0) break;  // no progress: the output is full
    }
    LZ4F_freeDecompressionContext(context);
    if (hint != 0 || produced != size) {
        return Status(StatusCode::Corrupt, "lz4 chunk decompresses to " + std::to_string(produced) +
                                               " bytes, the chunk header says " +
                                               std::to_string(size));
    }
    return out;
}

}  // namespace

Result<std::vector<uint8_t>> decompress(const std::string& name, std::span<const uint8_t> data,
                                        uint64_t uncompressedSize) {
    // A chunk header is untrusted input: refuse sizes no recorder of ours would write.
    constexpr uint64_t kMaxChunk = 1ull << 32;
    if (uncompressedSize > kMaxChunk) {
        return Status(StatusCode::Corrupt, "chunk claims " + std::to_string(uncompressedSize) +
                                               " uncompressed bytes, more than 4 GiB");
    }
    if (name.empty()) {
        if (data.size() != uncompressedSize) {
            return Status(StatusCode::Corrupt,
                          "uncompressed chunk length does not match its header");
        }
        return std::vector<uint8_t>(data.begin(), data.end());
    }
    if (name == "zstd") {
        // Check the size against the frame's own before allocating it: a damaged header could
        // otherwise ask for gigabytes (found by mcap_reader_fuzz).
        const unsigned long long declared = ZSTD_getFrameContentSize(data.data(), data.size());
        if (declared == ZSTD_CONTENTSIZE_ERROR) return Status(StatusCode::Corrupt, "zstd chunk is not a zstd frame");
        if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != uncompressedSize) {
            return Status(StatusCode::Corrupt, "zstd chunk holds " + std::to_string(declared) +
                                                   " bytes, the chunk header says " + std::to_string(uncompressedSize));
        }
        if (declared == ZSTD_CONTENTSIZE_UNKNOWN && uncompressedSize > data.size() * 1024 + (1u << 20)) {
            return Status(StatusCode::Corrupt, "zstd chunk of unknown size claims " + std::to_string(uncompressedSize) +
                                                   " bytes from " + std::to_string(data.size()));
        }
        std::vector<uint8_t> out(uncompressedSize);
        const size_t n = ZSTD_decompress(out.data(), out.size(), data.data(), data.size());
        if (ZSTD_isError(n) || n != uncompressedSize) {
            return Status(StatusCode::Corrupt,
                          std::string("zstd chunk does not decompress: ") +
                              (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "wrong size"));
        }
        return out;
    }
    if (name == "lz4") {
        // lz4 cannot expand data more than about 255 times.
        if (uncompressedSize > data.size() * 256 + (1u << 16)) {
            return Status(StatusCode::Corrupt, "lz4 chunk claims " + std::to_string(uncompressedSize) +
                                                   " bytes from " + std::to_string(data.size()) + ", more than lz4 can hold");
        }
        return decompressLz4Frame(data, uncompressedSize);
    }
    return Status(StatusCode::Corrupt,
                  "chunk uses compression '" + name +
                      "', which this reader does not know (zstd, lz4 or none)");
}

}  // namespace livgm::recorder
