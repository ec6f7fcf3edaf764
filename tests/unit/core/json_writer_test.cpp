#include "livgm/core/json_writer.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace livgm::core {

TEST(JsonWriter, NestsAndSeparates) {
    JsonWriter j;
    j.beginObject().field("a", 1).key("b").beginArray().value(true).value("x").endArray();
    j.key("c").beginObject().endObject().endObject();
    EXPECT_EQ(j.str(), "{\n  \"a\": 1,\n  \"b\": [\n    true,\n    \"x\"\n  ],\n  \"c\": {}\n}\n");
}

TEST(JsonWriter, EscapesStringsAndNullsNonFiniteNumbers) {
    JsonWriter j;
    j.beginArray()
        .value("q\"b\\n\n\x01")
        .value(std::numeric_limits<double>::quiet_NaN())
        .endArray();
    EXPECT_EQ(j.str(), "[\n  \"q\\\"b\\\\n\\n\\u0001\",\n  null\n]\n");
}

TEST(JsonWriter, OneLineForJsonLines) {
    JsonWriter j(/*oneLine=*/true);
    j.beginObject().field("a", 1).key("b").beginArray().value("x \\").value(true).endArray();
    j.key("c").beginObject().endObject().endObject();
    EXPECT_EQ(j.str(), "{\"a\": 1,\"b\": [\"x \\\\\",true],\"c\": {}}");
}

}  // namespace livgm::core
