#pragma once

/// @file
/// Collision kind: a backend builds a per-run collision world over the model's bodies and
/// answers collision and distance queries at the poses last given to update(). Shaped after
/// FCL's request/result calls: new options go into the request structs, not into overloads.
///
/// The public query methods of CollisionWorld are non-virtual: they check the request
/// against the model (body indices, pose count), count and time the call, then call the
/// protected do*() hooks that a backend implements. A backend that cannot answer a query
/// throws std::logic_error from its hook (it never returns a plausible default); its declared
/// capabilities say in advance what it supports. Bad indices and sizes throw
/// std::invalid_argument (a std::logic_error): a bug in the caller, never bad user input.
///
/// Who calls it: the host creates one world per run (CollisionProvider::createWorld), places
/// every body before each evaluation of the soft forces and before its own queries (start
/// check, penetration and clearance metrics); constraints, samplers and a dynamics use the
/// run's world through their contexts and place the bodies they query themselves.
///
/// Thread-safety: a CollisionWorld is per-run mutable state; use one per thread.

#include "protoplan/plugin.h"
#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"
#include "protoplan/util/mesh_query.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace protoplan::sdk {

/// Two indices into SceneModel::bodies (first, second); model pairs have first < second.
using BodyPair = std::pair<int, int>;

/// What collide() is asked (FCL's request): which pairs, and how much to report.
struct CollisionRequest {
    /// Pairs of body indices to test. Empty: every pair in SceneModel::collisionPairs (the
    /// backend uses its broad phase). collide() checks only that each index names a body and
    /// that the two differ, not that the pair is a collision pair.
    std::vector<BodyPair> pairs;
    /// Compute contacts (point, normal, depth); otherwise only which pairs collide.
    bool computeContacts = true;
    /// At most this many contacts per colliding pair.
    int maxContactsPerPair = 4;
    /// Stop at the first colliding pair.
    bool stopAtFirst = false;
    /// Also report containment (one body wholly inside another, closed one) where the backend
    /// tests it (Capabilities::containment). false: surface intersections only — all a caller
    /// needs that follows a continuous motion sampled finer than its bodies after one full check
    /// at its start (a body cannot get inside another without their surfaces meeting at a
    /// sample); the verifier does so, saving a parity ray per body and check.
    bool containment = true;
};

/// What collide() found; cleared by collide() before the backend fills it, so one object can
/// be reused across calls.
struct CollisionResult {
    /// Pairs found colliding, in the order tested (first < second as in the request).
    std::vector<BodyPair> collidingPairs;
    /// Contacts of those pairs; normals point from the first body of the pair to the second.
    /// A pair in containment (one body wholly inside the other) has one contact at a contained
    /// vertex with depth = that vertex's distance to the containing surface.
    std::vector<Contact> contacts;
    /// True when at least one pair collides.
    bool colliding() const { return !collidingPairs.empty(); }
    /// Empties both lists (keeping their capacity).
    void clear() {
        collidingPairs.clear();
        contacts.clear();
    }
};

/// What distance() is asked.
struct DistanceRequest {
    /// Pairs to measure. Empty: every pair in SceneModel::collisionPairs.
    std::vector<BodyPair> pairs;
    /// Compute the closest points of each pair.
    bool nearestPoints = true;
};

/// The distance of one pair.
struct PairDistance {
    BodyPair pair{-1, -1};  ///< the pair measured, as requested
    /// Separation distance, m; 0 when the bodies touch or interpenetrate.
    double distance = 0;
    bool penetrating = false;  ///< distance 0: the bodies touch, intersect or one contains the other
    /// Closest points on the first and the second body, world frame (valid when requested
    /// and not penetrating):
    Vec3 pointA = Vec3::Zero();
    Vec3 pointB = Vec3::Zero();
};

/// What distance() found; cleared by distance() before the backend fills it.
struct DistanceResult {
    /// One per requested pair, in request order (per SceneModel::collisionPairs entry when the
    /// request named none).
    std::vector<PairDistance> pairs;
    /// Index into `pairs` of the smallest distance, -1 if none.
    int closest = -1;
    /// Empties `pairs` and resets `closest` to -1.
    void clear() {
        pairs.clear();
        closest = -1;
    }
};

