#include "protoplan/util/mesh_query.h"

#include <algorithm>
#include <numeric>

namespace protoplan::sdk {
namespace {

double boxDistance2(const Aabb& b, const Vec3& p) {
    return (b.min - p).cwiseMax(p - b.max).cwiseMax(Vec3::Zero()).squaredNorm();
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
