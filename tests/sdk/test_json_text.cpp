#include "protoplan/util/json_text.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

namespace {

using protoplan::sdk::JsonLimits;
using protoplan::sdk::JsonText;

const char* kDoc = R"({
  "a": 1,
  "b": { "c": [10, {"d": "x/y"}, 30],
         "e~f": true },
  "g": []
})";

TEST(JsonText, ValuesAndKeysLikeTheLocator) {
    const JsonText t(kDoc);
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(t.json()["a"], 1);
    EXPECT_EQ(t.value("").line, 1);
    EXPECT_EQ(t.value("/a").line, 2);
    EXPECT_EQ(t.value("/a").column, 8);
    EXPECT_EQ(t.key("/a").column, 3);
    EXPECT_EQ(t.value("/b/c/0").column, 16);
    EXPECT_EQ(t.value("/b/c/2").column, 34);
    EXPECT_EQ(t.value("/b/c/1/d").column, 26);
    EXPECT_EQ(t.key("/b/e~0f").line, 4);
    EXPECT_EQ(t.key("/b/e~0f").column, 10);
    EXPECT_EQ(t.value("/g").line, 5);
    // unknown pointers fall back to their nearest ancestor
    EXPECT_EQ(t.value("/b/c/7").column, t.value("/b/c").column);
    EXPECT_EQ(t.value("/nothing/here").line, 1);
    EXPECT_EQ(t.position(8).line, 2);
}

TEST(JsonText, DuplicateKeysAreProblemsAtTheSecondOne) {
    const JsonText t("{\"a\": 1,\n \"b\": {\"x\": 1, \"x\": 2},\n \"a\": 3}");
    ASSERT_EQ(t.problems().size(), 2u);
    EXPECT_EQ(t.problems()[0].pointer, "/b/x");
    EXPECT_EQ(t.problems()[0].pos.line, 2);
    EXPECT_EQ(t.problems()[0].pos.column, 16);
    EXPECT_EQ(t.problems()[0].message, "duplicate key \"x\" (first at line 2, column 8); a key may appear only once in an object");
    EXPECT_EQ(t.problems()[1].pointer, "/a");
    EXPECT_TRUE(t.json().is_null());
    // the same key in two objects is fine
    EXPECT_TRUE(JsonText(R"([{"x": 1}, {"x": 2}])").ok());
}

TEST(JsonText, NestingSizeAndNumbersHaveLimits) {
    JsonLimits l;
    l.maxDepth = 3;
    l.what = "a test";
    EXPECT_TRUE(JsonText("[[[1]]]", l).ok());
    const JsonText deep("[[[[1]]]]", l);
    ASSERT_EQ(deep.problems().size(), 1u);
    EXPECT_EQ(deep.problems()[0].message, "arrays and objects nested deeper than 3 levels, the limit for a test");
    EXPECT_EQ(deep.problems()[0].pos.column, 4);
    // 100,000 levels: no recursion anywhere
    EXPECT_FALSE(JsonText(std::string(100000, '[') + std::string(100000, ']')).ok());
    l.maxBytes = 4;
    EXPECT_EQ(JsonText("[1, 2]", l).problems()[0].message, "a test is 6 bytes, more than the limit of 4 bytes");
    const JsonText big("{\"x\": [1, -2e400]}");
    ASSERT_EQ(big.problems().size(), 1u);
    EXPECT_EQ(big.problems()[0].message, "number -2e400 is beyond the range of a double (magnitude at most 1.8e308)");
    EXPECT_EQ(big.problems()[0].pos.column, 11);
    const JsonText bad("{\"x\": }");
    ASSERT_EQ(bad.problems().size(), 1u);
    EXPECT_EQ(bad.problems()[0].message.rfind("not valid JSON: syntax error", 0), 0u) << bad.problems()[0].message;
}

TEST(JsonText, PositionLookupsAreCheapForManyKeys) {
    std::string text = "{";
    for (int i = 0; i < 200000; ++i) text += std::string(i ? "," : "") + "\n\"k" + std::to_string(i) + "\": " + std::to_string(i);
    text += "}";
    const JsonText t(text);
    ASSERT_TRUE(t.ok());
    for (int i = 0; i < 200000; i += 997) EXPECT_EQ(t.key("/k" + std::to_string(i)).line, i + 2);
}

TEST(ReadRegularFile, RefusesWhatIsNotAPlainFileOrTooLarge) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("protoplan_read_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::string why;
    EXPECT_FALSE(protoplan::sdk::readRegularFile((dir / "none").string(), 100, why));
    EXPECT_EQ(why, "does not exist");
    EXPECT_FALSE(protoplan::sdk::readRegularFile(dir.string(), 100, why));
    EXPECT_EQ(why, "is a directory, not a file");
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    EXPECT_FALSE(protoplan::sdk::readRegularFile((dir / "fifo").string(), 100, why));
    EXPECT_EQ(why, "is not a regular file (a FIFO)");
    EXPECT_FALSE(protoplan::sdk::readRegularFile("/dev/zero", 100, why));
    EXPECT_EQ(why, "is not a regular file (a device)");
    std::ofstream(dir / "f") << "12345";
    EXPECT_FALSE(protoplan::sdk::readRegularFile((dir / "f").string(), 4, why));
    EXPECT_EQ(why, "is 5 bytes, more than the limit of 4 bytes");
    EXPECT_EQ(*protoplan::sdk::readRegularFile((dir / "f").string(), 5, why), "12345");
    fs::remove_all(dir);
}

}  // namespace
