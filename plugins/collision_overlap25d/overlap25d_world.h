#pragma once

// Overlap25dWorld: collision between deforming triangle meshes after Gayle, Segars, Lin and
// Manocha (2005): 2.5D overlap tests with occlusion queries cull the triangles of a pair of
// bodies into potentially colliding sets (R-PCS of the first body, O-PCS of the second), and
// exact triangle-triangle tests on sweep-and-prune candidates between those sets decide.
//
// Per pair (a, b) = (R, O) of collide():
//  1. Boxes. Every body keeps its own vertex copy (updateVertices replaces it) and an AABB
//     tree over its triangles in its mesh frame, refitted after a vertex update. World boxes
//     that miss each other (with the tolerance eps below) end the test. Otherwise the
//     triangles of each body whose world boxes meet the other body's candidate box are the
//     candidates Rc and Oc, in tree order (spatially coherent).
//  2. GPU culling (when |Rc| |Oc| > cull_min_pairs and the world has a GPU context). The
//     pixel size p is fixed for the pair: the largest extent E of I0 = box(Rc) ∩ box(Oc)
//     over resolution (so every later view, a sub-box of I0, fits the depth buffer). Every
//     candidate triangle T is drawn as a closed convex volume V(T) that contains T ⊕ B(rho),
//     the triangle grown by a ball of radius rho = sqrt(3) p / 2 + eps + r_f (r_f below):
//     a triangular prism (the triangle offset in its plane by rho, extruded by ±rho along its
//     normal) when its angles are all at least 20°, else an oriented box around it (axes along
//     its longest edge and its normal, the triangle's bounding rectangle grown by rho, height
//     2 rho = sqrt(3) p + ...: the seed's robot OBB). Both sides are grown alike; the seed's
//     obstacle swept-sphere volumes (RSS/LSS/PSS of radius sqrt(3) p / 2) are replaced by
//     these polytopes, which contain them.
//     First pass: each cluster of Rc against all of Oc (R-PCS), then each cluster of Oc
//     against the R-PCS (O-PCS). Second pass: recursive halving, R-PCS = {R1, R2},
//     O-PCS = {O1, O2}; the four pairings are tested; when fewer than two are separated the
//     recursion stops there and the sets go to the exact stage, otherwise it continues on the
//     pairings not separated (at most two); sets of at most leaf_pairs pairs go to the exact
//     stage directly. Box tests on the CPU come before every GPU test.
//  3. Exact stage: sweep-and-prune over the triangle boxes (grown by eps) of each pair of
//     sets, then the separating-axis triangle-triangle test with tolerance eps (tri_tri.h).
//  4. Containment (parameter): when no surfaces meet, a body wholly inside a closed other one
//     (one vertex inside it, by sdk::containsPoint) collides, as in the "fcl" backend.
//
// Why the GPU culling never drops a colliding pair (r, o). Say dist(r, o) <= eps (this
// includes intersection): there are X_r in r and X_o in o with |X_r - X_o| <= eps, so
// B(X_r, rho - eps) lies inside both V(r) and V(o). Take a test of sets A ∋ r, B ∋ o along
// axis k; X_r lies in both sets' boxes, hence inside the view box, and its projection lies
// in some pixel P whose centre c is at most p / sqrt(2) (half the pixel diagonal) from it
// laterally. The ray through c along k therefore crosses B(X_r, sqrt(3) p / 2) over depths
// [z - p/2, z + p/2] at least, z the depth of X_r (sqrt(3/4 - 1/2) p = p / 2), and since the
// rendered surfaces of V(r) and V(o) are closed and enclose that ball (they are the exact
// surfaces moved by at most r_f, so they stay outside B(X_r, rho - eps - r_f) and keep winding
// number 1 about X_r), each of them has a
// fragment at c at a depth <= z - p/2 (where the ray enters) and one at >= z + p/2 (where it
// leaves). Hence at P the nearest B depth is <= z - p/2 <= z + p/2 <= the farthest A depth:
// the "front" query passes a sample; likewise nearest A <= farthest B for the "back" query.
// No axis and side can report separation, on any level of the culling. The margins absorb
// the inexact parts of rasterisation: c is at least (sqrt(3) - sqrt(2)) p / 2 = 0.159 p
// inside the silhouette of the ball (llvmpipe snaps vertices to 1/256 pixel; shared edges of
// the closed volumes are rasterised watertight), and the depths are p/2 away from each other
// on a 32-bit float depth buffer spanning a few times E (resolution <= 4096: p/2 is above
// 1e-4 of the depth range, rounding below 1e-7). Depth clamping keeps volumes that reach past
// the near or far plane (they then get depth 0 or 1, which only strengthens both inequalities).
// Each pass draws only the faces that can hold the depth it needs: for the nearest depth the
// faces whose outward normal n has n_k <= tau (the ray enters a closed surface through a face
// it meets against its normal), for the farthest those with n_k >= -tau, tau bounding how far
// rounding of the vertices can turn a face (>= 1e-3; faces near edge-on are in both). Drawing
// more faces only lowers a nearest or raises a farthest depth, so the entry and exit fragments
// above are still there; an edge between a drawn and an undrawn face at the entry is a
// silhouette edge, which the pixel centre misses by the 0.159 p margin.
// r_f covers float conversion: vertices are uploaded in float relative to the centre of I0 and
// transformed in float; r_f = 1e-6 times a bound on their distance from that centre is over
// ten times the rounding of those few operations (2^-24 relative each).
//
// eps, the touching tolerance, is 1e-12 times the size of the pair's coordinates (the largest
// absolute world coordinate of their boxes plus their extent): a pair within eps of touching
// counts as colliding, so two meshes that exactly touch collide whatever the rounding of the
// transforms (another backend computing in another frame disagrees by far less than eps).
// This is the only over-reporting of the final answer; the GPU culling only saves exact tests.

