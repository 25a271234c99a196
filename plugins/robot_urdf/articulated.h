#pragma once

// An articulated robot from an imported description (a URDF): links joined by fixed joints are
// lumped into one rigid body (meshes merged, inertias combined — what MoveIt and Pinocchio do),
// every other joint becomes a scene joint between those bodies, and the base is held by a fixed
// joint to the world or to a (moving) body. Every link stays addressable as a frame on its body.

#include "protoplan/importer.h"
#include "protoplan/scene_model.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::plugins::robot_urdf {

struct ArticulatedSpec {
    std::string robot;      ///< the robot's name: bodies are "<robot>/<link>", joints "<robot>/<joint>"
    int robotIndex = 0;     ///< its index in SceneModel::robots
    int firstBody = 0;      ///< index the first built body will have in SceneModel::bodies
    int firstJoint = 0;     ///< index the first built joint (the base) will have in SceneModel::joints
    sdk::Pose base;         ///< the root link's frame in the parent's frame
    int baseParent = -1;    ///< body the base is fixed to, -1: the world
    sdk::Pose baseParentPose;  ///< that body's initial pose (identity for the world)
    std::map<std::string, double> start;  ///< joint positions at t = 0 by URDF joint name; others 0
};

struct ArticulatedRobot {
    std::vector<sdk::Body> bodies;  ///< in SceneModel order from ArticulatedSpec::firstBody
    std::vector<sdk::Joint> joints;  ///< the base joint first, then one per movable URDF joint
    std::vector<std::string> jointNames;  ///< the URDF names of joints[1..] (joints[0] is the base)
    /// Every link as a frame: (index into SceneModel::bodies, the link frame in that body's frame).
    std::map<std::string, std::pair<int, sdk::Pose>> frames;
    std::vector<std::pair<std::string, std::string>> disabledPairs;  ///< body names
    sdk::Pose rootPose;  ///< the root body's world pose at t = 0
    int firstBody = 0;
    int firstJoint = 0;  ///< SceneModel index of joints[0]
    /// Links whose mass properties were guessed (no <inertial>): body name, links lumped into
    /// it, how (a solid of its closed mesh, a box of its bounds, a small ball for a frame), mass.
    struct Guess {
        std::string body, links, how;
        double mass = 0;
    };
    std::vector<Guess> guessed;
};

/// Density of links without inertials (a solid of their closed mesh, else a box of its bounds).
inline constexpr double kGuessDensity = 1000.0;  ///< kg/m^3

/// Builds the bodies and joints at the start configuration; problems (an unknown joint in
/// `spec.start`, a start outside a joint's limits, a mimic of a fixed joint or in a cycle) go to
/// `errors`. A mimic joint's start follows its source (naming it in `spec.start` is an error).
ArticulatedRobot buildArticulated(const sdk::SceneDescription& description, const ArticulatedSpec& spec,
                                  std::vector<std::string>& errors);

/// The world pose of every body of `robot` with its joints at `q` (URDF joint names; absent: the
/// start) and its base where the spec puts it at t = 0.
std::vector<sdk::Pose> articulatedPoses(const ArticulatedRobot& robot, const std::map<std::string, double>& q);

}  // namespace protoplan::plugins::robot_urdf
