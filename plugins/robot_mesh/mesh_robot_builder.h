#pragma once

// The "mesh" robot kind: a robot entry with a "mesh" is one rigid body (type "rigid": mass
// properties from the closed mesh and a density, or given) or one deformable body (type
// "deformable": the welded mesh is its rest shape, its vertices the simulated points). The goal
// is a pose of the mesh frame's origin; waypoints are positions of it.

#include "protoplan/robot_builder.h"

namespace protoplan::plugins::robot_mesh {

class MeshRobotBuilder final : public sdk::RobotBuilderProvider {
public:
    sdk::ProviderInfo info() const override;

protected:
    std::optional<sdk::RobotBuild> doBuild(const sdk::RobotBuildRequest& request) const override;
};

/// Mass, centre of mass and inertia of `body` from its closed mesh and the entry's "density",
/// overridden by "mass", "center_of_mass" and "inertia"; an open mesh needs them given.
void massProperties(sdk::Body& body, const sdk::ParamValues& entry, const std::string& pointer, sdk::Diagnostics& diag);

}  // namespace protoplan::plugins::robot_mesh
