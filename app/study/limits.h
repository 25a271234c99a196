#pragma once

// The limits a study is held to before anything runs (docs/study_format.md, "Limits"): sizes
// and values past them are refused at their place, since they would crash a library (FCL's
// tree build overflows at ~1e154 m), take hours, or mean a typing error. Each is stated where
// users read them; the bad-input suite tries each (docs/bad_inputs.md).

#include <cstddef>
#include <cstdint>

namespace protoplan::sdk {
struct SceneModel;
}

namespace protoplan::app {

/// Triangles of one mesh (after import) and of the whole study.
inline constexpr std::size_t kMaxMeshTriangles = 1'000'000;
inline constexpr std::size_t kMaxStudyTriangles = 4'000'000;
/// Largest size of a mesh file the importers are given (bytes).
inline constexpr std::uint64_t kMaxMeshFileBytes = std::uint64_t(512) << 20;
/// Every vertex of a body's mesh lies within this distance of its mesh frame's origin (m).
inline constexpr double kMaxMeshExtent = 1e5;
/// Positions (starts, goals, waypoints, poses, keyframes) lie within this many scene sizes of
/// the origin; the scene size is the largest bounding-box diagonal of any body's mesh (at
/// least 1 mm). Velocities of moving obstacles are at most that distance per second.
inline constexpr double kMaxPositionInSceneSizes = 1000;
/// The bound is never below this (m), so a scene of one small part can still be placed.
inline constexpr double kMinPositionBound = 1.0;
/// Angular velocities of moving obstacles (rad/s).
inline constexpr double kMaxAngularVelocity = 1000;
/// Mesh scales (the study's `scale`, a URDF's `scale`): each factor in [1e-6, 1e6].
inline constexpr double kMinMeshScale = 1e-6;
inline constexpr double kMaxMeshScale = 1e6;
/// Nested imports (an SDF world's includes, a URDF's meshes) one study may make in all.
inline constexpr std::size_t kMaxImports = 10'000;
/// Pictures: pixels × anti-aliasing samples of one frame, and images rendered in one run.
inline constexpr std::uint64_t kMaxFrameSamples = std::uint64_t(3840) * 2160 * 4;
inline constexpr std::uint64_t kMaxImages = 100'000;

/// The study's position bound (m): kMaxPositionInSceneSizes times the largest bounding-box
/// diagonal of its bodies' meshes (at least 1 mm), and at least kMinPositionBound.
double positionBound(const sdk::SceneModel& model);

}  // namespace protoplan::app
