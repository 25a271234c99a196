#pragma once

// What the "mass_spring" dynamics and the deformable-robot constraints share, so that they can
// never disagree:
//  - the robot options of a deformable robot (robot.options) and buildDeformableRobot(), the one
//    function that turns a robot of the SceneModel into its MassSpringModel (points, masses,
//    springs, hinges): the dynamics calls it for every deformable robot, each constraint for the
//    robot it binds, with the same result for the same model;
//  - the RunState glue: a robot's points and velocities in RobotState::points / qd, and the body
//    state derived from them (mass-weighted centroid, identity orientation, the centroid's
//    velocity and I^-1 L), written by the dynamics after integrating and by every constraint
//    after a projection.

#include "mass_spring_model.h"

#include "protoplan/diagnostics.h"
#include "protoplan/params.h"
#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace protoplan::plugins::dynamics_mass_spring {

/// Per-robot settings from robot.options: the model only (the constraints have their own
/// parameters). model.stressLimit is 0: material limits are the material_limits constraint's.
struct RobotSettings {
    ModelOptions model;
};

/// The keys robot.options of a deformable robot may have (see README.md); any other key is an
/// error.
std::vector<sdk::ParamSpec> robotOptionSpecs();

/// Checks `options` against robotOptionSpecs() and their relations (a lattice needs a spacing,
/// the neighbourhood is 6, 18 or 26); errors at JSON pointers below `pointer`, naming `owner`.
/// `bodyMass` is the total mass when options have no "total_mass". Nothing on an error.
std::optional<RobotSettings> parseRobotOptions(const nlohmann::json& options, double bodyMass,
                                               const std::string& pointer, const std::string& owner,
                                               sdk::Diagnostics& diag);

/// A deformable robot of a SceneModel and its mass-spring model.
struct DeformableRobot {
    int robot = -1;  ///< index into SceneModel::robots
    int body = -1;   ///< its one body
    MassSpringModel model;
};

/// Builds robot r's model from its body's mesh and its options. Errors name `owner` (e.g.
/// `dynamics "mass_spring": robot "ball"`): a robot not of type "deformable" (`<owner> is of
/// type rigid; <consumer>`, consumer e.g. "this dynamics simulates robots of type deformable"),
/// not one body, or whose body has no mesh goes to `pointer`; bad options and a mesh the model
/// cannot use to `optionsPointer` (and below it). Nothing on an error. Deterministic: the same
/// model for the same SceneModel.
std::optional<DeformableRobot> buildDeformableRobot(const sdk::SceneModel& model, int r, const std::string& owner,
                                                    const std::string& consumer, const std::string& pointer,
                                                    const std::string& optionsPointer, sdk::Diagnostics& diag);

// ---- RunState glue --------------------------------------------------------------------------

/// The velocities in rs.qd (x0, y0, z0, x1, ...) as one vector per point.
void readVelocities(const sdk::RobotState& rs, std::vector<Vec3>& v);
/// Writes `v` into rs.qd (3 per point).
void writeVelocities(std::span<const Vec3> v, sdk::RobotState& rs);
/// The body state of a deformable robot from its points and velocities: position = the
/// mass-weighted centroid, orientation identity, linear velocity = the centroid's (momentum /
/// mass), angular velocity = I^-1 L about the centroid (summarize()).
void deriveBodyState(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v, sdk::BodyState& b);
/// The whole RunState contract of one robot: points, qd, q cleared, and deriveBodyState().
void storeRobotState(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v, sdk::RobotState& rs,
                     sdk::BodyState& b);

}  // namespace protoplan::plugins::dynamics_mass_spring
