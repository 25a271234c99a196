#pragma once

// replay.glb: a run as a glTF 2.0 binary that any glTF viewer plays, and that report.html's
// viewer embeds. The scene's meshes once each (shared by the bodies that use them), one node per
// body under a root node that turns the study's z-up frame into glTF's y-up one, the recorded
// trajectory as one animation ("trajectory": each moving body's translation and rotation at the
// recorded times; a deformable body's shape as morph targets), each robot's guiding path and
// trace as lines. The scene's extras ("protoplan") carry the automatic view (framing.h).
//
// Size: meshes are stored as 32-bit floats with 16- or 32-bit indices; the animation's
// rotations as normalised 16-bit integers (20 bytes a body-sample with the translation); it
// keeps at most kReplaySamplesMax body-samples (every Nth recorded state and the last:
// `stride`; 2.4 MB at most), a deformable body at most kReplayShapesMax shapes.

#include "report/trajectory.h"
#include "protoplan/scene_model.h"

#include <cstdint>
#include <string>

namespace protoplan::app {

inline constexpr std::size_t kReplaySamplesMax = 120'000;
inline constexpr std::size_t kReplayShapesMax = 24;

struct ReplaySummary {
    std::size_t bytes = 0;           ///< of the file
    std::size_t meshes = 0, triangles = 0;  ///< stored once each
    std::size_t animatedBodies = 0;
    std::size_t samples = 0;  ///< recorded states kept in the animation
    std::int64_t stride = 1;  ///< every how many usable recorded states one is kept
    std::size_t unusable = 0;  ///< recorded states left out: a non-finite pose
    std::string viewpoint;     ///< of the automatic view
};

/// The GLB file's bytes for the run; `summary` says what went in.
std::string replayGlb(const sdk::SceneModel& model, const Trajectory& t, ReplaySummary& summary);

}  // namespace protoplan::app
