#include "protoplan/util/io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <cstdlib>
#include <optional>
#include <unistd.h>

#include "protoplan/util/hash.h"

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

namespace {

namespace fs = std::filesystem;

// Sets an environment variable for the scope, then restores it.
struct Env {
    std::string name;
    std::optional<std::string> old;
    Env(std::string n, const char* value) : name(std::move(n)) {
        if (const char* o = std::getenv(name.c_str())) old = o;
        if (value) ::setenv(name.c_str(), value, 1);
        else ::unsetenv(name.c_str());
    }
    ~Env() {
        if (old) ::setenv(name.c_str(), old->c_str(), 1);
        else ::unsetenv(name.c_str());
    }
};

TEST(ConfinedFile, WritesBelowTheRootButNeverThroughALink) {
    const fs::path dir = fs::temp_directory_path() / ("protoplan_inside_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "outside");
    EXPECT_EQ(protoplan::sdk::writeFileInside((dir / "run").string(), "frames/main/a.png", "x"), "");
    EXPECT_EQ(slurp(dir / "run" / "frames" / "main" / "a.png"), "x");
    fs::create_symlink(dir / "outside", dir / "run" / "frames" / "side");
    const std::string e = protoplan::sdk::writeFileInside((dir / "run").string(), "frames/side/a.png", "x");
    EXPECT_NE(e.find("frames/side is a symbolic link or not a folder (outputs are never written through links)"), std::string::npos) << e;
    EXPECT_TRUE(fs::is_empty(dir / "outside"));
    std::ofstream(dir / "outside" / "victim") << "keep";
    fs::create_symlink(dir / "outside" / "victim", dir / "run" / "metrics.json");
    EXPECT_EQ(protoplan::sdk::writeFileInside((dir / "run").string(), "metrics.json", "new"), "");
    EXPECT_EQ(slurp(dir / "outside" / "victim"), "keep");
    EXPECT_FALSE(fs::is_symlink(dir / "run" / "metrics.json"));
    for (const char* bad : {"../x", "/etc/x", "a//b", "./a", ""})
        EXPECT_NE(protoplan::sdk::writeFileInside((dir / "run").string(), bad, "x").find("not a path of plain names"), std::string::npos) << bad;
    fs::remove_all(dir);
}

TEST(Cache, EntriesAreCheckedBeforeUseAndEvictedLeastRecentlyUsedFirst) {
    using namespace protoplan::sdk;
    const fs::path dir = fs::temp_directory_path() / ("protoplan_cache_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    Env e1("PROTOPLAN_CACHE_DIR", dir.c_str()), e2("PROTOPLAN_CACHE_MAX_MB", "1"), e3("PROTOPLAN_NO_CACHE", nullptr);
    const std::string k1 = sha256Hex("one"), k2 = sha256Hex("two"), k3 = sha256Hex("three");
    ASSERT_EQ(cacheWrite("tests", k1, std::string(400000, 'a')), "");
    EXPECT_EQ(fs::status(dir / "tests").permissions() & fs::perms::all, fs::perms::owner_all);
    EXPECT_EQ(cacheRead("tests", k1)->size(), 400000u);
    EXPECT_FALSE(cacheRead("tests", k2));
    // A changed payload (same length) fails its SHA-256; a renamed entry its key.
    {
        std::fstream f(dir / "tests" / k1, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(-1, std::ios::end);
        f << 'b';
    }
    EXPECT_FALSE(cacheRead("tests", k1));
    ASSERT_EQ(cacheWrite("tests", k1, std::string(400000, 'a')), "");
    fs::copy_file(dir / "tests" / k1, dir / "tests" / k2);
    EXPECT_FALSE(cacheRead("tests", k2));
    fs::remove(dir / "tests" / k2);
    // LRU: k1 used again before k2 is written, so k2 is older when k3 needs room.
    ASSERT_EQ(cacheWrite("tests", k2, std::string(400000, 'c')), "");
    ASSERT_TRUE(cacheRead("tests", k1));
    ASSERT_EQ(cacheWrite("tests", k3, std::string(400000, 'd')), "");
    EXPECT_TRUE(cacheRead("tests", k1));
    EXPECT_FALSE(cacheRead("tests", k2));
    EXPECT_TRUE(cacheRead("tests", k3));
    EXPECT_NE(cacheWrite("tests", k2, std::string(2000000, 'e')), "");  // larger than the limit
    // A folder others may write into is not trusted.
    fs::permissions(dir / "tests", fs::perms::group_write, fs::perm_options::add);
    EXPECT_FALSE(cacheRead("tests", k1));
    fs::permissions(dir / "tests", fs::perms::group_write, fs::perm_options::remove);
    EXPECT_TRUE(cacheRead("tests", k1));
    EXPECT_FALSE(cacheRead("../tests", k1));
    EXPECT_FALSE(cacheRead("tests", "../../etc/passwd"));
    setCacheEnabled(false);
    EXPECT_EQ(cacheDirectory(), "");
    EXPECT_FALSE(cacheRead("tests", k1));
    setCacheEnabled(true);
    fs::remove_all(dir);
}

TEST(Cache, TheFolderIsPerUserNeverTheSharedTemporaryOne) {
    using namespace protoplan::sdk;
    Env e1("PROTOPLAN_CACHE_DIR", nullptr), e2("XDG_CACHE_HOME", nullptr), e3("HOME", nullptr), e4("PROTOPLAN_NO_CACHE", nullptr);
    const std::string d = cacheDirectory();
    EXPECT_EQ(d.find(fs::temp_directory_path().string()), std::string::npos) << d;
    if (!d.empty()) EXPECT_EQ(d.substr(d.size() - 17), "/.cache/protoplan") << d;
    Env e5("XDG_CACHE_HOME", "/somewhere");
    EXPECT_EQ(cacheDirectory(), "/somewhere/protoplan");
    Env e6("XDG_CACHE_HOME", "relative/path");  // not absolute: ignored, as the XDG spec says
    EXPECT_NE(cacheDirectory(), "relative/path/protoplan");
    Env e7("PROTOPLAN_NO_CACHE", "1");
    EXPECT_EQ(cacheDirectory(), "");
}

}  // namespace
