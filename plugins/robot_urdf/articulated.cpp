#include "articulated.h"

#include "protoplan/mesh.h"

#include <cmath>
#include <functional>
#include <set>

namespace protoplan::plugins::robot_urdf {
namespace {

// Mass properties about a common frame: parallel-axis theorem for each part.
sdk::Inertial combine(const std::vector<std::pair<sdk::Inertial, sdk::Pose>>& parts) {
    sdk::Inertial out;
    out.mass = 0;
    sdk::Vec3 moment = sdk::Vec3::Zero();
    for (const auto& [in, pose] : parts) {
        out.mass += in.mass;
        moment += in.mass * pose.transformPoint(in.centerOfMass);
    }
    out.centerOfMass = moment / out.mass;
    out.inertia = sdk::Mat3::Zero();
    for (const auto& [in, pose] : parts) {
        const sdk::Mat3 r = pose.orientation.toRotationMatrix();
        const sdk::Vec3 d = pose.transformPoint(in.centerOfMass) - out.centerOfMass;
        out.inertia += r * in.inertia * r.transpose() + in.mass * (d.squaredNorm() * sdk::Mat3::Identity() - d * d.transpose());
    }
    return out;
}

// What a link without inertial data weighs: a solid of its mesh at kGuessDensity when closed,
// else a box of its bounds; a frame without geometry, 10 g in a 1 cm ball. `how` says which.
sdk::Inertial guess(const sdk::Mesh& mesh, std::string& how) {
    sdk::Inertial in;
    if (!mesh.empty()) {
        if (sdk::isClosed(mesh))
            if (auto mp = sdk::massProperties(mesh, kGuessDensity); mp && mp->mass > 0) {
                in.mass = mp->mass;
                in.centerOfMass = mp->centerOfMass;
                in.inertia = mp->inertia;
                how = "a solid of its closed collision mesh";
                return in;
            }
        const sdk::Aabb b = sdk::bounds(mesh);
        const sdk::Vec3 e = b.extents().cwiseMax(1e-3);
        how = "a solid box of its collision mesh's bounds (the mesh is not closed)";
        in.mass = kGuessDensity * e.prod();
        in.centerOfMass = b.center();
        in.inertia = (in.mass / 12.0) * sdk::Vec3(e.y() * e.y() + e.z() * e.z(), e.x() * e.x() + e.z() * e.z(),
                                                  e.x() * e.x() + e.y() * e.y()).asDiagonal();
        return in;
    }
    in.mass = 0.01;
    in.inertia = (0.4 * 0.01 * 0.01 * 0.01) * sdk::Mat3::Identity();
    how = "a 10 g ball of 1 cm (no geometry)";
    return in;
}

sdk::Pose motion(const sdk::Joint& j, double q) {
    sdk::Pose m;
    if (j.type == sdk::JointType::Prismatic) m.position = j.axis.normalized() * q;
    else if (j.type == sdk::JointType::Revolute || j.type == sdk::JointType::Continuous)
        m.orientation = sdk::Quat(Eigen::AngleAxisd(q, j.axis.normalized()));
    return m;
}

}  // namespace

ArticulatedRobot buildArticulated(const sdk::SceneDescription& d, const ArticulatedSpec& spec, std::vector<std::string>& errors) {
    ArticulatedRobot out;
    out.firstBody = spec.firstBody;
    out.firstJoint = spec.firstJoint;
    const std::size_t n = d.bodies.size();
    // The joint that has each link as its child, and each link's group (the link at the top of
    // its run of fixed joints) with the link's frame in the group's frame.
    std::vector<int> parentJoint(n, -1);
    for (std::size_t k = 0; k < d.joints.size(); ++k) parentJoint[d.joints[k].child] = int(k);
    std::vector<int> group(n, -1);
    std::vector<sdk::Pose> offset(n);
    std::function<int(int)> groupOf = [&](int l) -> int {
        if (group[l] >= 0) return group[l];
        const int pj = parentJoint[l];
        if (pj < 0 || d.joints[pj].type != sdk::JointType::Fixed) {
            group[l] = l;
        } else {
            const int p = d.joints[pj].parent;
            group[l] = groupOf(p);
            offset[l] = offset[p] * d.joints[pj].origin;
        }
        return group[l];
    };
    for (std::size_t l = 0; l < n; ++l) groupOf(int(l));
    // Bodies: one per group, in link order of their roots.
    std::vector<int> bodyOfGroup(n, -1);
    for (std::size_t l = 0; l < n; ++l)
        if (group[l] == int(l)) {
            bodyOfGroup[l] = int(out.bodies.size());
            sdk::Body b;
            b.name = spec.robot + "/" + d.bodies[l].name;
            b.role = sdk::BodyRole::Robot;
            b.robot = spec.robotIndex;
            out.bodies.push_back(std::move(b));
        }
    std::vector<sdk::Mesh> meshes(out.bodies.size()), visuals(out.bodies.size());
    std::vector<bool> anyVisual(out.bodies.size(), false);
    std::vector<std::vector<std::pair<sdk::Inertial, sdk::Pose>>> masses(out.bodies.size());
    std::vector<std::optional<std::array<float, 4>>> colors(out.bodies.size());
    for (std::size_t l = 0; l < n; ++l) {
        const int b = bodyOfGroup[group[l]];
        const auto& link = d.bodies[l];
        sdk::append(meshes[b], sdk::transformed(link.mesh, offset[l]));
        sdk::append(visuals[b], sdk::transformed(link.visual ? *link.visual : link.mesh, offset[l]));
        anyVisual[b] = anyVisual[b] || link.visual.has_value();
        if (link.inertial) masses[b].push_back({*link.inertial, offset[l]});
        if (!colors[b] && link.color) colors[b] = link.color;
        out.frames[link.name] = {spec.firstBody + b, offset[l]};
    }
    for (std::size_t b = 0; b < out.bodies.size(); ++b) {
        auto& body = out.bodies[b];
        body.mesh = std::make_shared<const sdk::Mesh>(std::move(meshes[b]));
        if (anyVisual[b]) body.visualMesh = std::make_shared<const sdk::Mesh>(std::move(visuals[b]));
        std::string how;
        const sdk::Inertial in = masses[b].empty() ? guess(*body.mesh, how) : combine(masses[b]);
        if (masses[b].empty()) {
            std::string links;
            for (std::size_t l = 0; l < n; ++l)
                if (bodyOfGroup[group[l]] == int(b)) links += (links.empty() ? "" : ", ") + d.bodies[l].name;
            out.guessed.push_back({body.name, links, how, in.mass});
        }
        body.mass = in.mass;
        body.centerOfMass = in.centerOfMass;
        body.inertia = in.inertia;
        body.solid = !body.mesh->empty();
        if (colors[b]) body.color = *colors[b];
    }
    // Joints: the base, then every movable joint between groups.
    std::set<std::string> known;
    sdk::Joint base;
    base.name = spec.robot + "/base";
    base.type = sdk::JointType::Fixed;
    base.parent = spec.baseParent;
    base.child = spec.firstBody + bodyOfGroup[group[0] >= 0 ? group[0] : 0];
    for (std::size_t l = 0; l < n; ++l)
        if (parentJoint[l] < 0) base.child = spec.firstBody + bodyOfGroup[group[l]];
    base.origin = spec.base;
    out.joints.push_back(base);
    std::vector<int> built(d.joints.size(), -1);  // description joint -> index into out.joints
    for (std::size_t k = 0; k < d.joints.size(); ++k) {
        const auto& uj = d.joints[k];
        known.insert(uj.name);
        if (uj.type == sdk::JointType::Fixed) continue;
        sdk::Joint j = uj;
        j.name = spec.robot + "/" + uj.name;
        j.parent = spec.firstBody + bodyOfGroup[group[uj.parent]];
        j.child = spec.firstBody + bodyOfGroup[group[uj.child]];
        j.origin = offset[uj.parent] * uj.origin;
        j.mimic = -1;
        if (auto it = spec.start.find(uj.name); it != spec.start.end()) j.initialPosition = it->second;
        built[k] = int(out.joints.size());
        out.joints.push_back(j);
        out.jointNames.push_back(uj.name);
    }
    // Mimics (URDF <mimic>): SceneModel joint indices; a mimic starts where its source puts it.
    for (std::size_t k = 0; k < d.joints.size(); ++k) {
        const auto& uj = d.joints[k];
        if (uj.mimic < 0 || built[k] < 0) continue;
        const auto& src = d.joints[std::size_t(uj.mimic)];
        if (built[std::size_t(uj.mimic)] < 0) {
            errors.push_back("joint \"" + uj.name + "\" mimics joint \"" + src.name + "\", which is fixed: nothing for it to follow");
            continue;
        }
        sdk::Joint& j = out.joints[std::size_t(built[k])];
        j.mimic = spec.firstJoint + built[std::size_t(uj.mimic)];
        if (spec.start.count(uj.name))
            errors.push_back("start_configuration names joint \"" + uj.name + "\", which mimics \"" + src.name +
                             "\" (its position follows; give \"" + src.name + "\" instead)");
    }
    for (std::size_t k = 1; k < out.joints.size(); ++k) {  // follow the mimics, in chains, and find cycles
        int at = int(k), hops = 0;
        while (out.joints[std::size_t(at)].mimic >= 0 && hops <= int(out.joints.size())) at = out.joints[std::size_t(at)].mimic - spec.firstJoint, ++hops;
        if (hops > int(out.joints.size())) {
            errors.push_back("joint \"" + out.jointNames[k - 1] + "\" is in a cycle of mimics: no joint of it moves on its own");
            out.joints[k].mimic = -1;
        }
    }
    for (bool changed = true; changed;) {
        changed = false;
        for (auto& j : out.joints)
            if (j.mimic >= 0) {
                const double q = j.mimicMultiplier * out.joints[std::size_t(j.mimic - spec.firstJoint)].initialPosition + j.mimicOffset;
                if (q != j.initialPosition) j.initialPosition = q, changed = true;
            }
    }
    for (std::size_t k = 1; k < out.joints.size(); ++k) {
        const sdk::Joint& j = out.joints[k];
        if (j.limited && (j.initialPosition < j.lower - 1e-12 || j.initialPosition > j.upper + 1e-12))
            errors.push_back("joint \"" + out.jointNames[k - 1] + "\" starts at " + std::to_string(j.initialPosition) +
                             ", outside its limits [" + std::to_string(j.lower) + ", " + std::to_string(j.upper) + "]" +
                             (j.mimic >= 0 ? " (it mimics another joint)" : ""));
    }
    for (const auto& [name, q] : spec.start)
        if (!known.count(name)) {
            std::string names;
            for (const auto& jn : out.jointNames) names += (names.empty() ? "" : ", ") + jn;
            errors.push_back("start_configuration names joint \"" + name + "\", which the robot does not have; its joints: " + names);
        } else if (std::find(out.jointNames.begin(), out.jointNames.end(), name) == out.jointNames.end()) {
            errors.push_back("start_configuration names joint \"" + name + "\", which is fixed");
        }
    for (const auto& [a, b] : d.disabledCollisions) {
        auto find = [&](const std::string& link) {
            for (std::size_t l = 0; l < n; ++l)
                if (d.bodies[l].name == link) return bodyOfGroup[group[l]];
            return -1;
        };
        const int ba = find(a), bb = find(b);
        if (ba >= 0 && bb >= 0 && ba != bb) out.disabledPairs.emplace_back(out.bodies[ba].name, out.bodies[bb].name);
    }
    out.rootPose = spec.baseParentPose * spec.base;
    const auto poses = articulatedPoses(out, {});
    for (std::size_t b = 0; b < out.bodies.size(); ++b) out.bodies[b].initialPose = poses[b];
    return out;
}

// Joint k's position for the positions `q` by URDF name (absent: the start); a mimic follows
// its source (the mimics form no cycle: buildArticulated broke those).
static double position(const ArticulatedRobot& robot, const std::map<std::string, double>& q, std::size_t k) {
    const sdk::Joint& j = robot.joints[k];
    if (j.mimic >= 0) return j.mimicMultiplier * position(robot, q, std::size_t(j.mimic - robot.firstJoint)) + j.mimicOffset;
    const auto it = q.find(robot.jointNames[k - 1]);
    return it != q.end() ? it->second : j.initialPosition;
}

std::vector<sdk::Pose> articulatedPoses(const ArticulatedRobot& robot, const std::map<std::string, double>& q) {
    std::vector<sdk::Pose> poses(robot.bodies.size());
    std::vector<bool> placed(robot.bodies.size(), false);
    const int root = robot.joints.front().child - robot.firstBody;
    poses[root] = robot.rootPose;
    placed[root] = true;
    // Joints come in the description's order, which need not be parent first: sweep until done.
    for (bool progress = true; progress;) {
        progress = false;
        for (std::size_t k = 1; k < robot.joints.size(); ++k) {
            const auto& j = robot.joints[k];
            const int p = j.parent - robot.firstBody, c = j.child - robot.firstBody;
            if (!placed[p] || placed[c]) continue;
            poses[c] = poses[p] * j.origin * motion(j, position(robot, q, k));
            placed[c] = progress = true;
        }
    }
    return poses;
}

}  // namespace protoplan::plugins::robot_urdf
