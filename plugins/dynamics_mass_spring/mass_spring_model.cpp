#include "mass_spring_model.h"

#include "protoplan/util/mesh_query.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace protoplan::plugins::dynamics_mass_spring {

namespace {

std::string str(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

void checkOptions(const ModelOptions& o) {
    auto positive = [](double v, const char* what) {
        if (!(v > 0) || !std::isfinite(v))
            throw std::invalid_argument(std::string(what) + " must be positive and finite, got " + str(v));
    };
    auto nonNegative = [](double v, const char* what) {
        if (!(v >= 0) || !std::isfinite(v))
            throw std::invalid_argument(std::string(what) + " must be >= 0 and finite, got " + str(v));
    };
    positive(o.totalMass, "total_mass");
    positive(o.stiffness, "stiffness");
    nonNegative(o.bendingStiffness, "bending_stiffness");
    nonNegative(o.damping, "damping");
    nonNegative(o.stressLimit, "stress_limit");
    if (o.layout == ModelLayout::Lattice) {
        positive(o.spacing, "spacing");
        if (o.neighbourhood != 6 && o.neighbourhood != 18 && o.neighbourhood != 26)
            throw std::invalid_argument("neighbourhood must be 6, 18 or 26, got " + std::to_string(o.neighbourhood));
        if (o.attachCount < 1 || o.attachCount > 8)
            throw std::invalid_argument("attach_count must be in 1..8, got " + std::to_string(o.attachCount));
    }
}

using EdgeKey = std::pair<int, int>;

struct SurfaceTopology {
    // Undirected edge -> (triangle with a->b, triangle with b->a) for the key's (min, max) order.
    std::map<EdgeKey, std::array<int, 2>> edges;
};

SurfaceTopology checkManifold(const sdk::Mesh& mesh) {
    SurfaceTopology t;
    const int nv = int(mesh.vertices.size());
    for (int f = 0; f < int(mesh.triangles.size()); ++f) {
        const auto& tri = mesh.triangles[f];
        for (int k = 0; k < 3; ++k) {
            const int a = tri[k], b = tri[(k + 1) % 3];
            if (a < 0 || a >= nv || b < 0 || b >= nv)
                throw std::invalid_argument("triangle " + std::to_string(f) + " has a vertex index out of range");
            if (a == b) throw std::invalid_argument("triangle " + std::to_string(f) + " is degenerate (repeated vertex)");
            const EdgeKey key = std::minmax(a, b);
            auto [it, fresh] = t.edges.try_emplace(key, std::array<int, 2>{-1, -1});
            (void)fresh;
            int& slot = it->second[a < b ? 0 : 1];
            if (slot >= 0)
                throw std::invalid_argument("the mesh is not a closed, consistently oriented 2-manifold: edge " +
                                            std::to_string(a) + "-" + std::to_string(b) +
                                            " is used twice in the same direction (triangles " +
                                            std::to_string(slot) + " and " + std::to_string(f) + ")");
            slot = f;
        }
    }
    for (const auto& [key, tris] : t.edges)
        if (tris[0] < 0 || tris[1] < 0)
            throw std::invalid_argument("the mesh is not a closed 2-manifold: edge " + std::to_string(key.first) + "-" +
                                        std::to_string(key.second) +
                                        " has a triangle on one side only (an open boundary, a T-junction, or "
                                        "unwelded vertices: weld the mesh first)");
    return t;
}

int opposite(const std::array<std::int32_t, 3>& tri, int a, int b) {
    for (int v : tri)
        if (v != a && v != b) return v;
    return -1;
}

// The surface part shared by both layouts: points, edge and bending springs, hinges.
void buildSurface(const sdk::Mesh& mesh, const ModelOptions& o, MassSpringModel& m, std::vector<double>& area) {
    if (mesh.triangles.empty()) throw std::invalid_argument("the mesh has no triangles");
    const SurfaceTopology topo = checkManifold(mesh);
    const int nv = int(mesh.vertices.size());
    m.rest = mesh.vertices;
    m.surfaceCount = nv;
    area.assign(nv, 0.0);
    for (const auto& tri : mesh.triangles) {
        m.triangles.push_back({tri[0], tri[1], tri[2]});
        const double a = 0.5 * (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                                   .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]])
                                   .norm();
        for (int v : tri) area[v] += a / 3;
    }
    for (int v = 0; v < nv; ++v)
        if (area[v] <= 0)
            throw std::invalid_argument("vertex " + std::to_string(v) +
                                        " is in no triangle of positive area (remove unused vertices)");
    m.restVolume = enclosedVolume(m, m.rest);
    if (!(m.restVolume > 0))
        throw std::invalid_argument("the mesh encloses no positive volume (" + str(m.restVolume) +
                                    " m^3): its triangles must be counter-clockwise seen from outside");

