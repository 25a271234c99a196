#include "contact_roadmap.h"

#include "plane_cache.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace protoplan::plugins::sampler_prm_contact {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Group {
    sdk::Vec3 normalSum = sdk::Vec3::Zero();  // area-weighted
    double offsetSum = 0;                     // area-weighted n_i·c_i
    double area = 0;
    std::vector<int> tris;
    sdk::Vec3 normal() const { return normalSum.normalized(); }
    double offset() const { return offsetSum / area; }
};

// Groups by the cell of their normal in a grid of the angle tolerance's size (unit normals within
// that angle are closer than it, so they fall in the same or neighbouring cells).
class NormalIndex {
public:
    explicit NormalIndex(double angle) : size_(std::max(angle, 1e-9)) {}
    void insert(const sdk::Vec3& n, int g) { cells_[key(cell(n))].push_back(g); }
    void remove(const sdk::Vec3& n, int g) {
        auto& v = cells_[key(cell(n))];
        v.erase(std::find(v.begin(), v.end(), g));
    }
    /// The groups in the 27 cells about n's (unordered).
    void near(const sdk::Vec3& n, std::vector<int>& out) const {
        out.clear();
        const Eigen::Vector3i c = cell(n);
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
                    if (it != cells_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
                }
    }

private:
    Eigen::Vector3i cell(const sdk::Vec3& n) const {
        return Eigen::Vector3i(int(std::floor(n.x() / size_)), int(std::floor(n.y() / size_)), int(std::floor(n.z() / size_)));
    }
    static std::int64_t key(const Eigen::Vector3i& c) {
        return (std::int64_t(c.x() + (1 << 20)) << 42) | (std::int64_t(c.y() + (1 << 20)) << 21) | std::int64_t(c.z() + (1 << 20));
    }
    double size_;
    std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

bool agrees(const sdk::Vec3& n, double off, const sdk::Vec3& m, double offM, double cosTol, double distTol) {
    return n.dot(m) >= cosTol && std::abs(off - offM) <= distTol;
}

std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
}

std::string fmtVec(const sdk::Vec3& p) {
    char b[96];
    std::snprintf(b, sizeof b, "(%.4g, %.4g, %.4g)", p.x(), p.y(), p.z());
    return b;
}

// Clips the line p + t u to the box: [t0, t1], false when it misses.
bool clipLine(const sdk::Vec3& p, const sdk::Vec3& u, const sdk::Aabb& box, double& t0, double& t1) {
    t0 = -kInf;
    t1 = kInf;
    for (int a = 0; a < 3; ++a) {
        if (std::abs(u[a]) < 1e-12) {
            if (p[a] < box.min[a] || p[a] > box.max[a]) return false;
            continue;
        }
        double lo = (box.min[a] - p[a]) / u[a], hi = (box.max[a] - p[a]) / u[a];
        if (lo > hi) std::swap(lo, hi);
        t0 = std::max(t0, lo);
        t1 = std::min(t1, hi);
    }
    return t0 <= t1;
}

sdk::Aabb intersect(const sdk::Aabb& a, const sdk::Aabb& b) { return {a.min.cwiseMax(b.min), a.max.cwiseMin(b.max)}; }

bool inBox(const sdk::Aabb& b, const sdk::Vec3& p) { return (p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all(); }

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string roadmapSummary(const Roadmap& m) {
    return std::to_string(m.nodes.size()) + " milestones (" + std::to_string(m.count(MilestoneKind::Corner)) + " corner, " +
           std::to_string(m.count(MilestoneKind::Edge)) + " edge, " + std::to_string(m.count(MilestoneKind::Ray)) + " ray, " +
           std::to_string(m.count(MilestoneKind::Random)) + " random, " + std::to_string(m.count(MilestoneKind::Query)) +
           " query), " + std::to_string(m.edgeCount()) + " edges";
}

// Start and goal checks shared by both plans; empty when both are usable.
std::string queryProblem(const Obstacles& obstacles, const LocalPlannerOptions& o, const sdk::Vec3& start, const sdk::Vec3& goal) {
    for (const auto& [name, p] : {std::pair{"start", start}, std::pair{"goal", goal}}) {
        const double c = obstacles.clearance(p, o.cableRadius + 1);
        if (c < o.cableRadius)
            return std::string("the ") + name + " " + fmtVec(p) + " is in collision for the cable radius " + fmt(o.cableRadius) +
                   " m (clearance " + fmt(c) + " m)";
    }
    return "";
}

}  // namespace

