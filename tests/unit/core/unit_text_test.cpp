#include "livgm/core/unit_text.hpp"

#include <gtest/gtest.h>

namespace livgm::core {

TEST(ParseDuration, AcceptsTheUnitsUsersType) {
    EXPECT_EQ(parseDuration("10s").value(), std::chrono::seconds(10));
    EXPECT_EQ(parseDuration("250ms").value(), std::chrono::milliseconds(250));
    EXPECT_EQ(parseDuration("2m").value(), std::chrono::minutes(2));
    EXPECT_EQ(parseDuration("1h").value(), std::chrono::hours(1));
    EXPECT_EQ(parseDuration("1.5").value(), std::chrono::milliseconds(1500));
}

TEST(ParseDuration, RejectsNonsenseWithAnExample) {
    for (const char* bad : {"", "ten", "10 s", "10parsecs", "-5s", "1e30h"}) {
        const auto r = parseDuration(bad);
        ASSERT_FALSE(r.isOk()) << bad;
        EXPECT_EQ(r.status().code(), StatusCode::InvalidInput);
        EXPECT_NE(r.status().message().find("e.g. 10s"), std::string::npos);
    }
}

TEST(ParseByteSize, AcceptsDecimalAndBinaryUnits) {
    EXPECT_EQ(parseByteSize("500MB").value(), 500'000'000u);
    EXPECT_EQ(parseByteSize("2GB").value(), 2'000'000'000u);
    EXPECT_EQ(parseByteSize("1.5GB").value(), 1'500'000'000u);
    EXPECT_EQ(parseByteSize("512MiB").value(), 512u * 1024 * 1024);
    EXPECT_EQ(parseByteSize("4096").value(), 4096u);
    EXPECT_EQ(parseByteSize("0").value(), 0u);
}

TEST(ParseByteSize, RejectsNonsenseWithAnExample) {
    for (const char* bad : {"", "big", "2 GB", "2gb", "-1MB", "5PB"}) {
        const auto r = parseByteSize(bad);
        ASSERT_FALSE(r.isOk()) << bad;
        EXPECT_NE(r.status().message().find("e.g. 500MB"), std::string::npos);
    }
}

}  // namespace livgm::core
