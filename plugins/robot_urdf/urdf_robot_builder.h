#pragma once

// The "urdf" robot kind: an arm from a URDF read by a robot importer (importer_urdf). Links
// joined by fixed joints are lumped into one rigid body, every other joint becomes a scene
// joint held by point constraints (SPEC §1), the base is fixed to the world or to a (moving)
// body, and every link stays a frame on its body, so that the end effector is a frame. Goals:
// an end-effector pose (in the world or on a body), a joint configuration, or the end of the
// sampler's path.

#include "protoplan/robot_builder.h"

namespace protoplan::plugins::robot_urdf {

class UrdfRobotBuilder final : public sdk::RobotBuilderProvider {
public:
    sdk::ProviderInfo info() const override;

protected:
    std::optional<sdk::RobotBuild> doBuild(const sdk::RobotBuildRequest& request) const override;
};

}  // namespace protoplan::plugins::robot_urdf