// ---- planes ---------------------------------------------------------------------------------

std::vector<Plane> extractPlanes(const sdk::Mesh& mesh, const PlaneOptions& o, std::vector<std::vector<std::int32_t>>* triangles) {
    const double cosTol = std::cos(o.angleTolerance);
    struct TriInfo {
        sdk::Vec3 n, c;
        double area;
    };
    std::vector<TriInfo> info(mesh.triangles.size());
    std::vector<int> order;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tr = mesh.triangles[t];
        const sdk::Vec3 &a = mesh.vertices[tr[0]], &b = mesh.vertices[tr[1]], &c = mesh.vertices[tr[2]];
        const sdk::Vec3 cr = (b - a).cross(c - a);
        const double area = 0.5 * cr.norm();
        info[t] = {area > 0 ? sdk::Vec3(cr / (2 * area)) : sdk::Vec3::Zero(), (a + b + c) / 3, area};
        if (area > 1e-16) order.push_back(int(t));
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return info[a].area > info[b].area; });
    // First fit as stated above, with the groups indexed by their normal: two normals within the
    // angle tolerance lie in neighbouring cells of a grid of that size, so only the groups in the
    // 27 cells about a normal can agree with it. The earliest group that agrees wins, as a scan
    // of every group in order would find (the same planes, bit for bit), in O(n) instead of O(n^2).
    std::vector<Group> groups;
    NormalIndex index(o.angleTolerance);
    std::vector<int> candidates;
    for (int t : order) {
        const auto& ti = info[t];
        int found = -1;
        index.near(ti.n, candidates);
        for (int g : candidates) {
            if (found >= 0 && g > found) continue;
            const sdk::Vec3 n = groups[g].normal();
            if (agrees(n, groups[g].offset(), ti.n, n.dot(ti.c), cosTol, o.distanceTolerance)) found = g;
        }
        if (found < 0) {
            found = int(groups.size());
            groups.emplace_back();
        } else {
            index.remove(groups[found].normal(), found);
        }
        Group& g = groups[found];
        g.normalSum += ti.area * ti.n;
        g.offsetSum += ti.area * ti.n.dot(ti.c);
        g.area += ti.area;
        g.tris.push_back(t);
        index.insert(g.normal(), found);
    }
    // Merge groups that agree with each other (their means may have drifted together): always the
    // first agreeing pair (i, j), i < j, in group order, j merged into i, until none agree. Pairs
    // before i agree with nothing; a merge changes only i, so the next first pair is (h, i) for the
    // first h < i that now agrees with i, else (i, j) for the first j > i.
    std::vector<char> alive(groups.size(), 1);
    auto centroid = [&](const Group& g) {
        sdk::Vec3 c = sdk::Vec3::Zero();
        for (int t : g.tris) c += info[t].area * info[t].c;
        return sdk::Vec3(c / g.area);
    };
    auto pairAgrees = [&](int i, int j) {
        const sdk::Vec3 ni = groups[i].normal(), nj = groups[j].normal();
        // Offsets compared in i's frame: j's offset re-measured along ni at j's centroid.
        return ni.dot(nj) >= cosTol && std::abs(ni.dot(centroid(groups[j])) - groups[i].offset()) <= o.distanceTolerance;
    };
    auto firstPartner = [&](int i, bool before) {
        index.near(groups[i].normal(), candidates);
        std::sort(candidates.begin(), candidates.end());
        for (int g : candidates) {
            if (g == i || !alive[g] || (before ? g > i : g < i)) continue;
            if (before ? pairAgrees(g, i) : pairAgrees(i, g)) return g;
        }
        return -1;
    };
    for (int i = 0; i < int(groups.size());) {
        if (!alive[i]) {
            ++i;
            continue;
        }
        const int j = firstPartner(i, false);
        if (j < 0) {
            ++i;
            continue;
        }
        index.remove(groups[i].normal(), i);
        index.remove(groups[j].normal(), j);
        groups[i].normalSum += groups[j].normalSum;
        groups[i].offsetSum += groups[j].offsetSum;
        groups[i].area += groups[j].area;
        groups[i].tris.insert(groups[i].tris.end(), groups[j].tris.begin(), groups[j].tris.end());
        alive[j] = 0;
        index.insert(groups[i].normal(), i);
        // The first pair is now (h, i) for the first h < i agreeing with i: merge and go on from h.
        for (int h = firstPartner(i, true); h >= 0; h = firstPartner(i, true)) {
            index.remove(groups[h].normal(), h);
            index.remove(groups[i].normal(), i);
            groups[h].normalSum += groups[i].normalSum;
            groups[h].offsetSum += groups[i].offsetSum;
            groups[h].area += groups[i].area;
            groups[h].tris.insert(groups[h].tris.end(), groups[i].tris.begin(), groups[i].tris.end());
            alive[i] = 0;
            index.insert(groups[h].normal(), h);
            i = h;
        }
    }
    {
        std::vector<Group> kept;
        for (std::size_t g = 0; g < groups.size(); ++g)
            if (alive[g]) kept.push_back(std::move(groups[g]));
        groups = std::move(kept);
    }
    double largest = 0;
    for (const auto& g : groups) largest = std::max(largest, g.area);
    const double minArea = o.minArea > 0 ? o.minArea : 1e-3 * largest;
    std::vector<Plane> planes;
    std::vector<std::vector<std::int32_t>> planeTris;
    for (const auto& g : groups) {
        if (g.area < minArea) continue;
        Plane p;
        p.normal = g.normal();
        p.offset = g.offset();
        p.area = g.area;
        std::vector<int> tris = g.tris;
        std::sort(tris.begin(), tris.end());
        planeTris.emplace_back(tris.begin(), tris.end());
        for (int t : tris) {
            const auto& tr = mesh.triangles[t];
            const auto base = std::int32_t(p.patch.vertices.size());
            for (int k = 0; k < 3; ++k) {
                p.patch.vertices.push_back(mesh.vertices[tr[k]]);
                p.bounds.extend(mesh.vertices[tr[k]]);
            }
            p.patch.triangles.push_back({base, base + 1, base + 2});
        }
        planes.push_back(std::move(p));
    }
    std::vector<std::size_t> rank(planes.size());
    std::iota(rank.begin(), rank.end(), 0);
    std::stable_sort(rank.begin(), rank.end(), [&](std::size_t i, std::size_t j) {
        const Plane &a = planes[i], &b = planes[j];
        if (a.area != b.area) return a.area > b.area;
        for (int k = 0; k < 3; ++k)
            if (a.normal[k] != b.normal[k]) return a.normal[k] < b.normal[k];
        return a.offset < b.offset;
    });
    std::vector<Plane> sorted;
    sorted.reserve(planes.size());
    if (triangles) triangles->clear();
    for (std::size_t i : rank) {
        sorted.push_back(std::move(planes[i]));
        if (triangles) triangles->push_back(std::move(planeTris[i]));
    }
    return sorted;
}