#include "gpu_overlap.h"
#include "protoplan/collision.h"
#include "protoplan/diagnostics.h"

#include <functional>
#include <memory>
#include <string>

namespace protoplan::plugins::collision_overlap25d {

struct Overlap25dOptions {
    int resolution = 64;        ///< pixels across a view (square depth buffer)
    /// Candidate pairs above which the GPU culling runs. High by default: on llvmpipe a 2.5D
    /// test costs 0.1-1 ms and the exact stage is faster (README.md, "Cost").
    long long cullMinPairs = 1000000;
    long long leafPairs = 256;   ///< recursion stops at sets of at most this many pairs
    bool containment = true;     ///< report a body wholly inside a closed other body
    /// The OpenGL context of the GPU half: OSMesa (default), EGL, or EGL when it has a
    /// hardware renderer (gpu_overlap.h, createTester).
    GlContextKind context = GlContextKind::Osmesa;
};

/// Creates the GPU half; the default is createTester(options.context, resolution, 3, 3, error).
/// Tests pass their own to exercise the failure path.
using TesterFactory = std::function<std::unique_ptr<OverlapTester>(int resolution, std::string& error)>;

/// Counters for tests and benchmarks (cumulative over the world's life).
struct Overlap25dStats {
    long long pairTests = 0;       ///< body pairs that reached the candidate stage
    long long culledPairs = 0;     ///< of those, pairs on which the GPU culling ran
    long long candidatePairs = 0;  ///< sum of |Rc| |Oc| over culled pairs
    long long pcsPairs = 0;        ///< sum of |R-PCS_i| |O-PCS_i| after culling
    long long triTests = 0;        ///< triangle-triangle tests in the exact stage
    long long gpuTests = 0;        ///< 2.5D overlap tests (set pairs)
    long long gpuQueries = 0;      ///< occlusion queries
    /// The context the GPU half renders on: api "osmesa" or "egl", how it was obtained,
    /// GL_RENDERER and GL_VERSION (gl.describe() for one line).
    GlContextInfo gl;
};

/// Builds the world; null with an error in `diag` (naming the context asked for and the
/// reason) when the GPU context cannot be created.
std::unique_ptr<sdk::CollisionWorld> makeOverlap25dWorld(const sdk::SceneModel& model,
                                                         const Overlap25dOptions& options,
                                                         const TesterFactory& factory, sdk::Diagnostics& diag);

/// The statistics of a world made by makeOverlap25dWorld (null for any other world).
const Overlap25dStats* overlap25dStats(const sdk::CollisionWorld& world);

}  // namespace protoplan::plugins::collision_overlap25d
