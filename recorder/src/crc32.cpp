// SPDX-License-Identifier: MIT
#include "crc32.hpp"

#include <zlib.h>

#include <algorithm>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace livgm::recorder {
namespace {

uint32_t zlibCrc32(uint32_t crc, std::span<const uint8_t> bytes) {
    // zlib takes a uInt length; feed huge spans in pieces.
    while (!bytes.empty()) {
        const size_t n = std::min<size_t>(bytes.size(), 1u << 30);
        crc = static_cast<uint32_t>(::crc32(crc, bytes.data(), static_cast<uInt>(n)));
        bytes = bytes.subspan(n);
    }
    return crc;
}

#if defined(__x86_64__)
// Folding: a 16-byte block A followed by D more bytes has the CRC that A * x^(8D) mod P, put in
// their place, has. With A's first 8 bytes (its high-degree half, bit-reflected) times
// reflect(x^(8D+32) mod P) << 1 and its last 8 times reflect(x^(8D-32) mod P) << 1, each a
// carry-less 64 x 33-bit product, the sum is such a block. The constants were computed from
// P = 0x104C11DB7 and checked by brute force against the bitwise CRC.
constexpr uint64_t kFold64First = 0x154442bd4;  // D = 64: x^544
constexpr uint64_t kFold64Last = 0x1c6e41596;   //         x^480
constexpr uint64_t kFold16First = 0x1751997d0;  // D = 16: x^160
constexpr uint64_t kFold16Last = 0x0ccaa009e;   //         x^96

__attribute__((target("sse2,pclmul"))) inline __m128i fold(__m128i a, __m128i constants) {
    return _mm_xor_si128(_mm_clmulepi64_si128(a, constants, 0x00),
                         _mm_clmulepi64_si128(a, constants, 0x11));
}

__attribute__((target("sse2,pclmul"))) uint32_t foldingCrc32(uint32_t crc,
                                                            std::span<const uint8_t> bytes) {
    const uint8_t* p = bytes.data();
    size_t n = bytes.size();
    const auto load = [](const uint8_t* at) {
        return _mm_loadu_si128(reinterpret_cast<const __m128i*>(at));
    };
    // Four blocks at a time, each folded 64 bytes on, so four multiplications are in flight.
    // The register starts inverted (zlib's convention), which is the first 4 bytes xored.
    __m128i x[4] = {_mm_xor_si128(load(p), _mm_cvtsi32_si128(static_cast<int>(~crc))),
                    load(p + 16), load(p + 32), load(p + 48)};
    p += 64, n -= 64;
    const __m128i by64 = _mm_set_epi64x(kFold64Last, kFold64First);
    for (; n >= 64; p += 64, n -= 64) {
        for (int i = 0; i < 4; ++i) x[i] = _mm_xor_si128(fold(x[i], by64), load(p + 16 * i));
    }
    const __m128i by16 = _mm_set_epi64x(kFold16Last, kFold16First);
    __m128i a = x[0];
    for (int i = 1; i < 4; ++i) a = _mm_xor_si128(fold(a, by16), x[i]);
    for (; n >= 16; p += 16, n -= 16) a = _mm_xor_si128(fold(a, by16), load(p));
    // The last block and the bytes after it, through zlib: the register is already inverted
    // and the folded block holds it, so zlib starts from an inverted zero.
    uint8_t last[16];
    _mm_storeu_si128(reinterpret_cast<__m128i*>(last), a);
    const uint32_t folded = zlibCrc32(0xFFFFFFFFu, last);
    return zlibCrc32(folded, {p, n});
}

bool hasCarrylessMultiply() {
    static const bool has = __builtin_cpu_supports("pclmul");
    return has;
}
#endif

}  // namespace

uint32_t crc32Update(uint32_t crc, std::span<const uint8_t> bytes) {
#if defined(__x86_64__)
    if (bytes.size() >= 64 && hasCarrylessMultiply()) return foldingCrc32(crc, bytes);
#endif
    return zlibCrc32(crc, bytes);
}

}  // namespace livgm::recorder
