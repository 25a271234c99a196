#pragma once

// The recorded trajectory of a run: time and every body's mesh-frame pose at each recorded
// step. Written as trajectory.json (read back by `protoplan verify` and `render`) and as
// trajectory.csv (one row per state, for spreadsheets and plotting tools). A deformable
// robot's mesh vertices (world coordinates) are recorded with each state in the JSON file. Doubles are
// written with round-trip precision, so the files are bit-for-bit reproducible.

#include "protoplan/diagnostics.h"
#include "protoplan/geometry.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

struct TrajectoryState {
    std::int64_t step = 0;
    double time = 0;
    std::vector<sdk::Pose> poses;  ///< one per body, in `Trajectory::bodies` order
    double residual = 0;           ///< summed hard-constraint residual after the step's relaxation
    std::vector<sdk::Vec3> contacts;  ///< contact points resolved during the step (world)
    std::vector<double> joints;       ///< in `Trajectory::joints` order (rad or m)
    /// Per body of `Trajectory::deformable`: its mesh's vertices, world coordinates.
    std::vector<std::vector<sdk::Vec3>> vertices;
};

struct Trajectory {
    std::string study;  ///< study name
    /// SHA-256 of the study file the run read (hex); `verify` refuses a trajectory of another
    /// study file unless forced. Empty in trajectories written before it was recorded.
    std::string studySha256;
    std::uint64_t seed = 0;
    double timeStep = 0;
    std::vector<std::string> bodies;
    std::vector<std::string> joints;  ///< the scene's revolute, continuous and prismatic joints
    std::vector<std::vector<sdk::Vec3>> guides;  ///< each robot's guiding path (milestones)
    /// Bodies whose meshes deform (deformable robots), by name; their vertices are recorded
    /// with every state.
    std::vector<std::string> deformable;
    std::vector<TrajectoryState> states;
};

inline constexpr int kTrajectoryFormatVersion = 1;

std::string trajectoryJson(const Trajectory& t);
std::string trajectoryCsv(const Trajectory& t);
/// The largest trajectory file read (bytes), and its deepest nesting.
inline constexpr std::size_t kTrajectoryMaxBytes = std::size_t(2) << 30;

/// Reads trajectory.json; on failure returns nothing and adds a diagnostic naming the file
/// and place (a JSON pointer). Besides the format, everything `verify` and `render` rely on is
/// checked here, so that nothing is taken for granted: at least one state; steps and times
/// strictly increasing; every number finite (|x| <= 1e9); poses of 7 numbers with a unit
/// quaternion (norm within 1e-6 of 1); as many poses as bodies, unique body names; joints and
/// vertices matching their lists.
std::optional<Trajectory> readTrajectory(const std::string& path, sdk::Diagnostics& diag);
/// The same from text (the fuzz target's entry); `path` only names it in diagnostics.
std::optional<Trajectory> parseTrajectory(std::string text, const std::string& path, sdk::Diagnostics& diag);

}  // namespace protoplan::app
