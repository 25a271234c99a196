#include "plugins/plugin_registry.h"

#include "protoplan/version.h"

#include <gtest/gtest.h>

#include <map>

namespace {

using protoplan::app::PluginRegistry;
using protoplan::sdk::ProviderKind;

std::map<std::string, std::string> rejectionsByFile(const PluginRegistry& r) {
    std::map<std::string, std::string> out;
    for (const auto& x : r.rejections()) out[x.path.substr(x.path.rfind('/') + 1)] = x.reason;
    return out;
}

class BrokenPlugins : public ::testing::Test {
protected:
    void SetUp() override { registry_.loadDirectories({PROTOPLAN_PLUGIN_DIR, PROTOPLAN_BROKEN_PLUGIN_DIR}); }
    std::string reason(const std::string& file) {
        auto all = rejectionsByFile(registry_);
        auto it = all.find(file);
        return it == all.end() ? "<accepted>" : it->second;
    }
    PluginRegistry registry_;
};

TEST_F(BrokenPlugins, EveryBrokenLibraryIsRejectedWithItsReason) {
    // The broken plugins are built for the host's SDK but for what each breaks (tests/plugins_broken).
    const std::string major = std::to_string(PROTOPLAN_SDK_VERSION_MAJOR), minor = std::to_string(PROTOPLAN_SDK_VERSION_MINOR);
    const std::string host = major + "." + minor;
    EXPECT_EQ(reason("broken_wrong_iid.so"),
              "plugin IID is \"org.example.NotProtoplan/1\", expected \"org.protoplan.PluginFactory/" + major + "\"");
    EXPECT_EQ(reason("broken_sdk_major.so"), "built for SDK " + std::to_string(PROTOPLAN_SDK_VERSION_MAJOR - 1) + "." + minor +
                                                 "; this host has SDK " + host + " (the major version must match)");
    EXPECT_EQ(reason("broken_newer_minor.so"), "built for SDK " + major + ".99, newer than this host's SDK " + host +
                                                   " (a plugin's minor version must not exceed the host's)");
    EXPECT_EQ(reason("broken_abi_tag.so").rfind("ABI tag \"msvc19-msvcrt-debug-eigen32\" differs from the host's \"", 0), 0u)
        << reason("broken_abi_tag.so");
    EXPECT_EQ(reason("broken_duplicate.so").rfind("provider sampler \"waypoints\" is already provided by ", 0), 0u)
        << reason("broken_duplicate.so");
    EXPECT_EQ(reason("broken_metadata_mismatch.so"),
              "metadata lists providers {sampler:ghost@0.1.0, sampler:metadata_mismatch@0.1.0} but the library "
              "provides {sampler:metadata_mismatch@0.1.0}");
    EXPECT_EQ(reason("not_a_plugin.so"), "not a Qt plugin (the library has no Qt plugin metadata)");
    EXPECT_EQ(reason("garbage.so"), "not a Qt plugin (the library has no Qt plugin metadata)");
    const std::string undefined = reason("broken_undefined_symbol.so");
    EXPECT_EQ(undefined.rfind("cannot load: ", 0), 0u) << undefined;
    EXPECT_NE(undefined.find("protoplan_test_symbol_that_does_not_exist"), std::string::npos) << undefined;
}

TEST_F(BrokenPlugins, TheHostGoesOnWithTheGoodOnes) {
    EXPECT_EQ(reason("valid_test_plugin.so"), "<accepted>");
    EXPECT_TRUE(registry_.find(ProviderKind::Sampler, "valid_test_sampler"));
    EXPECT_TRUE(registry_.find(ProviderKind::Collision, "fcl"));
    EXPECT_TRUE(registry_.find(ProviderKind::Sampler, "waypoints"));
    // The real waypoint sampler won; the duplicate contributed nothing.
    EXPECT_EQ(registry_.find(ProviderKind::Sampler, "waypoints")->library.find("broken"), std::string::npos);
    EXPECT_FALSE(registry_.find(ProviderKind::Sampler, "ghost"));
    EXPECT_FALSE(registry_.find(ProviderKind::Sampler, "wrong_iid"));
    EXPECT_EQ(registry_.rejections().size(), 9u);
}

TEST(PluginRegistry, FirstPartyPluginsProvideEveryKind) {
    PluginRegistry r;
    r.loadDirectories({PROTOPLAN_PLUGIN_DIR});
    EXPECT_TRUE(r.rejections().empty());
    for (auto [kind, name] : std::vector<std::pair<ProviderKind, std::string>>{
             {ProviderKind::Importer, "assimp"}, {ProviderKind::Collision, "fcl"},
             {ProviderKind::Dynamics, "rigid"}, {ProviderKind::Solver, "gauss_seidel"},
             {ProviderKind::Constraint, "goal_attraction"}, {ProviderKind::Constraint, "non_penetration"},
             {ProviderKind::Sampler, "waypoints"}}) {
        const auto* e = r.find(kind, name);
        ASSERT_TRUE(e) << name;
        EXPECT_EQ(e->version, "0.1.0");
    }
}

}  // namespace
