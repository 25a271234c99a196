#pragma once

// A URDF file as read (by urdfdom, urdf_parser.cpp): links with their inertial, visual and
// collision elements, and joints, each with the line it was declared on (from tinyxml2, which
// urdfdom does not give). No meshes are loaded here.

#include "protoplan/diagnostics.h"
#include "protoplan/geometry.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::plugins::importer_urdf {

struct UrdfGeometry {
    enum class Kind { Mesh, Box, Cylinder, Sphere } kind = Kind::Box;
    std::string filename;            ///< mesh: as written (package://, file://, relative)
    sdk::Vec3 scale = sdk::Vec3::Ones();  ///< mesh
    sdk::Vec3 size = sdk::Vec3::Zero();   ///< box
    double radius = 0, length = 0;        ///< cylinder, sphere
};

struct UrdfShape {
    sdk::Pose origin;  ///< in the link frame
    UrdfGeometry geometry;
    std::optional<std::array<float, 4>> color;  ///< visual: from its material
    int line = 0;
};

struct UrdfInertial {
    sdk::Pose origin;  ///< frame of the centre of mass and the inertia axes, in the link frame
    double mass = 0;
    sdk::Mat3 inertia = sdk::Mat3::Zero();
};

struct UrdfLink {
    std::string name;
    std::optional<UrdfInertial> inertial;
    std::vector<UrdfShape> visuals, collisions;
    int line = 0;
};

/// A joint that follows another: its position is `multiplier` * the other's + `offset`
/// (sdk::Joint::mimic in the description; the robot builder and the dynamics follow it).
struct UrdfMimic {
    std::string joint;
    double multiplier = 1, offset = 0;
};

struct UrdfJoint {
    std::string name, type;  ///< revolute, continuous, prismatic, fixed (others are rejected)
    std::string parent, child;
    sdk::Pose origin;  ///< the joint frame in the parent link's frame
    sdk::Vec3 axis = sdk::Vec3::UnitX();
    bool hasLimits = false;
    double lower = 0, upper = 0;
    double velocity = 0;  ///< <limit velocity>, rad/s or m/s; 0: none
    std::optional<UrdfMimic> mimic;
    int line = 0;
};

struct UrdfModel {
    std::string name;
    std::vector<UrdfLink> links;
    std::vector<UrdfJoint> joints;
    int root = -1;  ///< index of the link no joint has as child
};

/// Parses URDF text with urdfdom. Problems go to `diag` as errors with `file` and the line
/// (located through tinyxml2 when urdfdom rejects the text or a check of ours fails); the model
/// is returned only when there were none. `file` names the file in diagnostics.
std::optional<UrdfModel> parseUrdf(const std::string& text, const std::string& file, sdk::Diagnostics& diag);

/// The link pairs an SRDF's <disable_collisions link1 link2/> elements name.
std::optional<std::vector<std::pair<std::string, std::string>>> parseSrdfDisabledCollisions(const std::string& text,
                                                                                            const std::string& file,
                                                                                            sdk::Diagnostics& diag);

}  // namespace protoplan::plugins::importer_urdf
