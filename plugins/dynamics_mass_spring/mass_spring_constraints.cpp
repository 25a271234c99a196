#include "mass_spring_constraints.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace protoplan::plugins::dynamics_mass_spring {

void dihedralGradient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, std::array<Vec3, 4>& g) {
    // Bridson, Marino & Fedkiw 2003 (x1 = c, x2 = d, x3 = a, x4 = b); their bending modes are
    // -d(angle)/dx for the angle of dihedralAngle().
    const Vec3 e = b - a;
    const double en = e.norm();
    const Vec3 n1 = e.cross(c - a), n2 = (d - a).cross(e);
    const double q1 = n1.squaredNorm(), q2 = n2.squaredNorm();
    if (en <= 0 || q1 <= 0 || q2 <= 0) {
        for (auto& v : g) v.setZero();
        return;
    }
    const Vec3 m1 = n1 / q1, m2 = n2 / q2;
    const Vec3 uc = en * m1;
    const Vec3 ud = en * m2;
    const Vec3 ua = ((c - b).dot(e) / en) * m1 + ((d - b).dot(e) / en) * m2;
    const Vec3 ub = -((c - a).dot(e) / en) * m1 - ((d - a).dot(e) / en) * m2;
    g[0] = -ua;
    g[1] = -ub;
    g[2] = -uc;
    g[3] = -ud;
}

double projectVolume(const MassSpringModel& m, std::span<Vec3> x, double eps, int iterations) {
    const double v0 = m.restVolume;
    if (!(v0 > 0) || m.triangles.empty()) return 0;
    std::vector<Vec3> grad(m.surfaceCount);
    // The volume and its gradient are taken about the surface's mean point (translation
    // invariant for a closed surface; better conditioned far from the origin).
    auto volumeAbout = [&](const Vec3& o) {
        double v = 0;
        for (const auto& t : m.triangles) v += (x[t[0]] - o).dot((x[t[1]] - o).cross(x[t[2]] - o));
        return v / 6;
    };
    const double inner = eps * (1 - 1e-3);  // aim just inside the band, so rounding keeps it
    double err = 0;
    for (int it = 0; it <= iterations; ++it) {
        Vec3 o = Vec3::Zero();
        for (int i = 0; i < m.surfaceCount; ++i) o += x[i];
        o /= std::max(1, m.surfaceCount);
        const double v = volumeAbout(o);
        err = std::abs(v - v0) / v0;
        if (err <= eps || it == iterations) break;
        const double target = std::clamp(v, v0 * (1 - inner), v0 * (1 + inner));
        const double c = v - target;
        std::fill(grad.begin(), grad.end(), Vec3::Zero());
        for (const auto& t : m.triangles) {
            const Vec3 p0 = x[t[0]] - o, p1 = x[t[1]] - o, p2 = x[t[2]] - o;
            grad[t[0]] += p1.cross(p2) / 6;
            grad[t[1]] += p2.cross(p0) / 6;
            grad[t[2]] += p0.cross(p1) / 6;
        }
        double denom = 0;
        for (int i = 0; i < m.surfaceCount; ++i) denom += grad[i].squaredNorm() / m.mass[i];
        if (!(denom > 0)) break;
        const double lambda = c / denom;
        for (int i = 0; i < m.surfaceCount; ++i) x[i] -= (lambda / m.mass[i]) * grad[i];
    }
    return err;
}

namespace {

// One bending sweep: each hinge more than `band` from its rest angle moves the fraction
// `stiffness` of the way back to `aim` (<= band) from it. Returns the largest |angle - rest| and
// the summed excess over `band`, both before the corrections.
std::pair<double, double> bendingSweep(const MassSpringModel& m, std::span<Vec3> x, double stiffness, double band,
                                       double aim) {
    double worst = 0, excess = 0;
    std::array<Vec3, 4> g;
    for (const auto& h : m.hinges) {
        const int id[4] = {h.a, h.b, h.c, h.d};
        double c = dihedralAngle(x[h.a], x[h.b], x[h.c], x[h.d]) - h.restAngle;
        c = std::remainder(c, 2 * M_PI);
        worst = std::max(worst, std::abs(c));
        if (std::abs(c) <= band || c == 0) continue;
        excess += std::abs(c) - band;
        const double error = c - std::copysign(aim, c);  // to the aim on this side
        dihedralGradient(x[h.a], x[h.b], x[h.c], x[h.d], g);
        double denom = 0;
        for (int k = 0; k < 4; ++k) denom += g[k].squaredNorm() / m.mass[id[k]];
        if (!(denom > 1e-30)) continue;
        const double s = stiffness * error / denom;
        for (int k = 0; k < 4; ++k) x[id[k]] -= (s / m.mass[id[k]]) * g[k];
    }
    return {worst, excess};
}

}  // namespace

double projectBending(const MassSpringModel& m, std::span<Vec3> x, double stiffness) {
    if (stiffness <= 0) return 0;
    return bendingSweep(m, x, stiffness, 0.0, 0.0).first;
}

double projectBendingBand(const MassSpringModel& m, std::span<Vec3> x, double stiffness, double tolerance) {
    if (stiffness <= 0) return bendingExcess(m, x, tolerance);
    const double band = std::max(0.0, tolerance);
    return bendingSweep(m, x, std::min(stiffness, 1.0), band, 0.99 * band).second;
}

double bendingExcess(const MassSpringModel& m, std::span<const Vec3> x, double tolerance) {
    double excess = 0;
    for (const auto& h : m.hinges) {
        const double c = std::remainder(dihedralAngle(x[h.a], x[h.b], x[h.c], x[h.d]) - h.restAngle, 2 * M_PI);
        excess += std::max(0.0, std::abs(c) - tolerance);
    }
    return excess;
}

double projectMaterialLimits(const MassSpringModel& m, std::span<Vec3> x, int maxSweeps) {
    for (int sweep = 0; sweep < maxSweeps; ++sweep) {
        bool moved = false;
        for (const auto& s : m.springs) {
            if (s.stressLimit <= 0) continue;
            const Vec3 d = x[s.b] - x[s.a];
            const double l = d.norm();
            const double strain = std::abs(l - s.rest) / s.rest;
            if (strain <= s.stressLimit) continue;
            const double lim = 0.999 * s.stressLimit;
            const double target = l > s.rest ? s.rest * (1 + lim) : s.rest * std::max(0.0, 1 - lim);
            if (l <= 0) continue;  // coincident points: no direction to push along
            const Vec3 u = d / l;
            const double wa = 1 / m.mass[s.a], wb = 1 / m.mass[s.b];
            const double delta = l - target;
            x[s.a] += (wa / (wa + wb) * delta) * u;
            x[s.b] -= (wb / (wa + wb) * delta) * u;
            moved = true;
        }
        if (!moved) break;
    }
    return maxStressRatio(m, x);
}

