// ISO metric threads (ISO 68-1's basic profile): a threaded rod and a nut with the matching
// internal thread, right-handed, along +z from z = 0 to the length. The helical surface is
// built exactly on the profile: its vertices sit at the profile's four corners per pitch on
// each of `segments` meridians, at z = s + P theta / 2 pi; each meridian is clipped to the rod's
// ends and neighbouring meridians are joined in order of s (a zipper), so no corner is cut.

#include "thread.h"

#include <algorithm>
#include <cmath>

namespace protoplan::plugins::importer_procedural {
namespace {

// The basic profile: radius at helical coordinate s (any real), for major diameter d and pitch P.
// External thread: crest at d/2 (width P/8), root at d1/2 = d/2 - 5H/8 (width P/4), flanks of
// 60 degrees between. The knots are the profile's corners within one pitch.
struct Profile {
    double P, crest, root;  // radii
    std::array<double, 4> knots;  // s of the corners in [0, P): crest start, crest end, root start, root end
    std::array<double, 4> radius;
    double at(double s) const {
        const double u = s - P * std::floor(s / P);
        for (int k = 0; k < 4; ++k) {
            const double a = knots[std::size_t(k)], b = k == 3 ? P : knots[std::size_t(k) + 1];
            const double ra = radius[std::size_t(k)], rb = k == 3 ? radius[0] : radius[std::size_t(k) + 1];
            if (u >= a && u <= b) return b > a ? ra + (rb - ra) * (u - a) / (b - a) : ra;
        }
        return radius[0];
    }
};

Profile external(double d, double P, double offset) {
    const double H = std::sqrt(3.0) / 2 * P, depth = 5.0 / 8.0 * H, flank = depth * std::tan(M_PI / 6);
    Profile p{P, d / 2 + offset, d / 2 - depth + offset, {0, P / 8, P / 8 + flank, P / 8 + flank + P / 4}, {}};
    p.radius = {p.crest, p.crest, p.root, p.root};
    return p;
}

// One meridian's vertices from z = 0 to z = length: (s, z, r), ordered by s.
struct Knot {
    double s, z, r;
};

std::vector<Knot> meridian(const Profile& pr, double theta, double length) {
    const double shift = pr.P * theta / (2 * M_PI);  // z = s + shift
    std::vector<Knot> out;
    const double sLo = -shift, sHi = length - shift;
    out.push_back({sLo, 0.0, pr.at(sLo)});
    const long first = long(std::floor(sLo / pr.P)) - 1, last = long(std::ceil(sHi / pr.P)) + 1;
    for (long m = first; m <= last; ++m)
        for (int k = 0; k < 4; ++k) {
            const double s = double(m) * pr.P + pr.knots[std::size_t(k)];
            if (s > sLo + 1e-12 * pr.P && s < sHi - 1e-12 * pr.P) out.push_back({s, s + shift, pr.radius[std::size_t(k)]});
        }
    out.push_back({sHi, length, pr.at(sHi)});
    return out;
}

sdk::Vec3 point(double theta, double r, double z) { return {r * std::cos(theta), r * std::sin(theta), z}; }

// The helical surface between z = 0 and z = length, its vertices appended to `mesh`; `bottom` and
// `top` receive each meridian's end vertex (the caps' rims). Faces point away from the axis
// unless `inward`.
void threadSurface(sdk::Mesh& mesh, const Profile& pr, double length, int segments, bool inward, std::vector<int>& bottom,
                   std::vector<int>& top) {
    std::vector<std::vector<Knot>> cols(static_cast<std::size_t>(segments));
    std::vector<std::vector<int>> ids(static_cast<std::size_t>(segments));
    for (int i = 0; i < segments; ++i) {
        const double theta = 2 * M_PI * i / segments;
        cols[std::size_t(i)] = meridian(pr, theta, length);
        for (const auto& k : cols[std::size_t(i)]) {
            ids[std::size_t(i)].push_back(int(mesh.vertices.size()));
            mesh.vertices.push_back(point(theta, k.r, k.z));
        }
        bottom.push_back(ids[std::size_t(i)].front());
        top.push_back(ids[std::size_t(i)].back());
    }
    auto tri = [&](int a, int b, int c) {
        if (inward) mesh.triangles.push_back({a, c, b});
        else mesh.triangles.push_back({a, b, c});
    };
    for (int i = 0; i < segments; ++i) {
        const int j = (i + 1) % segments;
        const auto& A = cols[std::size_t(i)];
        const auto& B = cols[std::size_t(j)];
        // Meridian j's s, seen from meridian i: one turn on, s is a pitch less (z = s + P theta / 2 pi).
        const double wrap = j == 0 ? -pr.P : 0.0;
        std::size_t a = 0, b = 0;
        // Zip in order of s; the ends (z = 0 and z = length) pair up first and last.
        while (a + 1 < A.size() || b + 1 < B.size()) {
            const bool stepA = b + 1 >= B.size() || (a + 1 < A.size() && A[a + 1].s <= B[b + 1].s + wrap);
            // Counter-clockwise seen from outside: A (theta) to B (theta + step), upward in z.
            if (stepA) {
                tri(ids[std::size_t(i)][a], ids[std::size_t(j)][b], ids[std::size_t(i)][a + 1]);
                ++a;
            } else {
                tri(ids[std::size_t(i)][a], ids[std::size_t(j)][b], ids[std::size_t(j)][b + 1]);
                ++b;
            }
        }
    }
}

}  // namespace

sdk::Mesh threadedRod(const ThreadSpec& t) {
    const Profile pr = external(t.diameter, t.pitch, -t.play / 2);
    sdk::Mesh m;
    std::vector<int> bottom, top;
    threadSurface(m, pr, t.length, t.segments, false, bottom, top);
    // Caps: fans from the axis.
    const int c0 = int(m.vertices.size());
    m.vertices.push_back({0, 0, 0});
    const int c1 = int(m.vertices.size());
    m.vertices.push_back({0, 0, t.length});
    const int n = int(bottom.size());
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        m.triangles.push_back({c0, bottom[std::size_t(j)], bottom[std::size_t(i)]});
        m.triangles.push_back({c1, top[std::size_t(i)], top[std::size_t(j)]});
    }
    return m;
}

