#pragma once

/// @file
/// How a body looks in pictures, from a study entry's "color" and "material" keys: the one
/// reading of them that the host (obstacles) and every robot builder share, so that a colour
/// or material error reads the same everywhere.

#include "protoplan/diagnostics.h"
#include "protoplan/params.h"
#include "protoplan/scene_model.h"

#include <array>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// The default colours (linear RGBA): robots orange, static obstacles grey, moving ones blue.
inline constexpr std::array<float, 4> kRobotColor{0.93f, 0.55f, 0.13f, 1.0f};
inline constexpr std::array<float, 4> kObstacleColor{0.62f, 0.64f, 0.68f, 1.0f};
inline constexpr std::array<float, 4> kMovingObstacleColor{0.25f, 0.52f, 0.85f, 1.0f};

/// The keys these functions read, for an entry's declared parameters: "color" (linear RGB in
/// [0, 1], optional) and "material" ({specular, shininess, opacity}, optional).
std::vector<ParamSpec> appearanceSpecs();

/// The entry's "color" (already validated as [r, g, b]) as opaque RGBA, or `fallback` when
/// absent; components outside [0, 1] are an error at `<pointer>/color` (and give `fallback`).
std::array<float, 4> colorFrom(const ParamValues& entry, const std::string& pointer, std::array<float, 4> fallback,
                               Diagnostics& diag);

/// Applies the entry's "material" ({specular, shininess, opacity}) to `body`: specular and
/// shininess to its Material, opacity to its colour's alpha. Errors at `<pointer>/material`
/// leave the body as it was.
void applyMaterial(const ParamValues& entry, const std::string& pointer, Body& body, Diagnostics& diag);

}  // namespace protoplan::sdk