/// A point query against one body's surface (SDK 3.0): which surface point of `body`, placed at
/// `pose` (its mesh-frame pose in the world), is nearest `point` (world), looking no farther
/// than `maxDistance`. The caller says where the body is, so a dynamics or a constraint can ask
/// at the state it works on, whatever the world's last update() was.
struct PointQuery {
    int body = -1;              ///< index into SceneModel::bodies (std::invalid_argument if none)
    Pose pose;                  ///< the body's mesh-frame pose in the world to ask at
    Vec3 point = Vec3::Zero();  ///< the query point, world frame, m
    /// Look no farther, m: a surface at this distance or beyond is not found.
    double maxDistance = std::numeric_limits<double>::infinity();
};

/// The answer to a PointQuery.
struct PointResult {
    /// Distance to the nearest surface point, m; infinity when none lies within maxDistance.
    double distance = std::numeric_limits<double>::infinity();
    Vec3 point = Vec3::Zero();  ///< that surface point, world frame; zero when none was found
    /// The nearest triangle, as an index into the body's mesh (Body::mesh->triangles); -1 when
    /// none lies within maxDistance.
    int triangle = -1;
    /// True when a surface point lies within maxDistance.
    bool found() const { return triangle >= 0; }
};

/// How far a backend's "separate" answers can be trusted.
enum class CollisionAccuracy {
    Exact,         ///< contacts iff the geometry intersects (up to floating point)
    Conservative,  ///< never reports separate when the geometry intersects; may over-report
    Approximate    ///< may miss contacts
};

/// What a world supports. The host checks them where a study needs them (a deformable robot
/// needs `deformable`); calls a world does not support throw std::logic_error.
struct CollisionCapabilities {
    CollisionAccuracy accuracy = CollisionAccuracy::Exact;  ///< of collide()'s answers
    bool distance = false;     ///< distance() is supported
    bool containment = false;  ///< detects a body wholly inside another (closed meshes)
    bool deformable = false;   ///< updateVertices() is supported
};

/// Cumulative query statistics of one world (for the per-phase timing of a run), kept by the
/// SDK's public calls. Point queries (closestPoint(), surfaceMayMeet()) are neither counted
/// nor timed.
struct CollisionStats {
    std::int64_t collideCalls = 0;   ///< collide() calls
    std::int64_t distanceCalls = 0;  ///< distance() calls
    std::int64_t updateCalls = 0;    ///< update(), updateBody() and updateVertices() calls
    /// Wall time spent inside collide(), distance() and updateVertices(), s. Pose updates are
    /// not timed: they cost a transform per body, and timing them would double their cost.
    double seconds = 0;
};

/// A backend's per-run collision world over the bodies of one model. Bodies are placed by
/// update() / updateBody() and stay where they were last placed; collide() and distance()
/// answer at those poses. Not thread-safe; owned by the host (std::unique_ptr from
/// createWorld()) and lent to the run's components by reference.
class CollisionWorld {
public:
    /// `model` must outlive the world. The bodies' poses are the backend's until the first
    /// update() (the host calls it before any query).
    explicit CollisionWorld(const SceneModel& model) : model_(&model) {}
    virtual ~CollisionWorld();
    CollisionWorld(const CollisionWorld&) = delete;
    CollisionWorld& operator=(const CollisionWorld&) = delete;

    /// Places every body: `poses` has one mesh-frame pose per SceneModel::bodies entry
    /// (std::invalid_argument otherwise).
    void update(std::span<const Pose> poses);
    /// Places one body (std::invalid_argument for an index that names no body).
    void updateBody(int body, const Pose& pose);
    /// Replaces the vertices of a deforming body (same count and triangles as its mesh, in
    /// its mesh frame). Throws std::logic_error unless capabilities().deformable, and
    /// std::invalid_argument for a bad index or vertex count. The host calls it for every
    /// deformable robot after Dynamics::initialize() and after every relaxation. From then on
    /// the body's point queries throw (they answer rigid bodies only).
    void updateVertices(int body, std::span<const Vec3> vertices);
    /// Collision test at the current poses. `result` is cleared first. Throws
    /// std::invalid_argument for a requested pair with a bad index or a body paired with itself.
    void collide(const CollisionRequest& request, CollisionResult& result);
    /// Distance query at the current poses. `result` is cleared first. Throws
    /// std::logic_error unless capabilities().distance, and std::invalid_argument for a bad
    /// pair as collide() does.
    void distance(const DistanceRequest& request, DistanceResult& result);