double strainExcess(const MassSpringModel& m, std::span<const Vec3> x, double limit) {
    double excess = 0;
    for (const auto& s : m.springs) excess += std::max(0.0, springStress(s, x) - limit);
    return excess;
}

double volumeExcess(const MassSpringModel& m, std::span<const Vec3> x, double eps) {
    const double v0 = m.restVolume;
    if (!(v0 > 0) || m.triangles.empty()) return 0;
    return std::max(0.0, std::abs(enclosedVolume(m, x) - v0) - eps * v0) / v0;
}

// ---- obstacles ------------------------------------------------------------------------------

namespace {

bool isManifold(const sdk::Mesh& mesh) {
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k)
            if (++directed[{t[k], t[(k + 1) % 3]}] > 1) return false;
    for (const auto& [e, count] : directed)
        if (!directed.count({e.second, e.first})) return false;
    return !mesh.triangles.empty();
}

// An open mesh whose triangles agree on a front side: no directed edge twice (each edge in at most
// two triangles, met in opposite directions), so pseudo-normals give a side away from its boundary.
bool consistentlyOriented(const sdk::Mesh& mesh) {
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k)
            if (++directed[{t[k], t[(k + 1) % 3]}] > 1) return false;
    return !mesh.triangles.empty();
}

}  // namespace

namespace {

sdk::Aabb pointBox(const Vec3& p) { return {p, p}; }

sdk::Aabb segmentBox(const Vec3& a, const Vec3& b) { return {a.cwiseMin(b), a.cwiseMax(b)}; }

}  // namespace

// The features the two-sided test looks at. A solid can poke into the robot's surface only with
// a convex part, whose extreme points are convex vertices or lie on convex edges; so only edges
// whose dihedral angle is convex (beyond rounding) and vertices with at least one of them are
// kept, with a tree over each. Parity meshes (T-junctions) keep every edge and vertex.
void ObstacleSet::findConvexFeatures(Obstacle& o) {
    o.convexVertices.clear();
    o.convexEdges.clear();
    o.convexVertexNormal.clear();
    o.convexEdgeNormal.clear();
    if (o.mode == Mode::Sheet) return;
    const auto& mesh = o.mesh;
    std::map<std::pair<int, int>, int> faceOf;  // directed edge -> triangle
    for (int f = 0; f < int(mesh.triangles.size()); ++f)
        for (int k = 0; k < 3; ++k) faceOf[{mesh.triangles[f][k], mesh.triangles[f][(k + 1) % 3]}] = f;
    std::vector<char> convexVertex(mesh.vertices.size(), 0);
    // A facing sheet's boundary edge is a knife edge: convex, pointing out of its triangle within
    // its plane (its vertices point along the sum of their boundary edges' directions).
    std::vector<Vec3> rimNormal(o.mode == Mode::Facing ? mesh.vertices.size() : 0, Vec3::Zero());
    for (const auto& [e, f] : faceOf) {
        const auto g = faceOf.find({e.second, e.first});
        if (o.mode == Mode::Facing && g == faceOf.end()) {
            const auto& t = mesh.triangles[std::size_t(f)];
            int c = t[0];
            for (int k = 0; k < 3; ++k)
                if (t[k] != e.first && t[k] != e.second) c = t[k];
            const Vec3 a = mesh.vertices[std::size_t(e.first)], d = mesh.vertices[std::size_t(e.second)] - a;
            Vec3 out = o.faceNormal[std::size_t(f)].cross(d);
            if (out.dot(mesh.vertices[std::size_t(c)] - a) > 0) out = -out;
            out = out.norm() > 0 ? Vec3(out.normalized()) : Vec3::Zero();
            o.convexEdges.push_back({e.first, e.second});
            o.convexEdgeNormal.push_back(out);
            rimNormal[std::size_t(e.first)] += out;
            rimNormal[std::size_t(e.second)] += out;
            convexVertex[std::size_t(e.first)] = convexVertex[std::size_t(e.second)] = 1;
            continue;
        }
        if (e.first > e.second) continue;  // each undirected edge once, in (min, max) order
        bool convex = true;
        if (o.mode == Mode::Pseudonormal || o.mode == Mode::Facing) {
            if (g == faceOf.end()) continue;
            // Convex when the other triangle's third vertex lies behind this triangle's plane.
            const auto& t = mesh.triangles[g->second];
            int c = t[0];
            for (int k = 0; k < 3; ++k)
                if (t[k] != e.first && t[k] != e.second) c = t[k];
            const Vec3 d = mesh.vertices[c] - mesh.vertices[e.first];
            convex = o.faceNormal[f].dot(d) < -1e-9 * d.norm();
        }
        if (!convex) continue;
        o.convexEdges.push_back({e.first, e.second});
        const Vec3 m = o.faceNormal[f] + (g != faceOf.end() ? o.faceNormal[g->second] : Vec3::Zero());
        o.convexEdgeNormal.push_back(m.norm() > 0 ? Vec3(m.normalized()) : Vec3::Zero());
        convexVertex[std::size_t(e.first)] = convexVertex[std::size_t(e.second)] = 1;
    }
    for (int v = 0; v < int(mesh.vertices.size()); ++v)
        if (convexVertex[std::size_t(v)]) {
            o.convexVertices.push_back(v);
            const bool rim = o.mode == Mode::Facing && o.boundaryVertex[std::size_t(v)];
            const Vec3& m = rim ? rimNormal[std::size_t(v)] : o.vertexNormal[std::size_t(v)];
            o.convexVertexNormal.push_back(m.norm() > 0 ? Vec3(m.normalized()) : Vec3::Zero());
        }
    std::vector<sdk::Aabb> boxes;
    for (int v : o.convexVertices) boxes.push_back(pointBox(mesh.vertices[std::size_t(v)]));
    if (!boxes.empty()) o.vertexTree.build(boxes);
    boxes.clear();
    for (const auto& e : o.convexEdges)
        boxes.push_back(segmentBox(mesh.vertices[std::size_t(e[0])], mesh.vertices[std::size_t(e[1])]));
    if (!boxes.empty()) o.edgeTree.build(boxes);
}