PlaneSet::PlaneSet(std::vector<Plane> planes) : planes_(std::move(planes)) {
    for (const auto& p : planes_) query_.push_back(std::make_unique<sdk::MeshDistance>(p.patch));
}

double PlaneSet::patchDistance(int i, const sdk::Vec3& p) const { return query_[i]->closest(p).distance; }

// ---- obstacles ----------------------------------------------------------------------------

void Obstacles::add(const sdk::Mesh& worldMesh, bool closed) {
    if (worldMesh.empty()) return;
    meshes_.push_back(worldMesh);
    closed_.push_back(closed);
    boxes_.push_back(sdk::bounds(worldMesh));
    query_.push_back(std::make_unique<sdk::MeshDistance>(worldMesh));
    sdk::append(combined_, worldMesh);
}

double Obstacles::clearance(const sdk::Vec3& p, double limit) const {
    double best = limit;
    bool any = false;
    for (std::size_t k = 0; k < meshes_.size(); ++k) {
        const auto c = query_[k]->closest(p, best);
        if (c.triangle >= 0 && c.distance < best) {
            best = c.distance;
            any = true;
        }
    }
    for (std::size_t k = 0; k < meshes_.size(); ++k)
        if (closed_[k] && inBox(boxes_[k], p) && sdk::containsPoint(meshes_[k], p)) return 0;
    return any ? best : kInf;
}

