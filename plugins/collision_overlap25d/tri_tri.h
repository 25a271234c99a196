#pragma once

// Exact triangle-triangle tests of the "overlap25d" backend: a separating-axis decision with
// a touching tolerance, the contact (point, normal, depth) of an overlapping pair, and the
// sweep-and-prune that feeds it.

#include "protoplan/geometry.h"

#include <array>
#include <utility>
#include <vector>

namespace protoplan::plugins::collision_overlap25d {

using Tri = std::array<sdk::Vec3, 3>;

/// True when the closed triangles `a` and `b` intersect or are within `tol` of touching.
///
/// Separating-axis test over the 17 candidate axes of two triangles (the two face normals,
/// the nine edge-edge cross products and the six in-plane edge normals, the last covering
/// coplanar pairs): the triangles are disjoint iff the projections on one of these axes are
/// disjoint. An axis counts as separating only when the gap exceeds tol * |axis|, so a pair
/// whose distance is at most `tol` is never declared separate. Rounding can only make a
/// computed axis a slightly different direction, and a gap on any direction still proves
/// disjointness, so "separate" answers are certificates (up to rounding of the dot products,
/// which is many orders of magnitude below `tol` as the backend chooses it). Degenerate
/// (zero) axes are skipped; degenerate triangles (segments, points) are handled by the
/// remaining axes.
bool trianglesOverlap(const Tri& a, const Tri& b, double tol);

/// Contact of a pair for which trianglesOverlap() holds.
struct TriContact {
    sdk::Vec3 point = sdk::Vec3::Zero();   ///< midpoint of the intersection segment (or region)
    sdk::Vec3 normal = sdk::Vec3::UnitZ(); ///< unit, pointing from `a` towards `b`
    /// Penetration depth of the two triangles as convex sets: the shortest translation of `a`
    /// along `normal` (negated) that separates it from `b`. The minimum over the same 17
    /// axes of the projected overlap; for non-coplanar triangles these include every face
    /// normal of their Minkowski difference, so it is exact; 0 for coplanar or merely
    /// touching pairs. Never larger than the depth of two convex bodies containing them.
    double depth = 0;
};
TriContact triangleContact(const Tri& a, const Tri& b);

/// Bipartite sweep-and-prune over axis-aligned boxes of `a` and `b` (each box grown by
/// `margin`): calls `visit(i, j)` for every (i in a, j in b) whose grown boxes overlap on all
/// three axes, in a deterministic order. Returns early when `visit` returns true.
struct TriBox {
    sdk::Vec3 min, max;
};
TriBox boxOf(const Tri& t);

template <class Visit>
bool sweepAndPrune(const std::vector<TriBox>& a, const std::vector<TriBox>& b, double margin, Visit&& visit);

}  // namespace protoplan::plugins::collision_overlap25d

#include "tri_tri_sap.inl"
