#include "tri_tri.h"

#include "protoplan/mesh.h"

#include <cmath>
#include <limits>

namespace protoplan::plugins::collision_overlap25d {
namespace {

using sdk::Vec3;

struct Interval {
    double lo, hi;
};

Interval project(const Vec3& ax, const Tri& t) {
    const double p0 = ax.dot(t[0]), p1 = ax.dot(t[1]), p2 = ax.dot(t[2]);
    return {std::min(p0, std::min(p1, p2)), std::max(p0, std::max(p1, p2))};
}

// The 17 candidate axes (unnormalised; some may be zero).
int candidateAxes(const Tri& a, const Tri& b, Vec3* axes) {
    const Vec3 ea[3] = {a[1] - a[0], a[2] - a[1], a[0] - a[2]};
    const Vec3 eb[3] = {b[1] - b[0], b[2] - b[1], b[0] - b[2]};
    const Vec3 na = ea[0].cross(ea[1]), nb = eb[0].cross(eb[1]);
    int n = 0;
    axes[n++] = na;
    axes[n++] = nb;
    for (const auto& x : ea)
        for (const auto& y : eb) axes[n++] = x.cross(y);
    for (const auto& x : ea) axes[n++] = na.cross(x);
    for (const auto& y : eb) axes[n++] = nb.cross(y);
    return n;
}

// Points where triangle t meets the plane {x : n.x = d}: a segment (or point), as the two
// extreme points along `dir`. False when it does not meet the plane.
bool planeSection(const Tri& t, const Vec3& n, double d, const Vec3& dir, Vec3& p, Vec3& q) {
    double s[3];
    for (int i = 0; i < 3; ++i) s[i] = n.dot(t[i]) - d;
    Vec3 pts[6];
    int k = 0;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        if (s[i] == 0) pts[k++] = t[i];
        if ((s[i] < 0 && s[j] > 0) || (s[i] > 0 && s[j] < 0)) {
            const double w = s[i] / (s[i] - s[j]);
            pts[k++] = t[i] + w * (t[j] - t[i]);
        }
    }
    if (k == 0) return false;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i = 0; i < k; ++i) {
        const double x = dir.dot(pts[i]);
        if (x < lo) lo = x, p = pts[i];
        if (x > hi) hi = x, q = pts[i];
    }
    return true;
}

// Centroid of triangle a clipped by the three edge half-planes of coplanar triangle b.
bool coplanarCentroid(const Tri& a, const Tri& b, Vec3& out) {
    const Vec3 nb = (b[1] - b[0]).cross(b[2] - b[0]);
    std::vector<Vec3> poly(a.begin(), a.end()), next;
    for (int e = 0; e < 3 && !poly.empty(); ++e) {
        const Vec3 p0 = b[e], p1 = b[(e + 1) % 3];
        const Vec3 inward = nb.cross(p1 - p0);  // points into b for counter-clockwise b about nb
        next.clear();
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const Vec3& c = poly[i];
            const Vec3& d = poly[(i + 1) % poly.size()];
            const double sc = inward.dot(c - p0), sd = inward.dot(d - p0);
            if (sc >= 0) next.push_back(c);
            if ((sc >= 0) != (sd >= 0)) next.push_back(c + (sc / (sc - sd)) * (d - c));
        }
        poly.swap(next);
    }
    if (poly.empty()) return false;
    Vec3 sum = Vec3::Zero();
    for (const auto& p : poly) sum += p;
    out = sum / double(poly.size());
    return true;
}

// Closest pair of points between the two triangles among vertex-triangle candidates (used
// only where the triangles merely touch, so the pair is close to the true one).
Vec3 touchingPoint(const Tri& a, const Tri& b) {
    double best = std::numeric_limits<double>::infinity();
    Vec3 mid = a[0];
    auto consider = [&](const Vec3& p, const Tri& t) {
        const Vec3 q = sdk::closestPointOnTriangle(p, t[0], t[1], t[2]);
        const double d = (q - p).squaredNorm();
        if (d < best) best = d, mid = 0.5 * (p + q);
    };
    for (const auto& p : a) consider(p, b);
    for (const auto& p : b) consider(p, a);
    return mid;
}

}  // namespace