double ObstacleSet::boundaryDistance(const Obstacle& o, const Vec3& local) {
    double best2 = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : o.boundarySegments) {
        const Vec3 d = b - a;
        const double len2 = d.squaredNorm();
        const double t = len2 > 0 ? std::clamp((local - a).dot(d) / len2, 0.0, 1.0) : 0.0;
        best2 = std::min(best2, (a + t * d - local).squaredNorm());
    }
    return std::sqrt(best2);
}

void ObstacleSet::computeNormals(Obstacle& o) {
    const auto& mesh = o.mesh;
    const int nt = int(mesh.triangles.size());
    o.faceNormal.resize(nt);
    o.vertexNormal.assign(mesh.vertices.size(), Vec3::Zero());
    o.edgeNormal.assign(nt, {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
    std::map<std::pair<int, int>, Vec3> edgeSum;
    for (int f = 0; f < nt; ++f) {
        const auto& t = mesh.triangles[f];
        const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
        o.faceNormal[f] = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
        for (int k = 0; k < 3; ++k) {
            const Vec3& p = mesh.vertices[t[k]];
            const Vec3 e1 = mesh.vertices[t[(k + 1) % 3]] - p, e2 = mesh.vertices[t[(k + 2) % 3]] - p;
            const double angle = (e1.norm() > 0 && e2.norm() > 0)
                                     ? std::acos(std::clamp(e1.normalized().dot(e2.normalized()), -1.0, 1.0))
                                     : 0.0;
            o.vertexNormal[t[k]] += angle * o.faceNormal[f];
            // (Eigen's default Vec3 is uninitialised: insert zero explicitly.)
            edgeSum.try_emplace(std::minmax<int>(t[k], t[(k + 1) % 3]), Vec3::Zero()).first->second += o.faceNormal[f];
        }
    }
    std::map<std::pair<int, int>, int> edgeUses;
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) ++edgeUses[std::minmax<int>(t[k], t[(k + 1) % 3])];
    o.boundaryVertex.assign(mesh.vertices.size(), 0);
    o.boundaryEdge.assign(nt, {0, 0, 0});
    o.boundarySegments.clear();
    for (int f = 0; f < nt; ++f) {
        const auto& t = mesh.triangles[f];
        for (int k = 0; k < 3; ++k) {
            const auto e = std::minmax<int>(t[k], t[(k + 1) % 3]);
            o.edgeNormal[f][k] = edgeSum[e];
            if (edgeUses[e] == 1) {
                o.boundaryEdge[f][k] = 1;
                o.boundarySegments.push_back({mesh.vertices[std::size_t(e.first)], mesh.vertices[std::size_t(e.second)]});
                o.boundaryVertex[std::size_t(e.first)] = o.boundaryVertex[std::size_t(e.second)] = 1;
            }
        }
    }
}

int ObstacleSet::add(const sdk::Mesh& input, const sdk::Pose& pose, bool closed) {
    auto o = std::make_unique<Obstacle>();
    o->mesh = sdk::weldVertices(input);
    const auto& mesh = o->mesh;
    if (mesh.triangles.empty()) throw std::invalid_argument("an obstacle mesh has no triangles");
    o->distance = std::make_unique<sdk::MeshDistance>(mesh);
    if (!closed)
        o->mode = Mode::Sheet;
    else if (isManifold(mesh))
        o->mode = Mode::Pseudonormal;
    else if (sdk::isClosed(mesh))
        o->mode = Mode::Parity;
    else
        o->mode = Mode::Sheet;
    computeNormals(*o);
    const int nt = int(mesh.triangles.size());
    // Map the distance structure's triangle order back to the mesh's: each triangle's centroid
    // lies on it alone (barring degenerate or coincident triangles, left unmapped).
    o->triangleOf.assign(nt, -1);
    for (int f = 0; f < nt; ++f) {
        const auto& t = mesh.triangles[f];
        const Vec3 c = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3;
        const auto q = o->distance->closest(c);
        if (q.triangle < 0 || q.triangle >= nt || q.distance > 1e-12 * (1 + c.norm())) continue;
        int& slot = o->triangleOf[q.triangle];
        slot = slot == -1 ? f : -2;  // -2: two triangles claimed it
    }
    for (int& v : o->triangleOf)
        if (v < 0) v = -1;
    findConvexFeatures(*o);
    obstacles_.push_back(std::move(o));
    setPose(int(obstacles_.size()) - 1, pose);
    return int(obstacles_.size()) - 1;
}

bool ObstacleSet::faceTowards(int i, std::span<const Vec3> x) {
    Obstacle& o = *obstacles_[i];
    if (o.mode != Mode::Sheet || !consistentlyOriented(o.mesh)) return false;
    // Each point votes with the side of its closest feature; points closest to the open boundary,
    // or on the sheet, have no side and abstain.
    o.mode = Mode::Facing;
    int front = 0, back = 0;
    const double onSheet = 1e-12 * std::max(1.0, o.distance->bounds().extents().maxCoeff());
    for (const auto& p : x) {
        Vec3 n, c;
        bool boundary = false;
        const double sd = localSigned(o, o.pose.inverseTransformPoint(p), n, c, std::numeric_limits<double>::infinity(), &boundary);
        if (!std::isfinite(sd) || boundary || std::abs(sd) <= onSheet) continue;
        (sd < 0 ? back : front) += 1;
    }
    if (front == back) {
        o.mode = Mode::Sheet;
        return false;
    }
    if (back > front) {
        for (auto& t : o.mesh.triangles) std::swap(t[1], t[2]);
        computeNormals(o);
    }
    findConvexFeatures(o);
    return true;
}

void ObstacleSet::setPose(int i, const sdk::Pose& pose, const Vec3& linearVelocity, const Vec3& angularVelocity,
                          const Vec3& velocityOrigin) {
    Obstacle& o = *obstacles_[i];
    o.pose = pose;
    o.linearVelocity = linearVelocity;
    o.angularVelocity = angularVelocity;
    o.origin = velocityOrigin;
    o.worldBox = o.distance->bounds().transformed(pose);
}

Vec3 ObstacleSet::velocityAt(int i, const Vec3& p) const {
    const Obstacle& o = *obstacles_[i];
    return o.linearVelocity + o.angularVelocity.cross(p - o.pose.transformPoint(o.origin));
}

int ObstacleSet::meshTriangle(const Obstacle& o, const Vec3& p, const sdk::MeshDistance::Closest& q) {
    if (q.triangle >= 0 && q.triangle < int(o.triangleOf.size()) && o.triangleOf[q.triangle] >= 0) {
        const int f = o.triangleOf[q.triangle];
        const auto& t = o.mesh.triangles[f];
        const Vec3 c = sdk::closestPointOnTriangle(p, o.mesh.vertices[t[0]], o.mesh.vertices[t[1]], o.mesh.vertices[t[2]]);
        if ((c - q.point).norm() <= 1e-12 * (1 + p.norm())) return f;
    }
    // Unmapped: the mesh triangle whose closest point is the one found.
    int best = -1;
    double bestD = std::numeric_limits<double>::infinity();
    for (int f = 0; f < int(o.mesh.triangles.size()); ++f) {
        const auto& t = o.mesh.triangles[f];
        const Vec3 c = sdk::closestPointOnTriangle(p, o.mesh.vertices[t[0]], o.mesh.vertices[t[1]], o.mesh.vertices[t[2]]);
        const double d = (c - q.point).squaredNorm();
        if (d < bestD) {
            bestD = d;
            best = f;
        }
    }
    return best;
}

// Signed distance in the obstacle's frame; `normal` outward at the closest point.
double ObstacleSet::localSigned(const Obstacle& o, const Vec3& p, Vec3& normal, Vec3& closest, double maxDistance,
                                bool* onBoundary) const {
    const auto q = o.distance->closest(p, maxDistance);
    if (!std::isfinite(q.distance)) return std::numeric_limits<double>::infinity();
    closest = q.point;
    const int tri = meshTriangle(o, p, q);
    const Vec3 diff = p - q.point;
    const double d = diff.norm();
    if (o.mode == Mode::Sheet) {
        normal = d > 1e-14 ? Vec3(diff / d) : o.faceNormal[tri];
        return d - sheet_;
    }
    // The feature of the triangle the closest point lies on, from its barycentric coordinates.
    const auto& t = o.mesh.triangles[tri];
    const Vec3 &A = o.mesh.vertices[t[0]], &B = o.mesh.vertices[t[1]], &C = o.mesh.vertices[t[2]];
    Vec3 feature = o.faceNormal[tri];
    bool boundary = false;  // the closest point on a sheet's open boundary: no side there
    {
        const Vec3 v0 = B - A, v1 = C - A, v2 = q.point - A;
        const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
        const double den = d00 * d11 - d01 * d01;
        if (den > 0) {
            const double bv = (d11 * d20 - d01 * d21) / den, bw = (d00 * d21 - d01 * d20) / den, bu = 1 - bv - bw;
            const double tol = 1e-9;
            const auto& be = o.boundaryEdge[tri];
            if (bu > 1 - tol) {
                feature = o.vertexNormal[t[0]];
                boundary = o.boundaryVertex[std::size_t(t[0])];
            } else if (bv > 1 - tol) {
                feature = o.vertexNormal[t[1]];
                boundary = o.boundaryVertex[std::size_t(t[1])];
            } else if (bw > 1 - tol) {
                feature = o.vertexNormal[t[2]];
                boundary = o.boundaryVertex[std::size_t(t[2])];
            } else if (bw < tol) {
                feature = o.edgeNormal[tri][0];  // A-B
                boundary = be[0];
            } else if (bu < tol) {
                feature = o.edgeNormal[tri][1];  // B-C
                boundary = be[1];
            } else if (bv < tol) {
                feature = o.edgeNormal[tri][2];  // C-A
                boundary = be[2];
            }
        }
    }
    if (onBoundary) *onBoundary = boundary;
    bool inside;
    if (o.mode == Mode::Parity)
        inside = sdk::containsPoint(o.mesh, p);
    else if (o.mode == Mode::Facing && boundary)
        inside = false;
    else
        inside = diff.dot(feature) < 0;
    if (d > 1e-14)
        normal = inside ? Vec3(-diff / d) : Vec3(diff / d);
    else
        normal = feature.norm() > 0 ? Vec3(feature.normalized()) : o.faceNormal[tri];
    return inside ? -d : d;
}

double ObstacleSet::signedDistance(int i, const Vec3& p, Vec3* normal, Vec3* closest, double maxDistance) const {
    const Obstacle& o = *obstacles_[i];
    const Vec3 local = o.pose.inverseTransformPoint(p);
    Vec3 n, c;
    // Beyond maxDistance from the box, nothing is within reach; inside the box a deep point's
    // surface may be far, so look without limit there.
    const sdk::Aabb box = o.distance->bounds();
    const bool inBox = (local.array() >= box.min.array()).all() && (local.array() <= box.max.array()).all();
    const double reach = inBox && o.mode != Mode::Sheet ? std::numeric_limits<double>::infinity()
                                                        : maxDistance + (o.mode == Mode::Sheet ? sheet_ : 0.0);
    const double sd = localSigned(o, local, n, c, reach);
    if (!std::isfinite(sd) || sd > maxDistance) return std::numeric_limits<double>::infinity();
    if (normal) *normal = o.pose.transformVector(n);
    if (closest) *closest = o.pose.transformPoint(c);
    return sd;
}

sdk::Aabb ObstacleSet::reachBox(int i) const {
    const Obstacle& o = *obstacles_[i];
    return o.worldBox.grown(reach(o));
}

void ObstacleSet::detectIn(int i, std::span<const Vec3> x, const sdk::Aabb& box, std::vector<Hit>& hits) const {
    const Obstacle& o = *obstacles_[i];
    const double r = reach(o);
    if (!o.worldBox.grown(r).overlaps(box)) return;
    const sdk::Aabb localBox = o.distance->bounds().grown(r);
    const double surfaceOffset = o.mode == Mode::Sheet ? sheet_ : 0.0;
    // The signed distance is 1-Lipschitz: a point that was d outside (obstacle frame) and has moved
    // less than d - margin since is still beyond the margin, and needs no query.
    auto& seen = o.seen;
    if (seen.size() != x.size()) seen.assign(x.size(), {Vec3::Zero(), -1.0});
    for (int k = 0; k < int(x.size()); ++k) {
        const Vec3 local = o.pose.inverseTransformPoint(x[k]);
        if ((local.array() < localBox.min.array()).any() || (local.array() > localBox.max.array()).any()) continue;
        auto& [at, clear] = seen[std::size_t(k)];
        if (clear > margin_ && (local - at).squaredNorm() < (clear - margin_) * (clear - margin_)) continue;
        Vec3 n, c;
        const bool inBox = (local.array() >= o.distance->bounds().min.array()).all() &&
                           (local.array() <= o.distance->bounds().max.array()).all();
        const double look = inBox && o.mode != Mode::Sheet ? std::numeric_limits<double>::infinity() : r;
        const double sd = localSigned(o, local, n, c, look);
        at = local;
        clear = std::isfinite(sd) ? sd : r;  // not found within the look: at least that far
        // A facing sheet has no side where the closest point is on its open boundary: a point can
        // change side there without crossing the surface, so the bound also keeps it from that
        // region (dist(boundary) - dist(surface), 2-Lipschitz, is 0 there).
        if (o.mode == Mode::Facing && clear > 0) clear = std::min(clear, 0.5 * (boundaryDistance(o, local) - clear));
        if (!std::isfinite(sd) || sd >= margin_) continue;
        hits.push_back({k, sd, o.pose.transformVector(n), o.pose.transformPoint(c + (surfaceOffset + margin_ + skin_) * n)});
    }
}

void ObstacleSet::detect(int i, std::span<const Vec3> x, std::vector<Hit>& hits) const {
    sdk::Aabb box;
    for (const auto& p : x) box.extend(p);
    if (!box.empty()) detectIn(i, x, box, hits);
}

namespace {

double apply(int obstacle, std::span<const ObstacleSet::Hit> hits, double margin, std::span<Vec3> x,
             std::vector<ObstacleSet::Contact>* contacts) {
    double worst = 0;
    for (const auto& h : hits) {
        worst = std::max(worst, -h.signedDistance);
        x[h.point] = h.target;
        if (contacts) contacts->push_back({h.point, obstacle, h.normal, margin - h.signedDistance});
    }
    return worst;
}

}  // namespace

double ObstacleSet::projectObstacle(int i, std::span<Vec3> x, std::vector<Contact>* contacts) const {
    std::vector<Hit> hits;
    detect(i, x, hits);
    return apply(i, hits, margin_, x, contacts);
}

double ObstacleSet::project(std::span<Vec3> x, std::vector<Contact>* contacts) const {
    if (obstacles_.empty() || x.empty()) return 0;
    // One box for all obstacles (taken before any point moves), as the points barely move.
    sdk::Aabb points;
    for (const auto& p : x) points.extend(p);
    double worst = 0;
    std::vector<Hit> hits;
    for (int i = 0; i < int(obstacles_.size()); ++i) {
        hits.clear();
        detectIn(i, x, points, hits);
        worst = std::max(worst, apply(i, hits, margin_, x, contacts));
    }
    return worst;
}

void ObstacleSet::detectSurface(int i, const RobotSurface& s, std::vector<SurfaceHit>& hits,
                                SurfaceScratch& scratch) const {
    const Obstacle& o = *obstacles_[i];
    if (o.mode == Mode::Sheet || (o.convexVertices.empty() && o.convexEdges.empty())) return;
    const sdk::Aabb& world = s.bounds();
    if (!o.worldBox.grown(margin_).overlaps(world)) return;
    // The robot's box in the obstacle's frame: the box of the transformed corners' box
    // (Arvo), which contains every surface point.
    const sdk::Aabb local = world.transformed(o.pose.inverse());
    const sdk::Aabb query = local.grown(margin_);
    if (!query.overlaps(o.distance->bounds())) return;
    const std::size_t nv = o.mesh.vertices.size();
    if (scratch.bound.size() < nv) {
        scratch.bound.assign(nv, 0.0);
        scratch.stamp.assign(nv, 0);
    }
    if (++scratch.generation == 0) {  // wrapped: forget every stamp
        std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0);
        scratch.generation = 1;
    }
    const std::uint32_t gen = scratch.generation;
    const double inf = std::numeric_limits<double>::infinity();

    // A feature point p inside the surface (or within the margin): the robot moves away from
    // the obstacle along the obstacle's outward normal m there (the direction the point
    // contacts push too, so the two never fight): the robot face met by the line through p
    // along m is pushed along m until p is `target` outside it.
    //  - p inside: the ray from p along -m must leave the robot first, and its exits minus
    //    entries over the whole robot must be positive (p inside by the ray as well). Where the
    //    pseudo-normal and the ray disagree, the robot's surface intersects itself there (a
    //    fold; this plugin has no self-collision) and "inside" means nothing: no hit.
    //  - p outside within the margin: the face the ray along +m enters within the margin (none
    //    there: no hit; the margin is kept along m only).
    const double reachRay = world.extents().norm() + margin_;
    auto addHit = [&](int feature, const Vec3& p, const RobotSurface::Closest& c, const Vec3& m) {
        SurfaceHit h{feature, p, c.signedDistance, c.triangle, c.bary, c.normal};
        if (c.signedDistance < 0) {
            if (m.squaredNorm() == 0) return;
            const auto ray = s.raycast(p, -m, reachRay);
            if (ray.triangle < 0 || !ray.exiting || ray.winding < 1) return;
            h.triangle = ray.triangle;
            h.bary = ray.bary;
            h.normal = -m;
        } else {
            if (m.squaredNorm() == 0) return;
            const auto ray = s.raycast(p, m, margin_);
            if (ray.triangle < 0 || ray.exiting) return;
            h.triangle = ray.triangle;
            h.bary = ray.bary;
            h.normal = -m;
        }
        hits.push_back(h);
    };

    // Convex vertices in the box. The signed distance is 1-Lipschitz: a vertex within
    // d - margin of one whose distance d was measured is outside beyond the margin, and needs no
    // query (the tree's order keeps neighbours together).
    Vec3 refPoint = Vec3::Zero();
    double refDistance = -inf;
    int hint = -1;
    o.vertexTree.query(query, [&](int item) {
        const int v = o.convexVertices[std::size_t(item)];
        const Vec3 p = o.pose.transformPoint(o.mesh.vertices[std::size_t(v)]);
        const double gap = refDistance - (p - refPoint).norm();
        if (gap > margin_) {
            scratch.bound[std::size_t(v)] = gap;
            scratch.stamp[std::size_t(v)] = gen;
            return;
        }
        const auto c = s.closest(p, hint);
        hint = c.triangle;
        refPoint = p;
        refDistance = c.signedDistance;
        scratch.bound[std::size_t(v)] = c.signedDistance;
        scratch.stamp[std::size_t(v)] = gen;
        if (c.signedDistance < margin_)
            addHit(v, p, c, o.pose.transformVector(o.convexVertexNormal[std::size_t(item)]));
    });

    // Convex edges in the box whose ends are both outside: one crossing the surface is inside it
    // between an entering and the next exiting crossing, and is pushed off at the deepest point
    // found there. An edge of length L whose ends are at least d_a and d_b from the surface
    // with d_a + d_b > L cannot reach it.
    const sdk::Aabb inner = local;
    auto lowerBound = [&](int v, const Vec3& localPoint) {
        if (scratch.stamp[std::size_t(v)] == gen) return scratch.bound[std::size_t(v)];
        // Not tested above: outside the robot's box (else it would have been), at least the
        // distance to that box away from the surface.
        return inner.distance(pointBox(localPoint));
    };
    auto& crossings = scratch.crossings;
    o.edgeTree.query(query, [&](int item) {
        const auto& e = o.convexEdges[std::size_t(item)];
        const Vec3& la = o.mesh.vertices[std::size_t(e[0])];
        const Vec3& lb = o.mesh.vertices[std::size_t(e[1])];
        const double da = lowerBound(e[0], la), db = lowerBound(e[1], lb);
        if (da < 0 || db < 0) return;  // an end inside: the vertex test moves that part
        const double length = (lb - la).norm();
        if (da + db > length) return;
        const Vec3 a = o.pose.transformPoint(la), b = o.pose.transformPoint(lb);
        s.crossings(a, b, crossings);
        if (crossings.empty()) return;
        const Vec3 d = b - a;
        // Pairs (entering, next exiting) bound a part of the edge inside the surface; its
        // deepest point is estimated where the planes of the two triangles crossed are equally
        // far (the ridge of the part inside), checked against the pair's midpoint.
        int open = -1;
        RobotSurface::Closest best;
        Vec3 bestPoint = Vec3::Zero();
        for (int k = 0; k < int(crossings.size()); ++k) {
            const auto& c = crossings[std::size_t(k)];
            if (c.entering) {
                open = k;
                continue;
            }
            if (open < 0) continue;
            const auto& in = crossings[std::size_t(open)];
            open = -1;
            const double sIn = -s.faceNormal(in.triangle).dot(d), sOut = -s.faceNormal(c.triangle).dot(d);
            std::array<double, 2> ts{0.5 * (in.t + c.t), 0.5 * (in.t + c.t)};
            if (sIn > 0 && sOut < 0) ts[0] = std::clamp((sIn * in.t - sOut * c.t) / (sIn - sOut), in.t, c.t);
            for (int probe = 0; probe < (ts[0] == ts[1] ? 1 : 2); ++probe) {
                const Vec3 p = a + ts[std::size_t(probe)] * d;
                const auto q = s.closest(p, in.triangle);
                if (q.signedDistance < best.signedDistance) {
                    best = q;
                    bestPoint = p;
                }
            }
        }
        if (best.triangle >= 0 && best.signedDistance < margin_)
            addHit(int(nv) + item, bestPoint, best, o.pose.transformVector(o.convexEdgeNormal[std::size_t(item)]));
    });
}

