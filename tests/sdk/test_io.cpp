#include "protoplan/util/io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using protoplan::sdk::writeFileAtomically;

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

TEST(AtomicFile, WritesReplacesAndLeavesNoTemporaries) {
    const fs::path dir = fs::temp_directory_path() / ("protoplan_atomic_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const fs::path f = dir / "sub" / "metrics.json";
    EXPECT_EQ(writeFileAtomically(f.string(), "first"), "");
    EXPECT_EQ(slurp(f), "first");
    EXPECT_EQ(writeFileAtomically(f.string(), std::string(100000, 'x')), "");
    EXPECT_EQ(slurp(f).size(), 100000u);
    int entries = 0;
    for (const auto& e : fs::directory_iterator(dir / "sub")) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 1);
    fs::remove_all(dir);
}

TEST(AtomicFile, FailureSaysWhereAndKeepsTheOldFile) {
    const fs::path dir = fs::temp_directory_path() / ("protoplan_atomic_ro_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path f = dir / "a.txt";
    ASSERT_EQ(writeFileAtomically(f.string(), "old"), "");
    const std::string err = writeFileAtomically((dir / "a.txt" / "cannot_be_a_dir" / "x").string(), "new");
    EXPECT_NE(err.find("a.txt"), std::string::npos) << err;
    EXPECT_EQ(slurp(f), "old");
    fs::remove_all(dir);
}

}  // namespace
