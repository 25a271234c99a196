#include "protoplan/util/mesh_query.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace protoplan::sdk {
namespace {

double boxDistance2(const Aabb& b, const Vec3& p) {
    return (b.min - p).cwiseMax(p - b.max).cwiseMax(Vec3::Zero()).squaredNorm();
}

// Closest points of segments p1-q1 and p2-q2 (Ericson, Real-Time Collision Detection 5.1.9).
double segmentSegment2(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3& c1, Vec3& c2) {
    const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    double s = 0, t = 0;
    constexpr double eps = 1e-300;
    if (a <= eps && e <= eps) {
        c1 = p1, c2 = p2;
        return (c1 - c2).squaredNorm();
    }
    if (a <= eps) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = d1.dot(r);
        if (e <= eps) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = d1.dot(d2), denom = a * e - b * b;
            s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) t = 0, s = std::clamp(-c / a, 0.0, 1.0);
            else if (t > 1) t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
        }
    }
    c1 = p1 + d1 * s, c2 = p2 + d2 * t;
    return (c1 - c2).squaredNorm();
}

// Whether segment p-q crosses triangle a, b, c (Moller-Trumbore, both ends included), and where.
bool segmentCrossesTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& at) {
    const Vec3 d = q - p, e1 = b - a, e2 = c - a, h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-300) return false;
    const double inv = 1 / det;
    const Vec3 s = p - a;
    const double u = inv * s.dot(h);
    if (u < 0 || u > 1) return false;
    const Vec3 qv = s.cross(e1);
    const double v = inv * d.dot(qv);
    if (v < 0 || u + v > 1) return false;
    const double t = inv * e2.dot(qv);
    if (t < 0 || t > 1) return false;
    at = p + t * d;
    return true;
}

// Squared distance of segment p-q to triangle a, b, c, with the closest points.
double segmentTriangle2(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& onSegment, Vec3& onTriangle) {
    Vec3 at;
    if (segmentCrossesTriangle(p, q, a, b, c, at)) {
        onSegment = onTriangle = at;
        return 0;
    }
    // No crossing: the closest pair has an end of the segment or an edge of the triangle in it.
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& end : {p, q}) {
        const Vec3 t = closestPointOnTriangle(end, a, b, c);
        if (const double d2 = (t - end).squaredNorm(); d2 < best) best = d2, onSegment = end, onTriangle = t;
    }
    const Vec3* corners[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
        Vec3 c1, c2;
        if (const double d2 = segmentSegment2(p, q, *corners[k], *corners[(k + 1) % 3], c1, c2); d2 < best)
            best = d2, onSegment = c1, onTriangle = c2;
    }
    return best;
}

}  // namespace

MeshDistance::MeshDistance(const Mesh& mesh) {
    tris_.reserve(mesh.triangles.size());
    std::vector<Vec3> centroids;
    for (const auto& t : mesh.triangles) {
        tris_.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], int(tris_.size())});
        centroids.push_back((tris_.back().a + tris_.back().b + tris_.back().c) / 3.0);
    }
    nodes_.reserve(2 * tris_.size() + 1);
    if (tris_.empty()) {
        nodes_.push_back({});
        return;
    }
    build(0, int(tris_.size()), centroids);
}

int MeshDistance::build(int first, int count, std::vector<Vec3>& centroids) {
    const int index = int(nodes_.size());
    nodes_.push_back({});
    Aabb box, cbox;
    for (int i = first; i < first + count; ++i) {
        box.extend(tris_[i].a);
        box.extend(tris_[i].b);
        box.extend(tris_[i].c);
        cbox.extend(centroids[i]);
    }
    nodes_[index].box = box;
    if (count <= 4) {
        nodes_[index].first = first;
        nodes_[index].count = count;
        return index;
    }
    int axis;
    cbox.extents().maxCoeff(&axis);
    const int mid = first + count / 2;
    // Median split on the longest axis of the centroids; triangles and centroids move together.
    std::vector<int> order(count);
    std::iota(order.begin(), order.end(), first);
    std::nth_element(order.begin(), order.begin() + (mid - first), order.end(),
                     [&](int x, int y) { return centroids[x][axis] < centroids[y][axis]; });
    std::vector<Tri> t;
    std::vector<Vec3> c;
    t.reserve(count);
    c.reserve(count);
    for (int i : order) {
        t.push_back(tris_[i]);
        c.push_back(centroids[i]);
    }
    std::copy(t.begin(), t.end(), tris_.begin() + first);
    std::copy(c.begin(), c.end(), centroids.begin() + first);
    const int left = build(first, mid - first, centroids);
    const int right = build(mid, first + count - mid, centroids);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
}

