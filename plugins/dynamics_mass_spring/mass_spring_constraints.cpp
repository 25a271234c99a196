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

double projectBending(const MassSpringModel& m, std::span<Vec3> x, double stiffness) {
    double worst = 0;
    if (stiffness <= 0) return 0;
    std::array<Vec3, 4> g;
    for (const auto& h : m.hinges) {
        const int id[4] = {h.a, h.b, h.c, h.d};
        double c = dihedralAngle(x[h.a], x[h.b], x[h.c], x[h.d]) - h.restAngle;
        c = std::remainder(c, 2 * M_PI);
        worst = std::max(worst, std::abs(c));
        if (c == 0) continue;
        dihedralGradient(x[h.a], x[h.b], x[h.c], x[h.d], g);
        double denom = 0;
        for (int k = 0; k < 4; ++k) denom += g[k].squaredNorm() / m.mass[id[k]];
        if (!(denom > 1e-30)) continue;
        const double s = stiffness * c / denom;
        for (int k = 0; k < 4; ++k) x[id[k]] -= (s / m.mass[id[k]]) * g[k];
    }
    return worst;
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

}  // namespace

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
    const int nt = int(mesh.triangles.size());
    o->faceNormal.resize(nt);
    o->vertexNormal.assign(mesh.vertices.size(), Vec3::Zero());
    o->edgeNormal.assign(nt, {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
    std::map<std::pair<int, int>, Vec3> edgeSum;
    for (int f = 0; f < nt; ++f) {
        const auto& t = mesh.triangles[f];
        const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
        o->faceNormal[f] = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
        for (int k = 0; k < 3; ++k) {
            const Vec3& p = mesh.vertices[t[k]];
            const Vec3 e1 = mesh.vertices[t[(k + 1) % 3]] - p, e2 = mesh.vertices[t[(k + 2) % 3]] - p;
            const double angle = (e1.norm() > 0 && e2.norm() > 0)
                                     ? std::acos(std::clamp(e1.normalized().dot(e2.normalized()), -1.0, 1.0))
                                     : 0.0;
            o->vertexNormal[t[k]] += angle * o->faceNormal[f];
            edgeSum[std::minmax<int>(t[k], t[(k + 1) % 3])] += o->faceNormal[f];
        }
    }
    for (int f = 0; f < nt; ++f) {
        const auto& t = mesh.triangles[f];
        for (int k = 0; k < 3; ++k) o->edgeNormal[f][k] = edgeSum[std::minmax<int>(t[k], t[(k + 1) % 3])];
    }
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
    obstacles_.push_back(std::move(o));
    setPose(int(obstacles_.size()) - 1, pose);
    return int(obstacles_.size()) - 1;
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
double ObstacleSet::localSigned(const Obstacle& o, const Vec3& p, Vec3& normal, Vec3& closest,
                                double maxDistance) const {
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
    {
        const Vec3 v0 = B - A, v1 = C - A, v2 = q.point - A;
        const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
        const double den = d00 * d11 - d01 * d01;
        if (den > 0) {
            const double bv = (d11 * d20 - d01 * d21) / den, bw = (d00 * d21 - d01 * d20) / den, bu = 1 - bv - bw;
            const double tol = 1e-9;
            if (bu > 1 - tol)
                feature = o.vertexNormal[t[0]];
            else if (bv > 1 - tol)
                feature = o.vertexNormal[t[1]];
            else if (bw > 1 - tol)
                feature = o.vertexNormal[t[2]];
            else if (bw < tol)
                feature = o.edgeNormal[tri][0];  // A-B
            else if (bu < tol)
                feature = o.edgeNormal[tri][1];  // B-C
            else if (bv < tol)
                feature = o.edgeNormal[tri][2];  // C-A
        }
    }
    bool inside;
    if (o.mode == Mode::Parity)
        inside = sdk::containsPoint(o.mesh, p);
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

double ObstacleSet::project(std::span<Vec3> x, std::vector<Contact>* contacts) const {
    if (obstacles_.empty() || x.empty()) return 0;
    sdk::Aabb points;
    for (const auto& p : x) points.extend(p);
    double worst = 0;
    for (int i = 0; i < int(obstacles_.size()); ++i) {
        const Obstacle& o = *obstacles_[i];
        const double reach = margin_ + (o.mode == Mode::Sheet ? sheet_ : 0.0);
        if (!o.worldBox.grown(reach).overlaps(points)) continue;
        const sdk::Aabb localBox = o.distance->bounds().grown(reach);
        for (int k = 0; k < int(x.size()); ++k) {
            const Vec3 local = o.pose.inverseTransformPoint(x[k]);
            if ((local.array() < localBox.min.array()).any() || (local.array() > localBox.max.array()).any()) continue;
            Vec3 n, c;
            const bool inBox = (local.array() >= o.distance->bounds().min.array()).all() &&
                               (local.array() <= o.distance->bounds().max.array()).all();
            const double look = inBox && o.mode != Mode::Sheet ? std::numeric_limits<double>::infinity() : reach;
            const double sd = localSigned(o, local, n, c, look);
            const double surfaceOffset = o.mode == Mode::Sheet ? sheet_ : 0.0;
            if (!std::isfinite(sd) || sd >= margin_) continue;
            worst = std::max(worst, -sd);
            const Vec3 target = c + (surfaceOffset + margin_) * n;
            x[k] = o.pose.transformPoint(target);
            if (contacts) contacts->push_back({k, i, o.pose.transformVector(n), margin_ - sd});
        }
    }
    return worst;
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
