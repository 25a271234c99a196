#pragma once

// The plain-data snapshot a frame is rendered from: meshes (shared by id), placed objects with
// their colours, polylines (traces, guiding paths, the ground grid), point markers (milestones,
// contacts) and the camera. Built from the model and a recorded trajectory state — never from
// the physics state of a run — so a saved trajectory renders exactly as the live one.

#include "report/trajectory.h"
#include "protoplan/geometry.h"
#include "protoplan/mesh.h"
#include "protoplan/scene_model.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::app {

using Rgba = std::array<float, 4>;

struct Camera {
    std::string name = "auto";
    sdk::Vec3 eye = sdk::Vec3(1, -1, 1);
    sdk::Vec3 target = sdk::Vec3::Zero();
    sdk::Vec3 up = sdk::Vec3::UnitZ();
    double fovDeg = 40;  ///< vertical field of view
    double nearPlane = 0, farPlane = 0;  ///< 0: from the objects of each frame
    /// Bodies drawn see-through in this view (an automatic view's obstacles that hide a robot,
    /// framing.h), at kSeeThroughAlpha unless already more transparent.
    std::vector<int> seeThrough;
};

struct RenderObject {
    int mesh;  ///< index into RenderScene::meshes
    sdk::Pose pose;
    Rgba color;  ///< alpha < 1: drawn see-through, after the opaque objects
    float specular = 0.18f, shininess = 32;
    bool still = false;  ///< the same in every frame (a static opaque obstacle): drawn once and reused
    int body = -1;       ///< index into SceneModel::bodies
};

struct Polyline {
    std::vector<sdk::Vec3> points;
    Rgba color;
    bool strip = true;  ///< consecutive points joined; false: independent segments (pairs)
};

struct Markers {
    std::vector<sdk::Vec3> points;
    Rgba color;
    float size = 6;  ///< pixels
};

struct RenderScene {
    std::vector<std::shared_ptr<const sdk::Mesh>> meshes;
    std::vector<RenderObject> objects;
    std::vector<Polyline> lines;
    std::vector<Markers> markers;
    Rgba background{1, 1, 1, 1};
};

/// What a study's outputs say about pictures (docs/study_format.md, "outputs").
struct RenderSettings {
    int width = 1280, height = 720;
    int samples = 4;  ///< multisample anti-aliasing
    Rgba background{0.97f, 0.97f, 0.96f, 1};
    bool grid = true, traces = true, guides = true, contacts = true;
    std::vector<Camera> views;  ///< empty: one view framed automatically
};

/// The box the trajectory's bodies sweep (all states), for framing and the grid.
sdk::Aabb sceneBounds(const sdk::SceneModel& model, const Trajectory& t);

/// A camera looking at `bounds` from the front-right, above, so that it fills the frame.
Camera autoCamera(const sdk::Aabb& bounds, double aspect, double fovDeg = 40);

/// The ground grid under `bounds`: 25 lines each way, `step` apart, centred near the box.
struct GridLayout {
    double step = 0, half = 0, z = 0, x0 = 0, y0 = 0;
};
GridLayout gridLayout(const sdk::Aabb& bounds);

/// Near and far planes that hold everything a trajectory with these bounds can show (its
/// bodies and the grid), the same for every frame so the still layer is reused.
void setClipPlanes(Camera& camera, const sdk::Aabb& bounds);

/// The snapshot of state `index` of the trajectory: bodies at their poses; each robot's trace up
/// to that state and its guiding path; contacts of that state; a ground grid under `bounds`.
RenderScene snapshot(const sdk::SceneModel& model, const Trajectory& t, std::size_t index,
                     const RenderSettings& settings, const sdk::Aabb& bounds);
/// The same from one state: `deformable` and `guides` as in Trajectory, `traces` each robot's
/// reference point at every state up to this one.
RenderScene snapshot(const sdk::SceneModel& model, const std::vector<std::string>& deformable, const TrajectoryState& s,
                     const std::vector<std::vector<sdk::Vec3>>& traces, const std::vector<std::vector<sdk::Vec3>>& guides,
                     const RenderSettings& settings, const sdk::Aabb& bounds);
/// `scene` as `camera` shows it: its see-through bodies made translucent (and no longer still).
RenderScene seenBy(RenderScene scene, const Camera& camera);

}  // namespace protoplan::app
