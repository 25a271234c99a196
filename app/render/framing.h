#pragma once

// Where the automatic camera looks from: framed on the robots' region (not the whole world),
// from outside the obstacles when that shows the robots, from inside an enclosing obstacle
// (a box, a cave, a vessel) when it does not, and with the obstacles that still hide the robots
// drawn see-through. Used for the frames, the video and the 3D replay's initial view, so they
// agree. A pure function of the model and the recorded trajectory: frames rendered while the
// run goes on use the region predicted from its start (start poses, goals, guiding paths), and
// the trajectory's own region only where the motion left that prediction (framingRegion()).

#include "render/render_scene.h"

#include <string>
#include <vector>

namespace protoplan::app {

/// The region the automatic camera frames: robot bodies (for a robot of more than
/// kFramedBodiesMax bodies, a chain, only its reference body: its head), world frame, m.
inline constexpr std::size_t kFramedBodiesMax = 50;

/// The robots' region as known before the first step: their framed bodies at the start, and
/// their goals and guiding paths grown by the reference body's size. Empty without robots.
sdk::Aabb predictedRobotRegion(const sdk::SceneModel& model, const std::vector<std::vector<sdk::Vec3>>& guides);

/// The robots' framed bodies over the trajectory's states, leaving out states with a
/// non-finite pose and states farther than 100 region sizes from `around` (a diverging run's).
sdk::Aabb sweptRobotRegion(const sdk::SceneModel& model, const Trajectory& t, const sdk::Aabb& around);

/// The region frames are framed on: the predicted one, unless the trajectory's robots left it
/// (by more than a tenth of its size), then the swept one. Without robots, every body's box.
sdk::Aabb framingRegion(const sdk::SceneModel& model, const Trajectory& t);
/// Whether framingRegion() is the predicted region (then frames made during the run stand).
bool staysInPrediction(const sdk::SceneModel& model, const Trajectory& t);

struct Framing {
    Camera camera;                 ///< named "main"
    std::string viewpoint;         ///< "outside" or "inside" (an enclosing obstacle's)
    std::vector<int> seeThrough;   ///< obstacle bodies drawn see-through in this view
    sdk::Aabb region;              ///< what is framed
};

/// Opacity of an obstacle that hides a robot in an automatic view.
inline constexpr float kSeeThroughAlpha = 0.3f;

/// The automatic view of `region` in a frame of `aspect` (width / height): tried from outside
/// first (front right, above), then from inside (closer along six directions); obstacles (at
/// their start poses) that still cut a sight line to the region are listed see-through.
Framing autoFraming(const sdk::SceneModel& model, const sdk::Aabb& region, double aspect, double fovDeg = 40);

}  // namespace protoplan::app
