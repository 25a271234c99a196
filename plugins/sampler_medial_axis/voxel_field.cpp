#include "voxel_field.h"

#include <algorithm>
#include <cmath>

namespace protoplan::plugins::sampler_medial_axis {

void ObstacleSet::add(sdk::CollisionWorld& world, int body, const sdk::Pose& pose) {
    const sdk::Body& b = world.model().bodies[std::size_t(body)];
    Item it;
    it.world = &world;
    it.body = body;
    it.mesh = b.mesh.get();
    it.pose = pose;
    it.worldBox = sdk::worldBounds(*b.mesh, pose);
    it.closed = b.closed;
    it.name = b.name;
    items_.push_back(std::move(it));
}

void ObstacleSet::addCrossSection(const sdk::Mesh& mesh, const sdk::Pose& pose, int axis, double value, double height,
                                  std::string name) {
    sdk::Mesh cut;
    const sdk::Vec3 up = height * sdk::Vec3::Unit(axis);
    std::vector<sdk::Vec3> w(mesh.vertices.size());
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = pose.transformPoint(mesh.vertices[i]);
    const double tiny = 1e-12 * std::max(1.0, worldBounds(mesh, pose).extents().maxCoeff());
    for (const auto& t : mesh.triangles) {
        // A vertex on the plane counts as above it: each crossing edge is cut exactly once.
        sdk::Vec3 ends[2];
        int found = 0;
        for (int e = 0; e < 3 && found < 2; ++e) {
            const sdk::Vec3& a = w[std::size_t(t[std::size_t(e)])];
            const sdk::Vec3& b = w[std::size_t(t[std::size_t((e + 1) % 3)])];
            const double sa = a[axis] - value, sb = b[axis] - value;
            if ((sa >= 0) == (sb >= 0)) continue;
            sdk::Vec3 p = a + (b - a) * (sa / (sa - sb));
            p[axis] = value;
            ends[found++] = p;
        }
        if (found < 2 || (ends[1] - ends[0]).norm() <= tiny) continue;
        const auto base = std::int32_t(cut.vertices.size());
        cut.vertices.push_back(ends[0]);
        cut.vertices.push_back(ends[1]);
        cut.vertices.push_back(ends[0] + up);
        cut.triangles.push_back({base, base + 1, base + 2});
    }
    if (cut.empty()) return;
    Item it;
    it.owned = std::make_shared<const sdk::Mesh>(std::move(cut));
    it.query = std::make_unique<sdk::MeshDistance>(*it.owned);
    it.mesh = it.owned.get();
    it.worldBox = sdk::bounds(*it.owned);
    it.closed = false;
    it.name = std::move(name);
    items_.push_back(std::move(it));
}

ObstacleSet::Nearest ObstacleSet::nearest(const sdk::Vec3& p) const {
    Nearest best;
    for (std::size_t i = 0; i < items_.size(); ++i) {
        const Item& it = items_[i];
        // The world box bounds the mesh from below: skip an obstacle that cannot be nearer.
        if (it.worldBox.distance({p, p}) >= best.distance) continue;
        if (it.world) {
            sdk::PointResult c;
            it.world->closestPoint({it.body, it.pose, p, best.distance}, c);
            if (c.found() && c.distance < best.distance) {
                best.distance = c.distance;
                best.point = c.point;
                best.obstacle = int(i);
            }
            continue;
        }
        const auto c = it.query->closest(it.pose.inverseTransformPoint(p), best.distance);
        if (c.triangle >= 0 && c.distance < best.distance) {
            best.distance = c.distance;
            best.point = it.pose.transformPoint(c.point);
            best.obstacle = int(i);
        }
    }
    return best;
}

int ObstacleSet::containing(const sdk::Vec3& p) const {
    for (std::size_t i = 0; i < items_.size(); ++i) {
        const Item& it = items_[i];
        if (!it.closed || !it.worldBox.overlaps({p, p})) continue;
        if (sdk::containsPoint(*it.mesh, it.pose.inverseTransformPoint(p))) return int(i);
    }
    return -1;
}

sdk::Aabb ObstacleSet::bounds() const {
    sdk::Aabb b;
    for (const auto& it : items_) b.extend(it.worldBox);
    return b;
}

VoxelGrid VoxelGrid::covering(const sdk::Aabb& box, double voxel) {
    VoxelGrid g;
    g.voxel = voxel;
    const sdk::Vec3 e = box.extents();
    for (int a = 0; a < 3; ++a) {
        // A box that is a whole number of voxels up to rounding keeps that number.
        g.n[std::size_t(a)] = std::max(1, int(std::ceil(e[a] / voxel - 1e-9)));
        g.origin[a] = box.center()[a] - 0.5 * g.n[std::size_t(a)] * voxel;
    }
    return g;
}

double VoxelGrid::countFor(const sdk::Aabb& box, double voxel) {
    double c = 1;
    for (int a = 0; a < 3; ++a) c *= std::max(1.0, std::ceil(box.extents()[a] / voxel - 1e-9));
    return c;
}

sdk::Vec3 VoxelGrid::centre(std::int64_t idx) const {
    const auto c = cell(idx);
    return origin + voxel * sdk::Vec3(c[0] + 0.5, c[1] + 0.5, c[2] + 0.5);
}

std::array<int, 3> VoxelGrid::cellOf(const sdk::Vec3& p) const {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a)
        c[std::size_t(a)] = std::clamp(int(std::floor((p[a] - origin[a]) / voxel)), 0, n[std::size_t(a)] - 1);
    return c;
}