    std::set<EdgeKey> joined;
    for (const auto& [key, tris] : topo.edges) {
        Spring s;
        s.a = key.first;
        s.b = key.second;
        s.rest = (m.rest[s.a] - m.rest[s.b]).norm();
        if (!(s.rest > 0))
            throw std::invalid_argument("edge " + std::to_string(s.a) + "-" + std::to_string(s.b) +
                                        " has zero length (coincident vertices)");
        s.stiffness = o.stiffness;
        s.damping = o.damping;
        s.stressLimit = o.stressLimit;
        s.kind = SpringKind::Edge;
        m.springs.push_back(s);
        joined.insert(key);
    }
    for (const auto& [key, tris] : topo.edges) {
        // tris[0] runs key.first -> key.second: (a, b, c); tris[1] runs b -> a: (b, a, d).
        Hinge h;
        h.a = key.first;
        h.b = key.second;
        h.c = opposite(mesh.triangles[tris[0]], h.a, h.b);
        h.d = opposite(mesh.triangles[tris[1]], h.a, h.b);
        h.restAngle = dihedralAngle(m.rest[h.a], m.rest[h.b], m.rest[h.c], m.rest[h.d]);
        m.hinges.push_back(h);
        if (o.bendingStiffness <= 0 || h.c == h.d) continue;
        const EdgeKey cd = std::minmax(h.c, h.d);
        if (!joined.insert(cd).second) continue;  // already a spring (a tetrahedron's edges)
        Spring s;
        s.a = cd.first;
        s.b = cd.second;
        s.rest = (m.rest[s.a] - m.rest[s.b]).norm();
        if (!(s.rest > 0)) continue;
        s.stiffness = o.bendingStiffness;
        s.damping = o.damping;
        s.stressLimit = o.stressLimit;
        s.kind = SpringKind::Bending;
        m.springs.push_back(s);
    }
}