double ObstacleSet::penetration(std::span<const Vec3> x) const {
    double worst = 0;
    for (int i = 0; i < int(obstacles_.size()); ++i)
        for (const auto& p : x) {
            const double sd = signedDistance(i, p, nullptr, nullptr, 0.0);
            if (std::isfinite(sd)) worst = std::max(worst, -sd);
        }
    return worst;
}

// ---- trees and the robot's surface ------------------------------------------------------------

void BoxTree::build(std::span<const sdk::Aabb> boxes) {
    boxes_.assign(boxes.begin(), boxes.end());
    items_.resize(boxes.size());
    std::vector<Vec3> centres(boxes.size());
    for (std::size_t k = 0; k < boxes.size(); ++k) {
        items_[k] = int(k);
        centres[k] = boxes[k].center();
    }
    nodes_.clear();
    nodes_.reserve(boxes.size() / 2 + 2);
    if (!boxes.empty()) split(0, int(boxes.size()), centres);
}

int BoxTree::split(int first, int count, std::vector<Vec3>& centres) {
    const int id = int(nodes_.size());
    nodes_.emplace_back();
    sdk::Aabb box, spread;
    for (int k = first; k < first + count; ++k) {
        box.extend(boxes_[std::size_t(items_[std::size_t(k)])]);
        spread.extend(centres[std::size_t(items_[std::size_t(k)])]);
    }
    nodes_[std::size_t(id)].box = box;
    if (count <= 4) {
        nodes_[std::size_t(id)].first = first;
        nodes_[std::size_t(id)].count = count;
        return id;
    }
    int axis = 0;
    const Vec3 ext = spread.extents();
    if (ext.y() > ext[axis]) axis = 1;
    if (ext.z() > ext[axis]) axis = 2;
    const int half = count / 2;
    auto begin = items_.begin() + first;
    std::nth_element(begin, begin + half, begin + count, [&](int p, int q) {
        const double a = centres[std::size_t(p)][axis], b = centres[std::size_t(q)][axis];
        return a < b || (a == b && p < q);
    });
    const int left = split(first, half, centres);
    const int right = split(first + half, count - half, centres);
    nodes_[std::size_t(id)].left = left;
    nodes_[std::size_t(id)].right = right;
    return id;
}

