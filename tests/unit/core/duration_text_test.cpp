#include "livgm/core/duration_text.hpp"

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

}  // namespace livgm::core