void addLattice(const sdk::Mesh& mesh, const ModelOptions& o, MassSpringModel& m) {
    const double s = o.spacing;
    const sdk::Aabb box = sdk::bounds(mesh);
    const Vec3 ext = box.extents();
    std::array<int, 3> n{};
    for (int k = 0; k < 3; ++k) n[k] = int(std::floor(ext[k] / s)) + 1;
    const double cells = double(n[0]) * n[1] * n[2];
    if (cells > 2e6)
        throw std::invalid_argument("spacing " + str(s) + " m makes a lattice of " + str(cells) +
                                    " cells over the mesh's bounds (at most 2e6): use a larger spacing");
    const Vec3 origin = box.center() - 0.5 * s * Vec3(n[0] - 1, n[1] - 1, n[2] - 1);
    const sdk::MeshDistance dist(mesh);
    // Lattice points closer to the surface than a quarter cell would make near-degenerate
    // attachment springs; they are left out.
    const double margin = 0.25 * s;
    std::vector<int> node(std::size_t(cells), -1);
    auto cell = [&](int i, int j, int k) { return (std::size_t(k) * n[1] + j) * n[0] + i; };
    const int first = int(m.rest.size());
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                const Vec3 p = origin + s * Vec3(i, j, k);
                if (dist.closest(p, margin).distance < margin) continue;
                if (!sdk::containsPoint(mesh, p)) continue;
                node[cell(i, j, k)] = int(m.rest.size());
                m.rest.push_back(p);
            }
    if (int(m.rest.size()) == first)
        throw std::invalid_argument("spacing " + str(s) +
                                    " m leaves no lattice point inside the surface (at least a quarter cell "
                                    "from it): use a smaller spacing");

    // Neighbour offsets, one of each +/- pair.
    std::vector<std::array<int, 3>> offsets;
    for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
                const int nonzero = (di != 0) + (dj != 0) + (dk != 0);
                if (nonzero == 0) continue;
                if (nonzero == 2 && o.neighbourhood < 18) continue;
                if (nonzero == 3 && o.neighbourhood < 26) continue;
                // keep the lexicographically positive half
                const std::array<int, 3> d{dk, dj, di};
                if (d < std::array<int, 3>{0, 0, 0}) continue;
                offsets.push_back({di, dj, dk});
            }
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                const int a = node[cell(i, j, k)];
                if (a < 0) continue;
                for (const auto& d : offsets) {
                    const int ii = i + d[0], jj = j + d[1], kk = k + d[2];
                    if (ii < 0 || jj < 0 || kk < 0 || ii >= n[0] || jj >= n[1] || kk >= n[2]) continue;
                    const int b = node[cell(ii, jj, kk)];
                    if (b < 0) continue;
                    Spring sp;
                    sp.a = a;
                    sp.b = b;
                    sp.rest = (m.rest[a] - m.rest[b]).norm();
                    sp.stiffness = o.stiffness;
                    sp.damping = o.damping;
                    sp.stressLimit = o.stressLimit;
                    sp.kind = SpringKind::Lattice;
                    m.springs.push_back(sp);
                }
            }

    // Every surface vertex to its attachCount nearest lattice points: search cubes of growing
    // radius r (cells) around its cell; a point outside the cube is at least (r + 0.5) s away.
    const int wanted = std::min<int>(o.attachCount, int(m.rest.size()) - first);
    const int maxR = std::max({n[0], n[1], n[2]});
    for (int v = 0; v < m.surfaceCount; ++v) {
        const Vec3 g = (m.rest[v] - origin) / s;
        const std::array<int, 3> c0{int(std::lround(g.x())), int(std::lround(g.y())), int(std::lround(g.z()))};
        std::vector<std::pair<double, int>> found;
        for (int r = 0; r <= maxR + 1; ++r) {
            found.clear();
            for (int k = c0[2] - r; k <= c0[2] + r; ++k)
                for (int j = c0[1] - r; j <= c0[1] + r; ++j)
                    for (int i = c0[0] - r; i <= c0[0] + r; ++i) {
                        if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) continue;
                        const int b = node[cell(i, j, k)];
                        if (b >= 0) found.emplace_back((m.rest[b] - m.rest[v]).norm(), b);
                    }
            if (int(found.size()) < wanted) continue;
            std::partial_sort(found.begin(), found.begin() + wanted, found.end());
            if (found[wanted - 1].first <= (r + 0.5) * s || r > maxR) break;
        }
        for (int q = 0; q < wanted && q < int(found.size()); ++q) {
            Spring sp;
            sp.a = v;
            sp.b = found[q].second;
            sp.rest = found[q].first;
            sp.stiffness = o.stiffness;
            sp.damping = o.damping;
            sp.stressLimit = o.stressLimit;
            sp.kind = SpringKind::Attachment;
            m.springs.push_back(sp);
        }
    }
}

}  // namespace

const char* springKindName(SpringKind k) {
    switch (k) {
        case SpringKind::Edge: return "edge";
        case SpringKind::Bending: return "bending";
        case SpringKind::Lattice: return "lattice";
        case SpringKind::Attachment: return "attachment";
    }
    return "?";
}

