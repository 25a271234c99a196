#pragma once

// A MoveIt motion-plan request (moveit_msgs/MotionPlanRequest written as YAML, as
// MotionBenchMaker saves them: `requestNNNN.yaml`) as an arm's start and goal: the start
// state's joint positions (`start_state.joint_state` name / position lists) and the joint
// constraints of the first goal (`goal_constraints[0].joint_constraints`: joint_name, position,
// tolerance_above / tolerance_below). Read with yaml-cpp, whose node marks place every problem
// at its line. Nothing of MoveIt itself is needed.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::plugins::robot_urdf {

struct MoveitJointValue {
    std::string joint;
    double position = 0;
    double tolerance = 0;  ///< the smaller of tolerance_above and _below; 0 when not given
    int line = 0;          ///< 1-based line of the entry in the file
};

struct MoveitRequest {
    std::vector<MoveitJointValue> start;  ///< start_state.joint_state, in the file's order
    std::vector<MoveitJointValue> goal;   ///< goal_constraints[0].joint_constraints
    std::string group;                    ///< group_name, when given
    double allowedPlanningTime = 0;       ///< allowed_planning_time, s; 0 when not given
    int goalLine = 0;                     ///< line of goal_constraints
};

/// Reads `file`. Problems (unreadable file, malformed YAML, a name list and a position list of
/// different lengths, a goal constraint without joint_name or position, position constraints or
/// orientation constraints, which an arm's joint goal cannot express, several goal constraint
/// sets) go to `errors` as "FILE:LINE: message"; nothing is returned then.
std::optional<MoveitRequest> readMoveitRequest(const std::string& file, std::vector<std::string>& errors);

}  // namespace protoplan::plugins::robot_urdf