sdk::Aabb Obstacles::bounds() const {
    sdk::Aabb b;
    for (const auto& x : boxes_) b.extend(x);
    return b;
}

// ---- candidates ---------------------------------------------------------------------------

std::vector<Candidate> cornerCandidates(const PlaneSet& set, double offset, double tolerance) {
    const auto& P = set.planes();
    const int n = int(P.size());
    std::vector<char> nearPair(std::size_t(n) * n, 0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) nearPair[i * n + j] = P[i].bounds.grown(tolerance).overlaps(P[j].bounds.grown(tolerance));
    std::vector<Candidate> out;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            if (!nearPair[i * n + j]) continue;
            for (int k = j + 1; k < n; ++k) {
                if (!nearPair[i * n + k] || !nearPair[j * n + k]) continue;
                sdk::Mat3 A;
                A.row(0) = P[i].normal.transpose();
                A.row(1) = P[j].normal.transpose();
                A.row(2) = P[k].normal.transpose();
                if (std::abs(A.determinant()) < 1e-3) continue;  // (nearly) dependent normals
                const sdk::Vec3 p = A.fullPivLu().solve(sdk::Vec3(P[i].offset, P[j].offset, P[k].offset));
                if (set.patchDistance(i, p) > tolerance || set.patchDistance(j, p) > tolerance || set.patchDistance(k, p) > tolerance)
                    continue;
                const sdk::Vec3 s = P[i].normal + P[j].normal + P[k].normal;
                if (s.norm() < 1e-9) continue;
                out.push_back({p + offset * s.normalized(), MilestoneKind::Corner});
            }
        }
    return out;
}

std::vector<Candidate> edgeCandidates(const PlaneSet& set, double offset, double spacing, double tolerance) {
    const auto& P = set.planes();
    const int n = int(P.size());
    std::vector<Candidate> out;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const sdk::Vec3 cr = P[i].normal.cross(P[j].normal);
            if (cr.norm() < 1e-3) continue;  // (nearly) parallel
            const sdk::Aabb box = intersect(P[i].bounds.grown(tolerance), P[j].bounds.grown(tolerance));
            if (box.empty()) continue;
            const sdk::Vec3 u = cr.normalized();
            sdk::Mat3 A;
            A.row(0) = P[i].normal.transpose();
            A.row(1) = P[j].normal.transpose();
            A.row(2) = u.transpose();
            const sdk::Vec3 p0 = A.fullPivLu().solve(sdk::Vec3(P[i].offset, P[j].offset, 0));
            double t0, t1;
            if (!clipLine(p0, u, box, t0, t1)) continue;
            const sdk::Vec3 s = (P[i].normal + P[j].normal).normalized();
            const int count = std::max(1, int(std::ceil((t1 - t0) / spacing)));
            for (int c = 0; c < count; ++c) {
                const sdk::Vec3 p = p0 + u * (t0 + (c + 0.5) * (t1 - t0) / count);
                if (set.patchDistance(i, p) > tolerance || set.patchDistance(j, p) > tolerance) continue;
                out.push_back({p + offset * s, MilestoneKind::Edge});
            }
        }
    return out;
}