sdk::Aabb VoxelGrid::box() const {
    return {origin, origin + voxel * sdk::Vec3(n[0], n[1], n[2])};
}

MedialField::MedialField(const VoxelGrid& grid, const ObstacleSet& obstacles, const Options& options,
                         const sdk::Termination& termination)
    : grid_(grid),
      obstacles_(obstacles),
      options_(options),
      cosAngle_(std::cos(options.angle)),
      termination_(termination),
      distance_(std::size_t(grid.count()), std::numeric_limits<double>::quiet_NaN()),
      away_(std::size_t(grid.count())),
      medial_(std::size_t(grid.count()), std::int8_t(-1)) {}

void MedialField::evaluate(std::int64_t idx) {
    const sdk::Vec3 c = grid_.centre(idx);
    const auto near = obstacles_.nearest(c);
    distance_[std::size_t(idx)] = near.distance;
    sdk::Vec3 away = sdk::Vec3::Zero();
    if (near.obstacle >= 0 && near.distance > 0) away = (c - near.point) / near.distance;
    away_[std::size_t(idx)] = {float(away.x()), float(away.y()), float(away.z())};
    if (++evaluated_ % 1024 == 0 && termination_.shouldStop()) interrupted_ = true;
}

double MedialField::obstacleDistance(std::int64_t idx) {
    if (std::isnan(distance_[std::size_t(idx)])) evaluate(idx);
    return distance_[std::size_t(idx)];
}

double MedialField::depth(std::int64_t idx, sdk::Vec3& away) {
    double d = obstacleDistance(idx);
    const auto& a = away_[std::size_t(idx)];
    away = sdk::Vec3(a[0], a[1], a[2]);
    const auto cell = grid_.cell(idx);
    for (int axis = 0; axis < 3; ++axis) {
        if (grid_.flat(axis)) continue;
        const double lo = (cell[std::size_t(axis)] + 0.5) * grid_.voxel;
        const double hi = (grid_.n[std::size_t(axis)] - cell[std::size_t(axis)] - 0.5) * grid_.voxel;
        if (lo < d) {
            d = lo;
            away = sdk::Vec3::Unit(axis);
        }
        if (hi < d) {
            d = hi;
            away = -sdk::Vec3::Unit(axis);
        }
    }
    return d;
}

bool MedialField::isMedial(std::int64_t idx) {
    auto& m = medial_[std::size_t(idx)];
    if (m >= 0) return m == 1;
    m = 0;
    if (!isFree(idx)) return false;
    sdk::Vec3 awayP, awayQ;
    const double dp = depth(idx, awayP);
    const double eps = 1e-9 * grid_.voxel;  // ties (a ridge between two centres) mark both
    const auto c = grid_.cell(idx);
    for (int axis = 0; axis < 3 && m == 0; ++axis) {
        if (grid_.flat(axis)) continue;
        for (int s = -1; s <= 1; s += 2) {
            auto q = c;
            q[std::size_t(axis)] += s;
            if (!grid_.inside(q[0], q[1], q[2])) continue;
            const std::int64_t qi = grid_.index(q[0], q[1], q[2]);
            if (!linked(idx, qi, grid_.voxel)) continue;  // a neighbour across a wall says nothing
            const double dq = depth(qi, awayQ);
            if (awayP.dot(awayQ) < cosAngle_ && dp >= dq - eps) {
                m = 1;
                break;
            }
        }
    }
    if (m == 1) ++medialCount_;
    return m == 1;
}

}  // namespace protoplan::plugins::sampler_medial_axis
