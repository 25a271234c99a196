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
/// Reads trajectory.json; on failure returns nothing and adds a diagnostic naming the file
/// and place.
std::optional<Trajectory> readTrajectory(const std::string& path, sdk::Diagnostics& diag);

}  // namespace protoplan::app