void MeshDistance::query(int n, const Vec3& p, Closest& best, double& best2) const {
    const Node& node = nodes_[n];
    if (node.left < 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
            const Vec3 q = closestPointOnTriangle(p, tris_[i].a, tris_[i].b, tris_[i].c);
            const double d2 = (q - p).squaredNorm();
            if (d2 < best2) {
                best2 = d2;
                best.point = q;
                best.triangle = i;
            }
        }
        return;
    }
    const double dl = boxDistance2(nodes_[node.left].box, p);
    const double dr = boxDistance2(nodes_[node.right].box, p);
    const int nearFirst = dl <= dr ? node.left : node.right;
    const int farther = dl <= dr ? node.right : node.left;
    if (std::min(dl, dr) < best2) query(nearFirst, p, best, best2);
    if (std::max(dl, dr) < best2) query(farther, p, best, best2);
}

MeshDistance::Closest MeshDistance::closest(const Vec3& p, double maxDistance) const {
    Closest best;
    if (tris_.empty()) return best;
    double best2 = maxDistance == std::numeric_limits<double>::infinity()
                       ? std::numeric_limits<double>::infinity()
                       : maxDistance * maxDistance;
    if (boxDistance2(nodes_.front().box, p) < best2) query(0, p, best, best2);
    if (best.triangle >= 0) best.distance = std::sqrt(best2);
    return best;
}

void MeshDistance::querySegment(int n, const Vec3& p, const Vec3& q, const Aabb& box, SegmentClosest& best, double& best2) const {
    const Node& node = nodes_[std::size_t(n)];
    if (node.left < 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
            Vec3 onSegment, onTriangle;
            const double d2 = segmentTriangle2(p, q, tris_[i].a, tris_[i].b, tris_[i].c, onSegment, onTriangle);
            if (d2 < best2) {
                best2 = d2;
                best.onSegment = onSegment;
                best.point = onTriangle;
                best.triangle = i;
            }
        }
        return;
    }
    const double dl = nodes_[std::size_t(node.left)].box.distance(box), dr = nodes_[std::size_t(node.right)].box.distance(box);
    const int nearFirst = dl <= dr ? node.left : node.right, farther = dl <= dr ? node.right : node.left;
    if (std::min(dl, dr) * std::min(dl, dr) < best2) querySegment(nearFirst, p, q, box, best, best2);
    if (std::max(dl, dr) * std::max(dl, dr) < best2) querySegment(farther, p, q, box, best, best2);
}

MeshDistance::SegmentClosest MeshDistance::closestToSegment(const Vec3& p, const Vec3& q, double maxDistance) const {
    SegmentClosest best;
    if (tris_.empty()) return best;
    double best2 = std::isinf(maxDistance) ? maxDistance : maxDistance * maxDistance;
    Aabb box;
    box.extend(p), box.extend(q);
    const double d0 = nodes_.front().box.distance(box);
    if (d0 * d0 < best2) querySegment(0, p, q, box, best, best2);
    if (best.triangle >= 0) best.distance = std::sqrt(best2);
    return best;
}

