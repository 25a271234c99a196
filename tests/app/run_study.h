#pragma once

// Runs a compiled study to its end in-process, as `protoplan run` does (no outputs written);
// components and preparation must succeed (checked with gtest).

#include "engine/components.h"
#include "engine/engine.h"

#include <gtest/gtest.h>

#include <string>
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

}  // namespace protoplan::testing_support
