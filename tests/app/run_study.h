#pragma once

// Runs a compiled study to its end in-process, as `protoplan run` does (no outputs written);
// components and preparation must succeed (checked with gtest).

#include "engine/components.h"
#include "engine/engine.h"

#include "plugins/plugin_registry.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

namespace protoplan::testing_support {

inline app::RunResult runStudy(const sdk::SceneModel& model, const app::PluginRegistry& registry,
                               const app::RunOptions& options = {}) {
    sdk::Diagnostics diag;
    auto components = app::createComponents(model, registry, diag);
    EXPECT_TRUE(components) << diag.format();
    if (!components) return {};
    app::Engine engine(model, *components, options);
    std::vector<std::string> log;
    EXPECT_TRUE(engine.prepare(diag, log)) << diag.format();
    return engine.run([](const app::Progress&) {});
}

/// The same with the run options the study asks for (backtracks, clearance interval, route).
inline app::RunResult runStudy(const app::LoadedStudy& study, const app::PluginRegistry& registry) {
    return runStudy(*study.model, registry, app::runOptionsOf(study.engine));
}

/// A fixture for tests that compile and run studies: the first-party plugins loaded once per
/// suite (registry_), and a fresh temporary directory per test (dir_, removed after it), named
/// protoplan_<prefix>_<pid>.
class StudyTest : public ::testing::Test {
protected:
    explicit StudyTest(std::string prefix) : prefix_(std::move(prefix)) {}
    static void SetUpTestSuite() {
        registry_ = new app::PluginRegistry;
        registry_->loadDirectories({PROTOPLAN_PLUGIN_DIR});
    }
    static void TearDownTestSuite() {
        delete registry_;
        registry_ = nullptr;
    }
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() / ("protoplan_" + prefix_ + "_" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    inline static app::PluginRegistry* registry_ = nullptr;
    std::filesystem::path dir_;

private:
    std::string prefix_;
};

}  // namespace protoplan::testing_support