TriBox boxOf(const Tri& t) {
    return {t[0].cwiseMin(t[1]).cwiseMin(t[2]), t[0].cwiseMax(t[1]).cwiseMax(t[2])};
}

bool trianglesOverlap(const Tri& a, const Tri& b, double tol) {
    Vec3 axes[17];
    const int n = candidateAxes(a, b, axes);
    for (int k = 0; k < n; ++k) {
        const double len = axes[k].norm();
        if (!(len > 0)) continue;
        const Interval ia = project(axes[k], a), ib = project(axes[k], b);
        const double gap = tol * len;
        if (ia.lo > ib.hi + gap || ib.lo > ia.hi + gap) return false;
    }
    return true;
}

TriContact triangleContact(const Tri& a, const Tri& b) {
    TriContact c;
    // Depth and normal: the smallest projected overlap over the candidate axes.
    Vec3 axes[17];
    const int n = candidateAxes(a, b, axes);
    const Vec3 na = axes[0], nb = axes[1];
    double bestDepth = std::numeric_limits<double>::infinity();
    Vec3 bestNormal = nb.norm() > 0 ? Vec3(-nb.normalized()) : Vec3::UnitZ();
    // Axes are only trusted when they are not the rounding noise of nearly parallel edges.
    double scale = 0;
    for (int i = 0; i < 3; ++i) scale = std::max({scale, (a[(i + 1) % 3] - a[i]).norm(), (b[(i + 1) % 3] - b[i]).norm()});
    const double minLen = 1e-12 * scale * scale;
    for (int k = 0; k < n; ++k) {
        const double len = axes[k].norm();
        if (!(len > minLen)) continue;
        const Vec3 ax = axes[k] / len;
        const Interval ia = project(ax, a), ib = project(ax, b);
        const double pushDown = ia.hi - ib.lo;  // move a along -ax: b lies on the + side
        const double pushUp = ib.hi - ia.lo;    // move a along +ax: b lies on the - side
        const double d = std::min(pushDown, pushUp);
        if (d < bestDepth) {
            bestDepth = d;
            bestNormal = pushDown <= pushUp ? ax : Vec3(-ax);
        }
    }
    c.depth = std::isfinite(bestDepth) ? std::max(0.0, bestDepth) : 0.0;
    c.normal = bestNormal;

    // Point: the middle of the intersection segment along the planes' common line.
    const Vec3 dir = na.cross(nb);
    const double dirLen = dir.norm();
    const double naLen = na.norm(), nbLen = nb.norm();
    if (naLen > 0 && nbLen > 0 && dirLen > 1e-9 * naLen * nbLen) {
        Vec3 p0, p1, q0, q1;
        const Vec3 u = dir / dirLen;
        if (planeSection(a, nb, nb.dot(b[0]), u, p0, p1) && planeSection(b, na, na.dot(a[0]), u, q0, q1)) {
            const double lo = std::max(u.dot(p0), u.dot(q0)), hi = std::min(u.dot(p1), u.dot(q1));
            if (lo <= hi) {
                // Both segments lie on the same line up to rounding: take a's at the overlap.
                const Vec3& s0 = p0;
                const double t0 = u.dot(p0), len = u.dot(p1) - t0;
                const double m = 0.5 * (lo + hi);
                c.point = len > 0 ? Vec3(s0 + ((m - t0) / len) * (p1 - p0)) : s0;
                return c;
            }
        }
    } else if (naLen > 0 && nbLen > 0) {
        // Coplanar (or parallel within tolerance): the centre of the common region.
        if (coplanarCentroid(a, b, c.point)) {
            c.depth = 0;
            return c;
        }
    }
    c.point = touchingPoint(a, b);
    c.depth = 0;  // merely touching (within the tolerance)
    return c;
}

}  // namespace protoplan::plugins::collision_overlap25d