void BoxTree::refit(std::span<const sdk::Aabb> boxes) {
    std::copy(boxes.begin(), boxes.end(), boxes_.begin());
    for (std::size_t n = nodes_.size(); n-- > 0;) {
        Node& node = nodes_[n];
        sdk::Aabb b;
        if (node.left < 0) {
            for (int k = node.first; k < node.first + node.count; ++k) b.extend(boxes_[std::size_t(items_[std::size_t(k)])]);
        } else {
            b = nodes_[std::size_t(node.left)].box;
            b.extend(nodes_[std::size_t(node.right)].box);
        }
        node.box = b;
    }
}

namespace {

sdk::Aabb triangleBox(const Vec3& a, const Vec3& b, const Vec3& c) {
    return {a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c)};
}

double boxDistance2(const sdk::Aabb& b, const Vec3& p) {
    const Vec3 gap = (b.min - p).cwiseMax(p - b.max).cwiseMax(Vec3::Zero());
    return gap.squaredNorm();
}

}  // namespace

RobotSurface::RobotSurface(const MassSpringModel& m) : tri_(m.triangles), x_(m.rest.begin(), m.rest.begin() + m.surfaceCount) {
    const int nt = int(tri_.size());
    std::map<std::pair<int, int>, int> faceOf;
    for (int f = 0; f < nt; ++f)
        for (int k = 0; k < 3; ++k) faceOf[{tri_[f][k], tri_[f][(k + 1) % 3]}] = f;
    neighbour_.assign(std::size_t(nt), {-1, -1, -1});
    for (int f = 0; f < nt; ++f)
        for (int k = 0; k < 3; ++k) {
            const auto g = faceOf.find({tri_[f][(k + 1) % 3], tri_[f][k]});
            if (g != faceOf.end()) neighbour_[std::size_t(f)][std::size_t(k)] = g->second;
        }
    aroundStart_.assign(x_.size() + 1, 0);
    for (const auto& t : tri_)
        for (int v : t) ++aroundStart_[std::size_t(v) + 1];
    for (std::size_t v = 0; v < x_.size(); ++v) aroundStart_[v + 1] += aroundStart_[v];
    around_.resize(std::size_t(aroundStart_.back()));
    std::vector<int> fill(aroundStart_.begin(), aroundStart_.end() - 1);
    for (int f = 0; f < nt; ++f)
        for (int v : tri_[std::size_t(f)]) around_[std::size_t(fill[std::size_t(v)]++)] = f;
    boxes_.resize(std::size_t(nt));
    for (int f = 0; f < nt; ++f) boxes_[std::size_t(f)] = triangleBox(x_[tri_[f][0]], x_[tri_[f][1]], x_[tri_[f][2]]);
    if (nt > 0) tree_.build(boxes_);
}

