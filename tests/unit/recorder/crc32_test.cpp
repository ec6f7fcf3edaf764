// The recorder's CRC-32 against zlib's, the reference every MCAP reader checks chunks with: any
// length (below, at and above the 64-byte blocks the fast path folds), any alignment, and fed
// in pieces as the reader does.
#include "../../../recorder/src/crc32.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <random>
#include <vector>

namespace livgm::recorder {
namespace {

uint32_t zlibCrc(uint32_t crc, const uint8_t* p, size_t n) {
    return static_cast<uint32_t>(::crc32(crc, p, static_cast<uInt>(n)));
}

TEST(Crc32, IsZlibsForEveryLengthAlignmentAndStart) {
    std::mt19937_64 rng(5);
    std::vector<uint8_t> bytes(70000);
    for (auto& b : bytes) b = static_cast<uint8_t>(rng());
    for (size_t length = 0; length < 600; ++length) {
        for (size_t offset : {0, 1, 7, 15}) {
            const uint32_t start = length % 3 == 0 ? 0 : static_cast<uint32_t>(rng());
            ASSERT_EQ(crc32Update(start, {bytes.data() + offset, length}),
                      zlibCrc(start, bytes.data() + offset, length))
                << length << " bytes at +" << offset;
        }
    }
    for (size_t length : {4096, 65536, 69999}) {
        ASSERT_EQ(crc32Update(0, {bytes.data() + 3, length}), zlibCrc(0, bytes.data() + 3, length));
    }
}

TEST(Crc32, ContinuesAcrossPiecesAsOneSpan) {
    std::mt19937_64 rng(6);
    std::vector<uint8_t> bytes(10000);
    for (auto& b : bytes) b = static_cast<uint8_t>(rng());
    const uint32_t whole = zlibCrc(0, bytes.data(), bytes.size());
    for (size_t cut : {1, 63, 64, 65, 4999, 9999}) {
        const uint32_t first = crc32Update(0, {bytes.data(), cut});
        EXPECT_EQ(crc32Update(first, {bytes.data() + cut, bytes.size() - cut}), whole) << cut;
    }
}

TEST(Crc32, KnownValues) {
    // The CRC-32 check value of "123456789", and of nothing.
    const std::string nine = "123456789";
    EXPECT_EQ(crc32Update(0, {reinterpret_cast<const uint8_t*>(nine.data()), nine.size()}),
              0xCBF43926u);
    EXPECT_EQ(crc32Update(0, {}), 0u);
    // 1 MiB of zeros, through the fast path.
    const std::vector<uint8_t> zeros(1 << 20, 0);
    EXPECT_EQ(crc32Update(0, zeros), zlibCrc(0, zeros.data(), zeros.size()));
}

}  // namespace
}  // namespace livgm::recorder
