#pragma once

// State validity through the run's collision world, the one checker sampler_ompl's planners,
// the benchmark's "OMPL alone" and `verify` all ask: the robot's bodies placed at a
// configuration (forward kinematics, mimics followed) and the collision pairs of its bodies —
// with the obstacles, other robots, and its own links where it checks self-collision (the SRDF's
// disabled pairs already left out of the model's pairs) — tested with the backend's exact
// collide(), after a bounding-box cull. Pairs allowed an initial contact are skipped, as the
// run's non-penetration skips them until they separate.

#include "protoplan/collision.h"
#include "protoplan/scene_model.h"
#include "protoplan/util/robot_kinematics.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::plugins::sampler_ompl {

class Validity {
public:
    /// For robot `robot` of `model` in `world`, with every other body at `poses` (one per body).
    Validity(const sdk::SceneModel& model, int robot, sdk::CollisionWorld& world, std::vector<sdk::Pose> poses);
    /// An arm's configuration (one value per RobotKinematics::dofs() entry): collision-free?
    bool joints(const std::vector<double>& dofValues);
    /// A rigid robot's reference-body pose: collision-free?
    bool pose(const sdk::Pose& bodyPose);
    /// The colliding pairs at the last state checked that failed (for messages): "a" with "b".
    std::string lastCollision() const;
    /// The smallest distance of the robot to anything it may touch at a configuration (m); the
    /// clearance figure of a planned path.
    double clearance(const std::vector<double>& dofValues);
    const sdk::RobotKinematics& kinematics() const { return kin_; }
    std::int64_t checks() const { return checks_; }

private:
    bool check();

    const sdk::SceneModel& model_;
    int robot_;
    sdk::CollisionWorld& world_;
    sdk::RobotKinematics kin_;
    std::vector<sdk::Pose> poses_;
    std::vector<sdk::BodyPair> pairs_;  ///< the robot's collision pairs
    sdk::CollisionRequest request_;
    sdk::CollisionResult result_;
    std::vector<sdk::BodyPair> failed_;
    std::int64_t checks_ = 0;
};

}  // namespace protoplan::plugins::sampler_ompl