bool shootRay(const PlaneSet& set, const sdk::Vec3& origin, const sdk::Vec3& dir, double offset, double tolerance, sdk::Vec3& out) {
    double best = kInf;
    for (int i = 0; i < int(set.size()); ++i) {
        const auto& pl = set.planes()[i];
        const double denom = pl.normal.dot(dir);
        if (std::abs(denom) < 1e-12) continue;
        const double t = (pl.offset - pl.normal.dot(origin)) / denom;
        if (t <= 1e-9 || t >= best) continue;
        const sdk::Vec3 hit = origin + t * dir;
        if (set.patchDistance(i, hit) > tolerance) continue;
        best = t;
        out = hit - offset * (denom > 0 ? 1.0 : -1.0) * pl.normal;
    }
    return best < kInf;
}

std::vector<sdk::Vec3> latticeDirections() {
    std::vector<sdk::Vec3> d;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x || y || z) d.push_back(sdk::Vec3(x, y, z).normalized());
    return d;
}

// ---- roadmap ------------------------------------------------------------------------------

int Roadmap::count(MilestoneKind k) const { return int(std::count(kinds.begin(), kinds.end(), k)); }

bool LocalPlanner::milestoneFree(const sdk::Vec3& p) const {
    if (!inBox(o_.bounds, p)) return false;
    return obstacles_.clearance(p, o_.clearance + 1) >= o_.clearance;
}

bool LocalPlanner::segmentFree(const sdk::Vec3& a, const sdk::Vec3& b) const {
    const double len = (b - a).norm();
    const double r = o_.cableRadius;
    double t = 0;
    while (true) {
        const sdk::Vec3 p = len > 0 ? sdk::Vec3(a + (b - a) * (t / len)) : a;
        const double c = obstacles_.clearance(p, r + len + 1);
        if (c < r) return false;
        if (t >= len) return true;
        // The ball of radius c - r about p holds no surface and p is outside every obstacle,
        // so the sphere is free that far along.
        t = std::min(len, t + std::max(o_.resolution, c - r));
    }
}

int LocalPlanner::add(Roadmap& map, const sdk::Vec3& p, MilestoneKind kind) const {
    const int self = map.addNode(p);
    map.kinds.push_back(kind);
    for (int i = 0; i < self; ++i) {
        const double d = (map.nodes[i] - p).norm();
        if (d > o_.radius) continue;
        if (!segmentFree(map.nodes[i], p)) continue;
        map.addEdge(self, i);
    }
    return self;
}

bool LocalPlanner::near(const Roadmap& map, const sdk::Vec3& p, double distance) {
    for (const auto& n : map.nodes)
        if ((n - p).squaredNorm() <= distance * distance) return true;
    return false;
}

bool joined(const Roadmap& map, int a, int b) {
    std::vector<char> seen(map.nodes.size(), 0);
    std::vector<int> stack{a};
    seen[a] = 1;
    while (!stack.empty()) {
        const int u = stack.back();
        stack.pop_back();
        if (u == b) return true;
        for (const auto& [v, len] : map.edges[u])
            if (!seen[v]) {
                seen[v] = 1;
                stack.push_back(v);
            }
    }
    return false;
}

// ---- whole plans --------------------------------------------------------------------------

