#pragma once

/// @file
/// How a body looks in pictures, from a study entry's "color" and "material" keys: the one
/// reading of them that the host (obstacles) and every robot builder share, so that a colour
/// or material error reads the same everywhere. Called while a study compiles (obstacles by the
/// host, robot bodies by their builders); pure functions of their arguments, thread-safe.

#include "protoplan/diagnostics.h"
#include "protoplan/params.h"
#include "protoplan/scene_model.h"

#include <array>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// The default colours (linear RGBA, opaque): robots orange, static obstacles grey, moving
/// ones blue:
inline constexpr std::array<float, 4> kRobotColor{0.93f, 0.55f, 0.13f, 1.0f};
inline constexpr std::array<float, 4> kObstacleColor{0.62f, 0.64f, 0.68f, 1.0f};
inline constexpr std::array<float, 4> kMovingObstacleColor{0.25f, 0.52f, 0.85f, 1.0f};

/// The keys these functions read, for an entry's declared parameters: "color" (Vec3, linear RGB
/// in [0, 1], optional) and "material" (Object {specular, shininess, opacity}, optional).
/// Append them to the specs the entry is checked against with resolveParams().
std::vector<ParamSpec> appearanceSpecs();

/// The entry's "color" (already validated as [r, g, b]) as opaque RGBA, or `fallback` when
/// absent (or, unvalidated, not [r, g, b]: silently); components outside [0, 1] are an error
/// at `<pointer>/color` (and give `fallback`). `pointer` is the entry's own.
std::array<float, 4> colorFrom(const ParamValues& entry, const std::string& pointer, std::array<float, 4> fallback,
                               Diagnostics& diag);

/// Applies the entry's "material" ({specular, shininess, opacity}) to `body`: specular and
/// shininess to its Material, opacity to its colour's alpha. Errors at `<pointer>/material`
/// leave the body as it was. specular in [0, 1] and shininess in [1, 512] default to the
/// body's current values; opacity in [0, 1] defaults to 1, so call it after setting the colour
/// (a material without "opacity" makes the body opaque). Unknown keys are errors. Nothing
/// happens when the entry has no "material" object.
void applyMaterial(const ParamValues& entry, const std::string& pointer, Body& body, Diagnostics& diag);

}  // namespace protoplan::sdk
