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
/// capabilities say in advance what it supports, and the host refuses a study that needs more.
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

using BodyPair = std::pair<int, int>;

struct CollisionRequest {
    /// Pairs of body indices to test. Empty: every pair in SceneModel::collisionPairs (the
    /// backend uses its broad phase).
    std::vector<BodyPair> pairs;
    /// Compute contacts (point, normal, depth); otherwise only which pairs collide.
    bool computeContacts = true;
    /// At most this many contacts per colliding pair.
    int maxContactsPerPair = 4;
    /// Stop at the first colliding pair.
    bool stopAtFirst = false;
};

struct CollisionResult {
    /// Pairs found colliding, in the order tested (first < second as in the request).
    std::vector<BodyPair> collidingPairs;
    /// Contacts of those pairs; normals point from the first body of the pair to the second.
    /// A pair in containment (one body wholly inside the other) has one contact at a contained
    /// vertex with depth = that vertex's distance to the containing surface.
    std::vector<Contact> contacts;
    bool colliding() const { return !collidingPairs.empty(); }
    void clear() {
        collidingPairs.clear();
        contacts.clear();
    }
};

struct DistanceRequest {
    /// Pairs to measure. Empty: every pair in SceneModel::collisionPairs.
    std::vector<BodyPair> pairs;
    /// Compute the closest points of each pair.
    bool nearestPoints = true;
};

struct PairDistance {
    BodyPair pair{-1, -1};
    /// Separation distance, m; 0 when the bodies touch or interpenetrate.
    double distance = 0;
    bool penetrating = false;
    /// Closest points on the first and the second body, world frame (valid when requested
    /// and not penetrating).
    Vec3 pointA = Vec3::Zero();
    Vec3 pointB = Vec3::Zero();
};

struct DistanceResult {
    std::vector<PairDistance> pairs;  ///< one per requested pair, in request order
    /// Index into `pairs` of the smallest distance, -1 if none.
    int closest = -1;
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
    int body = -1;
    Pose pose;
    Vec3 point = Vec3::Zero();
    double maxDistance = std::numeric_limits<double>::infinity();  ///< m
};

struct PointResult {
    /// Distance to the nearest surface point, m; infinity when none lies within maxDistance.
    double distance = std::numeric_limits<double>::infinity();
    Vec3 point = Vec3::Zero();  ///< that surface point, world frame
    /// The nearest triangle, as an index into the body's mesh (Body::mesh->triangles); -1 when
    /// none lies within maxDistance.
    int triangle = -1;
    bool found() const { return triangle >= 0; }
};

/// How far a backend's "separate" answers can be trusted.
enum class CollisionAccuracy {
    Exact,         ///< contacts iff the geometry intersects (up to floating point)
    Conservative,  ///< never reports separate when the geometry intersects; may over-report
    Approximate    ///< may miss contacts
};

struct CollisionCapabilities {
    CollisionAccuracy accuracy = CollisionAccuracy::Exact;
    bool distance = false;     ///< distance() is supported
    bool containment = false;  ///< detects a body wholly inside another (closed meshes)
    bool deformable = false;   ///< updateVertices() is supported
};

/// Cumulative query statistics of one world (for the per-phase timing of a run).
struct CollisionStats {
    std::int64_t collideCalls = 0;
    std::int64_t distanceCalls = 0;
    std::int64_t updateCalls = 0;
    /// Wall time spent inside collide(), distance() and updateVertices(). Pose updates are
    /// not timed: they cost a transform per body, and timing them would double their cost.
    double seconds = 0;
};

class CollisionWorld {
public:
    explicit CollisionWorld(const SceneModel& model) : model_(&model) {}
    virtual ~CollisionWorld();
    CollisionWorld(const CollisionWorld&) = delete;
    CollisionWorld& operator=(const CollisionWorld&) = delete;

    /// Places every body: `poses` has one mesh-frame pose per SceneModel::bodies entry.
    void update(std::span<const Pose> poses);
    /// Places one body.
    void updateBody(int body, const Pose& pose);
    /// Replaces the vertices of a deforming body (same count and triangles as its mesh, in
    /// its mesh frame). Throws std::logic_error unless capabilities().deformable.
    void updateVertices(int body, std::span<const Vec3> vertices);
    /// Collision test at the current poses. `result` is cleared first.
    void collide(const CollisionRequest& request, CollisionResult& result);
    /// Distance query at the current poses. `result` is cleared first. Throws
    /// std::logic_error unless capabilities().distance.
    void distance(const DistanceRequest& request, DistanceResult& result);

    /// The nearest point of one body's surface (exact, unsigned: a point inside a closed body is
    /// at its distance from the surface too). Answered by the SDK for every backend, through one
    /// bounding-volume hierarchy per mesh of the model, built on the first query of a body and
    /// shared by every caller of the run (constraints, samplers, dynamics). Throws
    /// std::logic_error for a body whose vertices were replaced (updateVertices()).
    void closestPoint(const PointQuery& query, PointResult& result);
    /// A broad phase for sets of point queries: false when no triangle of `body` at `pose`
    /// (mesh-frame pose in the world) can come within the world box `box` (its bounding boxes,
    /// in the body's frame, miss the box's), so no point of the box is nearer the surface than
    /// its distance to the box's boundary. Conservative: true may still mean no triangle meets it.
    bool surfaceMayMeet(int body, const Pose& pose, const Aabb& box);

    virtual CollisionCapabilities capabilities() const = 0;
    const CollisionStats& stats() const { return stats_; }
    const SceneModel& model() const { return *model_; }

protected:
    virtual void doUpdate(std::span<const Pose> poses) = 0;
    virtual void doUpdateBody(int body, const Pose& pose) = 0;
    virtual void doUpdateVertices(int body, std::span<const Vec3> vertices);
    virtual void doCollide(const CollisionRequest& request, CollisionResult& result) = 0;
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

class CollisionProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Collision; }
    /// Capabilities of worlds this provider creates with these parameters.
    virtual CollisionCapabilities capabilities(const ParamValues& params) const = 0;
    /// Builds a world over `model` (which must outlive it). Problems with the model (a mesh
    /// the backend cannot use) go to `diag`; returns null then.
    virtual std::unique_ptr<CollisionWorld> createWorld(const SceneModel& model,
                                                        const ParamValues& params,
                                                        Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