namespace {

// Dijkstra and the report shared by both plans.
void finish(PlanReport& r, int s, int g, const std::string& what, std::chrono::steady_clock::time_point t0) {
    const auto ids = shortestPath(r.roadmap, s, g);
    r.seconds = seconds(t0);
    if (ids.empty()) {
        r.status = PlanStatus::NotFound;
        r.message = what + ": start and goal are not joined in a roadmap of " + roadmapSummary(r.roadmap) + "; " + fmt(r.seconds) + " s";
        return;
    }
    for (std::size_t k = 1; k < ids.size(); ++k) r.path.push_back(r.roadmap.nodes[ids[k]]);
    if (r.path.empty()) r.path.push_back(r.roadmap.nodes[g]);
    r.status = PlanStatus::Found;
    r.message = what + ": roadmap of " + roadmapSummary(r.roadmap) + ", path of " + std::to_string(r.path.size()) + " milestones, " +
                fmt(r.seconds) + " s";
}

// Every parameter that can join start and goal, with its value now and which way to turn it.
std::string notFoundHint(const ContactOptions& o, const PlanReport& r) {
    const double deg = 180 / M_PI;
    return "parameters that can fix it: radius (" + fmt(o.local.radius) + " m) larger joins farther milestones; " +
           "edge_spacing (" + fmt(o.edgeSpacing) + " m) smaller puts more milestones along edges; ray_rounds (" +
           std::to_string(o.rayRounds) + ") and ray_count (" + std::to_string(o.rayCount) + ") larger shoot more rays; " +
           "angle_tolerance (" + fmt(o.planes.angleTolerance * deg) + " deg) and distance_tolerance (" + fmt(o.planes.distanceTolerance) +
           " m) larger merge a finely tessellated wall into fewer, larger planes (" + std::to_string(r.planes) + " found); " +
           "min_plane_area (" + (o.planes.minArea > 0 ? fmt(o.planes.minArea) + " m^2" : std::string("1/1000 of the largest plane")) +
           ") smaller keeps small faces; patch_tolerance (" + fmt(o.patchTolerance) + " m) larger keeps corners and edges at seams; " +
           "offset (" + fmt(o.offset) + " m) and clearance (" + fmt(o.local.clearance) + " m) smaller let milestones into narrow places";
}

}  // namespace

