#include "protoplan/util/json_locator.h"

#include <gtest/gtest.h>

namespace {

using protoplan::sdk::JsonLocator;

const char* kDoc = R"({
  "a": 1,
  "b": { "c": [10, {"d": "x/y"}, 30],
         "e~f": true },
  "g": []
})";

TEST(JsonLocator, ValuesAndKeys) {
    JsonLocator loc(kDoc);
    EXPECT_EQ(loc.value("").line, 1);
    EXPECT_EQ(loc.value("/a").line, 2);
    EXPECT_EQ(loc.value("/a").column, 8);
    EXPECT_EQ(loc.key("/a").column, 3);
    EXPECT_EQ(loc.value("/b/c/0").column, 16);
    EXPECT_EQ(loc.value("/b/c/2").column, 34);
    EXPECT_EQ(loc.value("/b/c/1/d").column, 26);
    EXPECT_EQ(loc.key("/b/e~0f").line, 4);
    EXPECT_EQ(loc.key("/b/e~0f").column, 10);
    EXPECT_EQ(loc.value("/g").line, 5);
}

TEST(JsonLocator, UnknownPointersFallBackToTheirParent) {
    JsonLocator loc(kDoc);
    EXPECT_EQ(loc.value("/b/c/7").line, loc.value("/b/c").line);
    EXPECT_EQ(loc.value("/b/c/7").column, loc.value("/b/c").column);
    EXPECT_EQ(loc.value("/nothing/here").line, 1);
}

TEST(JsonLocator, OffsetToPosition) {
    const auto p = JsonLocator::position("ab\ncd\n\nef", 8);
    EXPECT_EQ(p.line, 4);
    EXPECT_EQ(p.column, 2);
}

}  // namespace