MeshPairDistance meshPairDistance(const Mesh& ma, const MeshDistance& qa, const Pose& pa, const Mesh& mb, const MeshDistance& qb,
                                  const Pose& pb, double maxDistance) {
    MeshPairDistance out;
    out.distance = maxDistance;
    bool found = false;
    // A's edges against B's triangles, in B's frame.
    const Pose aToB = pb.inverse() * pa;
    std::vector<std::pair<std::int32_t, std::int32_t>> edges;
    edges.reserve(ma.triangles.size() * 3);
    for (const auto& t : ma.triangles)
        for (int k = 0; k < 3; ++k) edges.emplace_back(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const auto& [i, j] : edges) {
        const Vec3 p = aToB.transformPoint(ma.vertices[std::size_t(i)]), q = aToB.transformPoint(ma.vertices[std::size_t(j)]);
        const auto c = qb.closestToSegment(p, q, out.distance);
        if (c.triangle >= 0 && (!found || c.distance < out.distance)) {
            found = true;
            out.distance = c.distance;
            out.pointA = pb.transformPoint(c.onSegment);
            out.pointB = pb.transformPoint(c.point);
            if (out.distance == 0) return out;
        }
    }
    // B's vertices against A's triangles, in A's frame.
    const Pose bToA = pa.inverse() * pb;
    for (const auto& v : mb.vertices) {
        const Vec3 p = bToA.transformPoint(v);
        const auto c = qa.closest(p, out.distance);
        if (c.triangle >= 0 && (!found || c.distance < out.distance)) {
            found = true;
            out.distance = c.distance;
            out.pointA = pa.transformPoint(c.point);
            out.pointB = pa.transformPoint(p);
        }
    }
    out.found = found;
    return out;
}

// The same ray-triangle test as sdk::containsPoint's (Moller-Trumbore, hits with t > 0), so
// that the counts agree exactly.
bool MeshDistance::rayHitsTriangle(const Tri& t, const Vec3& o, const Vec3& dir) {
    const Vec3& a = t.a;
    const Vec3 e1 = t.b - a, e2 = t.c - a;
    const Vec3 p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) return false;
    const double inv = 1.0 / det;
    const Vec3 s = o - a;
    const double u = s.dot(p) * inv;
    if (u < 0 || u > 1) return false;
    const Vec3 q = s.cross(e1);
    const double v = dir.dot(q) * inv;
    if (v < 0 || u + v > 1) return false;
    return e2.dot(q) * inv > 0;
}

int MeshDistance::rayCount(int n, const Vec3& o, const Vec3& dir, const Vec3& inv) const {
    const Node& node = nodes_[std::size_t(n)];
    // Slab test against the box grown by a margin, so that rounding never culls a triangle the
    // exact test would count.
    const Vec3 grow = Vec3::Constant(1e-9 * (node.box.extents().maxCoeff() + 1.0));
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
        const double lo = node.box.min[k] - grow[k], hi = node.box.max[k] + grow[k];
        if (dir[k] == 0) {
            if (o[k] < lo || o[k] > hi) return 0;
            continue;
        }
        double a = (lo - o[k]) * inv[k], b = (hi - o[k]) * inv[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a), t1 = std::min(t1, b);
        if (t0 > t1) return 0;
    }
    if (node.left < 0) {
        int hits = 0;
        for (int i = node.first; i < node.first + node.count; ++i) hits += rayHitsTriangle(tris_[std::size_t(i)], o, dir);
        return hits;
    }
    return rayCount(node.left, o, dir, inv) + rayCount(node.right, o, dir, inv);
}

int MeshDistance::rayCrossings(const Vec3& o, const Vec3& dir) const {
    if (tris_.empty()) return 0;
    const Vec3 inv(dir.x() != 0 ? 1 / dir.x() : 0, dir.y() != 0 ? 1 / dir.y() : 0, dir.z() != 0 ? 1 / dir.z() : 0);
    return rayCount(0, o, dir, inv);
}

bool MeshDistance::inside(const Vec3& p) const {
    static const Vec3 dirs[3] = {Vec3(0.5773502691896258, 0.5773502691896258, 0.5773502691896258),
                                 Vec3(-0.3129470971, 0.8408963796, 0.4415472271).normalized(),
                                 Vec3(0.7205331231, -0.2411987511, -0.6500412318).normalized()};
    int votes = 0;
    for (const auto& d : dirs) votes += rayCrossings(p, d) % 2;
    return votes >= 2;
}

bool MeshDistance::overlaps(int n, const Aabb& box) const {
    const Node& node = nodes_[n];
    if (!node.box.overlaps(box)) return false;
    if (node.left < 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
            Aabb t;
            t.extend(tris_[i].a), t.extend(tris_[i].b), t.extend(tris_[i].c);
            if (t.overlaps(box)) return true;
        }
        return false;
    }
    return overlaps(node.left, box) || overlaps(node.right, box);
}

bool MeshDistance::overlapsAny(const Aabb& box) const { return !tris_.empty() && !box.empty() && overlaps(0, box); }

}  // namespace protoplan::sdk