void RobotSurface::update(std::span<const Vec3> x) {
    std::copy(x.begin(), x.begin() + std::ptrdiff_t(x_.size()), x_.begin());
    for (std::size_t f = 0; f < tri_.size(); ++f) boxes_[f] = triangleBox(x_[tri_[f][0]], x_[tri_[f][1]], x_[tri_[f][2]]);
    if (!tri_.empty()) tree_.refit(boxes_);
}

Vec3 RobotSurface::faceNormal(int t) const {
    const auto& f = tri_[std::size_t(t)];
    const Vec3 n = (x_[f[1]] - x_[f[0]]).cross(x_[f[2]] - x_[f[0]]);
    const double l = n.norm();
    return l > 0 ? Vec3(n / l) : Vec3::Zero();
}

Vec3 RobotSurface::pseudoNormal(int t, const std::array<double, 3>& bary) const {
    const int nonzero = (bary[0] != 0) + (bary[1] != 0) + (bary[2] != 0);
    const auto& f = tri_[std::size_t(t)];
    if (nonzero == 3) return faceNormal(t);
    if (nonzero == 2) {
        // The edge (f[k], f[k+1]) is the one opposite the zero coordinate.
        const int zero = bary[0] == 0 ? 0 : bary[1] == 0 ? 1 : 2;
        const int k = (zero + 1) % 3;
        const int other = neighbour_[std::size_t(t)][std::size_t(k)];
        return faceNormal(t) + (other >= 0 ? faceNormal(other) : Vec3::Zero());
    }
    const int corner = bary[0] != 0 ? 0 : bary[1] != 0 ? 1 : 2;
    const int v = f[std::size_t(corner)];
    Vec3 n = Vec3::Zero();
    for (int k = aroundStart_[std::size_t(v)]; k < aroundStart_[std::size_t(v) + 1]; ++k) {
        const int g = around_[std::size_t(k)];
        const auto& tg = tri_[std::size_t(g)];
        const int c = tg[0] == v ? 0 : tg[1] == v ? 1 : 2;
        const Vec3 e1 = x_[tg[(c + 1) % 3]] - x_[v], e2 = x_[tg[(c + 2) % 3]] - x_[v];
        const double l1 = e1.norm(), l2 = e2.norm();
        if (l1 <= 0 || l2 <= 0) continue;
        n += std::acos(std::clamp(e1.dot(e2) / (l1 * l2), -1.0, 1.0)) * faceNormal(g);
    }
    return n;
}