    /// The nearest point of one body's surface (exact, unsigned: a point inside a closed body is
    /// at its distance from the surface too). Answered by the SDK for every backend, through one
    /// bounding-volume hierarchy per mesh of the model, built on the first query of a body and
    /// shared by every caller of the run (constraints, samplers, dynamics); bodies with the same
    /// Body::mesh object share one. The hierarchy is over the model's mesh, so the answer does not
    /// depend on update(). Throws std::logic_error for a body whose vertices were replaced
    /// (updateVertices()), std::invalid_argument for a bad index or a body without a mesh.
    /// `result` is overwritten whole.
    void closestPoint(const PointQuery& query, PointResult& result);
    /// A broad phase for sets of point queries: false when no triangle of `body` at `pose`
    /// (mesh-frame pose in the world) can come within the world box `box` (its bounding boxes,
    /// in the body's frame, miss the box's), so no point of the box is nearer the surface than
    /// its distance to the box's boundary. Conservative: true may still mean no triangle meets it.
    /// The same errors as closestPoint().
    bool surfaceMayMeet(int body, const Pose& pose, const Aabb& box);

    /// What this world supports. Callers ask it at any time and expect the same answer over the
    /// world's life, and what CollisionProvider::capabilities() gives for the same parameters
    /// (neither is checked). Thread-safe.
    virtual CollisionCapabilities capabilities() const = 0;
    /// The counts and times so far (read by the host after the run for the timing breakdown).
    const CollisionStats& stats() const { return stats_; }
    /// The model the world was built over.
    const SceneModel& model() const { return *model_; }

protected:
    /// Implements update(): `poses` has exactly one pose per body.
    virtual void doUpdate(std::span<const Pose> poses) = 0;
    /// Implements updateBody(): `body` is a valid index.
    virtual void doUpdateBody(int body, const Pose& pose) = 0;
    /// Implements updateVertices(), called only when capabilities().deformable, with a valid
    /// body and as many vertices as its mesh (mesh frame). The default throws std::logic_error:
    /// override it when declaring `deformable`.
    virtual void doUpdateVertices(int body, std::span<const Vec3> vertices);
    /// Implements collide(): `result` is empty and the requested pairs name distinct bodies;
    /// empty `request.pairs` means every collision pair (a broad phase, in a deterministic
    /// order). Fill `result` as documented on CollisionResult.
    virtual void doCollide(const CollisionRequest& request, CollisionResult& result) = 0;
    /// Implements distance(), called only when capabilities().distance: `result` is empty and
    /// the pairs are valid. One PairDistance per pair measured, in order, and `closest` set.
    virtual void doDistance(const DistanceRequest& request, DistanceResult& result) = 0;

protected:
    /// The SDK's hierarchy over `body`'s mesh (the one closestPoint() uses), built on first use
    /// and shared by bodies of one mesh; for a backend's exact re-checks. Throws
    /// std::logic_error for a body whose vertices were replaced.
    const MeshDistance& surfaceOf(int body) { return surface(body); }

private:
    void checkPairs(const std::vector<BodyPair>& pairs) const;
    const MeshDistance& surface(int body);
    const SceneModel* model_;
    CollisionStats stats_;
    std::vector<std::shared_ptr<const MeshDistance>> surfaces_;  ///< per body; null until used
    std::vector<char> deformed_;                                 ///< per body: updateVertices() was called
};

/// A collision backend ("fcl", "overlap25d"). Created once per process; const and thread-safe.
class CollisionProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Collision; }  ///< Collision
    /// Capabilities of worlds this provider creates with these parameters (validated against
    /// info().parameters). The host does not call it in SDK 3.0 (it asks the world it created);
    /// the conformance suite and tools do.
    virtual CollisionCapabilities capabilities(const ParamValues& params) const = 0;
    /// Builds a world over `model` (which must outlive it) with validated `params`; called by
    /// the host for every run (`protoplan run`, each sampler of a sampler comparison) and by
    /// `protoplan validate` and `verify`. Problems with the model (a mesh the backend cannot use)
    /// go to `diag`, at pointers within the component's parameters; returns null then.
    virtual std::unique_ptr<CollisionWorld> createWorld(const SceneModel& model,
                                                        const ParamValues& params,
                                                        Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