PlanReport planContact(const Obstacles& obstacles, const sdk::Vec3& start, const sdk::Vec3& goal, const ContactOptions& o,
                       sdk::Rng& rng, const sdk::Termination& termination) {
    const auto t0 = std::chrono::steady_clock::now();
    PlanReport r;
    if (auto problem = queryProblem(obstacles, o.local, start, goal); !problem.empty()) {
        r.message = problem;
        return r;
    }
    const LocalPlanner lp(obstacles, o.local);
    const PlaneSet planes(cachedPlanes(obstacles.combined(), o.planes, &r.planesCached));
    r.planes = int(planes.size());
    const double tPlanes = seconds(t0);
    r.planeSeconds = tPlanes;
    const std::string what = "contact-space roadmap, " + std::to_string(r.planes) + " planes";
    if (r.planes > kMaxPlanes) {
        // Corners and edges look at every pair of planes (and triples of near ones): a curved,
        // finely tessellated surface clustered with tight tolerances would take hours.
        r.seconds = seconds(t0);
        r.message = what + " in " + fmt(tPlanes) + " s" + (r.planesCached ? " (from the cache)" : "") + ": more than " +
                    std::to_string(kMaxPlanes) + ", too many for corner and edge candidates (pairs and triples of planes); " +
                    notFoundHint(o, r);
        return r;
    }
    auto interrupted = [&] {
        r.status = PlanStatus::Interrupted;
        r.seconds = seconds(t0);
        r.message = what + ": interrupted after " + roadmapSummary(r.roadmap) + ", " + fmt(r.seconds) + " s";
        return r;
    };
    std::vector<Candidate> cands = cornerCandidates(planes, o.offset, o.patchTolerance);
    const auto edges = edgeCandidates(planes, o.offset, o.edgeSpacing, o.patchTolerance);
    cands.insert(cands.end(), edges.begin(), edges.end());
    const double dedupe = 1e-3 * o.local.resolution;
    Roadmap& map = r.roadmap;
    for (const auto& c : cands) {
        if (termination.shouldStop()) return interrupted();
        if (!lp.milestoneFree(c.point) || LocalPlanner::near(map, c.point, dedupe)) continue;
        lp.add(map, c.point, c.kind);
    }
    const int s = lp.add(map, start, MilestoneKind::Query);
    const int g = lp.add(map, goal, MilestoneKind::Query);
    const double tBuild = seconds(t0);
    // Ray shooting from the milestones (start and goal included), then from the new ones.
    const auto lattice = latticeDirections();
    std::vector<int> sources(map.nodes.size());
    std::iota(sources.begin(), sources.end(), 0);
    for (int round = 0; round < o.rayRounds && !joined(map, s, g) && !sources.empty(); ++round) {
        r.rayRoundsUsed = round + 1;
        std::vector<int> added;
        for (int src : sources) {
            std::vector<sdk::Vec3> dirs = lattice;
            for (int k = 0; k < o.rayCount; ++k) {
                sdk::Vec3 d(rng.normal(), rng.normal(), rng.normal());
                if (d.norm() < 1e-12) continue;
                dirs.push_back(d.normalized());
            }
            for (const auto& d : dirs) {
                if (termination.shouldStop()) return interrupted();
                sdk::Vec3 hit;
                if (!shootRay(planes, map.nodes[src], d, o.offset, o.patchTolerance, hit)) continue;
                if (!lp.milestoneFree(hit) || LocalPlanner::near(map, hit, o.mergeDistance)) continue;
                added.push_back(lp.add(map, hit, MilestoneKind::Ray));
            }
        }
        sources = added;
    }
    finish(r, s, g, what, t0);
    if (r.status == PlanStatus::NotFound)
        r.message += " (after " + std::to_string(r.rayRoundsUsed) + " of " + std::to_string(o.rayRounds) + " rounds of ray shooting); " +
                     notFoundHint(o, r);
    r.message += " (planes " + fmt(tPlanes) + " s" + (r.planesCached ? " from the cache" : "") + ", corners and edges " +
                 fmt(tBuild - tPlanes) + " s, rays and search " +
                 fmt(r.seconds - tBuild) + " s)";
    return r;
}

PlanReport planRandom(const Obstacles& obstacles, const sdk::Vec3& start, const sdk::Vec3& goal, const RandomOptions& o,
                      sdk::Rng& rng, const sdk::Termination& termination) {
    const auto t0 = std::chrono::steady_clock::now();
    PlanReport r;
    if (auto problem = queryProblem(obstacles, o.local, start, goal); !problem.empty()) {
        r.message = problem;
        return r;
    }
    const LocalPlanner lp(obstacles, o.local);
    const std::string what = "random roadmap, " + std::to_string(o.samples) + " samples";
    for (int i = 0; i < o.samples; ++i) {
        if (termination.shouldStop()) {
            r.status = PlanStatus::Interrupted;
            r.seconds = seconds(t0);
            r.message = what + ": interrupted after " + roadmapSummary(r.roadmap) + ", " + fmt(r.seconds) + " s";
            return r;
        }
        const sdk::Vec3 p = rng.uniformIn(o.local.bounds);
        if (lp.milestoneFree(p)) lp.add(r.roadmap, p, MilestoneKind::Random);
    }
    const int s = lp.add(r.roadmap, start, MilestoneKind::Query);
    const int g = lp.add(r.roadmap, goal, MilestoneKind::Query);
    finish(r, s, g, what, t0);
    if (r.status == PlanStatus::NotFound) r.message += " (try more samples or a larger radius)";
    return r;
}

}  // namespace protoplan::plugins::sampler_prm_contact