double MassSpringModel::totalMass() const {
    double t = 0;
    for (double v : mass) t += v;
    return t;
}

std::size_t MassSpringModel::countSprings(SpringKind k) const {
    return std::size_t(std::count_if(springs.begin(), springs.end(), [k](const Spring& s) { return s.kind == k; }));
}

MassSpringModel buildModel(const sdk::Mesh& mesh, const ModelOptions& o) {
    checkOptions(o);
    MassSpringModel m;
    std::vector<double> area;
    buildSurface(mesh, o, m, area);
    if (o.layout == ModelLayout::Lattice) {
        addLattice(mesh, o, m);
        m.spacing = o.spacing;
    }
    const int n = int(m.rest.size());
    std::vector<double> share(n, 1.0);
    if (o.masses == MassDistribution::Voronoi) {
        if (o.layout == ModelLayout::Surface) {
            for (int v = 0; v < n; ++v) share[v] = area[v];
        } else {
            const double s = o.spacing;
            for (int v = 0; v < m.surfaceCount; ++v) share[v] = area[v] * 0.5 * s;
            for (int v = m.surfaceCount; v < n; ++v) share[v] = s * s * s;
        }
    }
    double total = 0;
    for (double w : share) total += w;
    m.mass.resize(n);
    for (int v = 0; v < n; ++v) m.mass[v] = o.totalMass * share[v] / total;
    return m;
}

double dihedralAngle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const Vec3 e = b - a;
    const Vec3 n1 = e.cross(c - a);  // outward normal of (a, b, c)
    const Vec3 n2 = (d - a).cross(e);  // outward normal of (b, a, d): (a - b) x (d - b)
    const double en = e.norm();
    if (en <= 0) return 0;
    const double sinPart = n1.cross(n2).dot(e) / en;
    const double cosPart = n1.dot(n2);
    return std::atan2(sinPart, cosPart);
}

double springLength(const Spring& s, std::span<const Vec3> x) { return (x[s.b] - x[s.a]).norm(); }

double springStress(const Spring& s, std::span<const Vec3> x) {
    return std::abs(springLength(s, x) - s.rest) / s.rest;
}

double maxStressRatio(const MassSpringModel& m, std::span<const Vec3> x) {
    double r = 0;
    for (const auto& s : m.springs)
        if (s.stressLimit > 0) r = std::max(r, springStress(s, x) / s.stressLimit);
    return r;
}

double elasticEnergy(const MassSpringModel& m, std::span<const Vec3> x) {
    double e = 0;
    for (const auto& s : m.springs) {
        const double dl = springLength(s, x) - s.rest;
        e += 0.5 * s.stiffness * dl * dl;
    }
    return e;
}

double kineticEnergy(const MassSpringModel& m, std::span<const Vec3> v) {
    double e = 0;
    for (std::size_t i = 0; i < m.mass.size(); ++i) e += 0.5 * m.mass[i] * v[i].squaredNorm();
    return e;
}

double enclosedVolume(const MassSpringModel& m, std::span<const Vec3> x) {
    // About a point of the surface rather than the origin: the same for a closed surface,
    // without cancellation far from the origin.
    if (m.triangles.empty()) return 0;
    const Vec3 o = x[m.triangles[0][0]];
    double v = 0;
    for (const auto& t : m.triangles) v += (x[t[0]] - o).dot((x[t[1]] - o).cross(x[t[2]] - o));
    return v / 6;
}

Vec3 centroid(const MassSpringModel& m, std::span<const Vec3> x) {
    Vec3 c = Vec3::Zero();
    double total = 0;
    for (std::size_t i = 0; i < m.mass.size(); ++i) {
        c += m.mass[i] * x[i];
        total += m.mass[i];
    }
    return total > 0 ? Vec3(c / total) : c;
}

}  // namespace protoplan::plugins::dynamics_mass_spring
