#pragma once

// A fourth robot kind, out of the host, for the tests: entries with a "box" key are a rigid box
// of the given size and density. It shows that a new kind of robot needs a plugin and no change
// to app/: the host dispatches by key, and the box declares the properties of a rigid body.

#include "protoplan/robot_builder.h"

namespace protoplan::tests::robot_kind {

class BoxRobotBuilder final : public sdk::RobotBuilderProvider {
public:
    sdk::ProviderInfo info() const override;

protected:
    std::optional<sdk::RobotBuild> doBuild(const sdk::RobotBuildRequest& request) const override;
};

}  // namespace protoplan::tests::robot_kind