sdk::Mesh threadedNut(const ThreadSpec& t, double outerRadius) {
    // The internal thread: the rod's profile grown by the play (the nut's material beyond it).
    const Profile pr = external(t.diameter, t.pitch, t.play / 2);
    sdk::Mesh m;
    std::vector<int> bottom, top;
    threadSurface(m, pr, t.length, t.segments, true, bottom, top);
    // The outer wall on the same meridians, and annular caps between the two rims.
    const int n = int(bottom.size());
    std::vector<int> ob, ot;
    for (int i = 0; i < n; ++i) {
        const double theta = 2 * M_PI * i / n;
        ob.push_back(int(m.vertices.size()));
        m.vertices.push_back(point(theta, outerRadius, 0));
        ot.push_back(int(m.vertices.size()));
        m.vertices.push_back(point(theta, outerRadius, t.length));
    }
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        const auto I = std::size_t(i), J = std::size_t(j);
        m.triangles.push_back({ob[I], ob[J], ot[J]});  // outer wall, outward
        m.triangles.push_back({ob[I], ot[J], ot[I]});
        m.triangles.push_back({ob[I], bottom[I], bottom[J]});  // bottom annulus, facing -z
        m.triangles.push_back({ob[I], bottom[J], ob[J]});
        m.triangles.push_back({ot[I], ot[J], top[J]});  // top annulus, facing +z
        m.triangles.push_back({ot[I], top[J], top[I]});
    }
    return m;
}

}  // namespace protoplan::plugins::importer_procedural