RobotSurface::Closest RobotSurface::closest(const Vec3& p, int hint) const {
    Closest best;
    if (tri_.empty()) return best;
    double best2 = std::numeric_limits<double>::infinity();
    std::array<double, 3> bc{};
    auto test = [&](int t) {
        const auto& f = tri_[std::size_t(t)];
        const Vec3 q = sdk::closestPointOnTriangle(p, x_[f[0]], x_[f[1]], x_[f[2]], bc);
        const double d2 = (p - q).squaredNorm();
        if (d2 < best2) {
            best2 = d2;
            best.point = q;
            best.triangle = t;
            best.bary = bc;
        }
    };
    if (hint >= 0 && hint < int(tri_.size())) test(hint);
    const auto& nodes = tree_.nodes();
    const auto& items = tree_.items();
    int stack[96];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const auto& n = nodes[std::size_t(stack[--top])];
        if (boxDistance2(n.box, p) >= best2) continue;
        if (n.left < 0) {
            for (int k = n.first; k < n.first + n.count; ++k)
                if (items[std::size_t(k)] != hint) test(items[std::size_t(k)]);
            continue;
        }
        // The nearer child on top, so that it is searched first.
        const double dl = boxDistance2(nodes[std::size_t(n.left)].box, p);
        const double dr = boxDistance2(nodes[std::size_t(n.right)].box, p);
        if (dl <= dr) {
            stack[top++] = n.right;
            stack[top++] = n.left;
        } else {
            stack[top++] = n.left;
            stack[top++] = n.right;
        }
    }
    const Vec3 diff = p - best.point;
    const double d = std::sqrt(best2);
    const Vec3 feature = pseudoNormal(best.triangle, best.bary);
    const bool inside = diff.dot(feature) < 0;
    if (d > 0)
        best.normal = inside ? Vec3(-diff / d) : Vec3(diff / d);
    else
        best.normal = feature.norm() > 0 ? Vec3(feature.normalized()) : faceNormal(best.triangle);
    best.signedDistance = inside ? -d : d;
    return best;
}

namespace {

// Möller–Trumbore: where the line o + s dir meets triangle (a, b, c): s, the barycentric
// coordinates u, v of b and c, and det = -dir · (b - a) x (c - a) (positive where the line
// enters an outward-wound triangle). False when parallel or outside the triangle; s unchecked.
struct LineHit {
    double s = 0, u = 0, v = 0, det = 0;
};
bool lineTriangle(const Vec3& o, const Vec3& dir, const Vec3& a, const Vec3& b, const Vec3& c, LineHit& h) {
    const Vec3 e1 = b - a, e2 = c - a;
    const Vec3 pv = dir.cross(e2);
    h.det = e1.dot(pv);
    if (h.det == 0) return false;
    const double inv = 1 / h.det;
    const Vec3 tv = o - a;
    h.u = tv.dot(pv) * inv;
    if (h.u < 0 || h.u > 1) return false;
    const Vec3 qv = tv.cross(e1);
    h.v = dir.dot(qv) * inv;
    if (h.v < 0 || h.u + h.v > 1) return false;
    h.s = e2.dot(qv) * inv;
    return true;
}

}  // namespace

void RobotSurface::crossings(const Vec3& a, const Vec3& b, std::vector<Crossing>& out) const {
    out.clear();
    const Vec3 dir = b - a;
    tree_.query(segmentBox(a, b), [&](int t) {
        const auto& f = tri_[std::size_t(t)];
        LineHit h;
        if (!lineTriangle(a, dir, x_[f[0]], x_[f[1]], x_[f[2]], h) || h.s < 0 || h.s > 1) return;
        out.push_back({h.s, t, h.det > 0});
    });
    std::sort(out.begin(), out.end(), [](const Crossing& p, const Crossing& q) {
        return p.t < q.t || (p.t == q.t && p.triangle < q.triangle);
    });
}

RobotSurface::RayHit RobotSurface::raycast(const Vec3& o, const Vec3& dir, double maxT) const {
    RayHit best;
    if (tri_.empty() || !(maxT >= 0)) return best;
    const Vec3 inv(1 / dir.x(), 1 / dir.y(), 1 / dir.z());
    // Slab test: whether the ray meets the box within [0, maxT].
    auto reaches = [&](const sdk::Aabb& b) {
        double lo = 0, hi = maxT;
        for (int k = 0; k < 3; ++k) {
            if (dir[k] == 0) {
                if (o[k] < b.min[k] || o[k] > b.max[k]) return false;
                continue;
            }
            double t0 = (b.min[k] - o[k]) * inv[k], t1 = (b.max[k] - o[k]) * inv[k];
            if (t0 > t1) std::swap(t0, t1);
            lo = std::max(lo, t0);
            hi = std::min(hi, t1);
            if (lo > hi) return false;
        }
        return true;
    };
    const auto& nodes = tree_.nodes();
    const auto& items = tree_.items();
    int stack[96];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const auto& n = nodes[std::size_t(stack[--top])];
        if (!reaches(n.box)) continue;
        if (n.left >= 0) {
            stack[top++] = n.right;
            stack[top++] = n.left;
            continue;
        }
        for (int k = n.first; k < n.first + n.count; ++k) {
            const int t = items[std::size_t(k)];
            const auto& f = tri_[std::size_t(t)];
            LineHit h;
            if (!lineTriangle(o, dir, x_[f[0]], x_[f[1]], x_[f[2]], h) || h.s < 0 || h.s > maxT) continue;
            best.winding += h.det < 0 ? 1 : -1;  // negative det: the ray leaves there
            if (h.s < best.t || (h.s == best.t && t < best.triangle)) {
                best.t = h.s;
                best.triangle = t;
                best.bary = {1 - h.u - h.v, h.u, h.v};
                best.exiting = h.det < 0;
            }
        }
    }
    return best;
}

double pushTriangleOff(const MassSpringModel& m, std::span<Vec3> x, int tri, const std::array<double, 3>& bary,
                       const Vec3& normal, const Vec3& o, double target) {
    const auto& t = m.triangles[std::size_t(tri)];
    const Vec3 q = bary[0] * x[t[0]] + bary[1] * x[t[1]] + bary[2] * x[t[2]];
    const double c = normal.dot(o - q) - target;
    if (!(c < 0)) return 0;
    double denom = 0;
    for (int k = 0; k < 3; ++k) denom += bary[k] * bary[k] / m.mass[std::size_t(t[k])];
    if (!(denom > 0)) return 0;
    for (int k = 0; k < 3; ++k)
        if (bary[k] != 0) x[t[k]] += (bary[k] / m.mass[std::size_t(t[k])] * c / denom) * normal;
    return -c;
}

void respondToContacts(const ObstacleSet& obstacles, std::span<const ObstacleSet::Contact> contacts,
                       std::span<const Vec3> x, std::span<Vec3> v, std::span<const Vec3> before, double mu) {
    for (const auto& c : contacts) {
        const Vec3 vo = obstacles.velocityAt(c.obstacle, x[c.point]);
        Vec3 rel = v[c.point] - vo;
        const double vn = rel.dot(c.normal);
        double approach = std::max(0.0, -vn);
        if (!before.empty()) approach = std::max(approach, -(before[c.point] - vo).dot(c.normal));
        if (vn < 0) rel -= vn * c.normal;
        if (mu > 0) {
            const Vec3 tangential = rel - rel.dot(c.normal) * c.normal;
            const double t = tangential.norm();
            if (t > 0) rel -= std::min(1.0, mu * approach / t) * tangential;
        }
        v[c.point] = rel + vo;
    }
}

}  // namespace protoplan::plugins::dynamics_mass_spring
