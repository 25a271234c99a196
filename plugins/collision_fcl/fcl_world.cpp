#include "fcl_world.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/utility.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <limits>
#include <map>
#include <stdexcept>
#include <unordered_set>

namespace protoplan::plugins::collision_fcl {
namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<Bvh> buildBvh(const sdk::Mesh& mesh) {
    auto bvh = std::make_shared<Bvh>();
    std::vector<fcl::Triangle> tris;
    tris.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
    bvh->beginModel(int(tris.size()), int(mesh.vertices.size()));
    bvh->addSubModel(mesh.vertices, tris);
    bvh->endModel();
    return bvh;
}

// Cost of a hierarchy (FclDeformStats::quality): the oriented boxes' surface areas summed over
// every node, over the surface area of the vertices' axis-aligned box.
double bvhQuality(const Bvh& bvh, const std::vector<sdk::Vec3>& vertices) {
    double sum = 0;
    for (int i = 0; i < bvh.getNumBVs(); ++i) {
        const auto& e = bvh.getBV(i).bv.obb.extent;  // half extents
        sum += 8 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]);
    }
    sdk::Aabb box;
    for (const auto& v : vertices) box.extend(v);
    const sdk::Vec3 d = box.extents();
    const double area = 2 * (d.x() * d.y() + d.y() * d.z() + d.z() * d.x());
    return area > 0 ? sum / area : 0;
}

// The rectangle-swept sphere around an oriented box: the rectangle spans the box's two longest
// axes through its centre, the radius is the half extent along the third (every point of the box
// projects into the rectangle and lies within that half extent of it).
fcl::RSSd rssAround(const fcl::OBBd& b) {
    int i0 = 0, i1 = 1, i2 = 2;
    if (b.extent[i0] < b.extent[i1]) std::swap(i0, i1);
    if (b.extent[i1] < b.extent[i2]) std::swap(i1, i2);
    if (b.extent[i0] < b.extent[i1]) std::swap(i0, i1);
    fcl::RSSd r;
    r.axis.col(0) = b.axis.col(i0);
    r.axis.col(1) = b.axis.col(i1);
    r.axis.col(2) = r.axis.col(0).cross(r.axis.col(1));
    r.l[0] = 2 * b.extent[i0];
    r.l[1] = 2 * b.extent[i1];
    r.r = b.extent[i2];
    r.To = b.To - b.extent[i0] * r.axis.col(0) - b.extent[i1] * r.axis.col(1);
    return r;
}

// Refits an inner node around its children's boxes, keeping the node's own axes (those of the
// tree as built): centre and extents from the children's 16 corners projected on them. Cheap
// (no eigen-decomposition per node) and enclosing; how far the kept axes drift from a good fit
// shows in the tree's cost. FCL's own merges are not used: its RSS::operator+ (0.7) takes the
// third axis from the wrong operand, a non-orthogonal frame whose distance bounds cull the true
// closest pair.
void refitInner(fcl::OBBRSSd& bv, const fcl::OBBd& a, const fcl::OBBd& b) {
    const fcl::Matrix3d& axis = bv.obb.axis;
    fcl::Vector3d lo = fcl::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const fcl::OBBd* c : {&a, &b}) {
        const fcl::Vector3d centre = axis.transpose() * c->To;
        const fcl::Matrix3d m = axis.transpose() * c->axis;  // the child's axes in the node's frame
        const fcl::Vector3d reach = m.cwiseAbs() * c->extent;
        lo = lo.cwiseMin(centre - reach);
        hi = hi.cwiseMax(centre + reach);
    }
    bv.obb.To = axis * (0.5 * (lo + hi));
    bv.obb.extent = 0.5 * (hi - lo);
    bv.rss = rssAround(bv.obb);
}

// Bottom-up refit over the BVH's current vertices: leaves boxed in their triangle's frame, inner
// nodes to their children (children always come after their parent in FCL's node array).
void refitBottomUp(Bvh& bvh) {
    for (int i = bvh.getNumBVs() - 1; i >= 0; --i) {
        auto& node = bvh.getBV(i);
        if (node.isLeaf()) {
            const fcl::Triangle& t = bvh.tri_indices[-(node.first_child + 1)];
            const fcl::Vector3d p[3] = {bvh.vertices[t[0]], bvh.vertices[t[1]], bvh.vertices[t[2]]};
            fcl::fit(p, 3, node.bv.obb);  // the triangle's own frame, closed form
            node.bv.rss = rssAround(node.bv.obb);
        } else {
            refitInner(node.bv, bvh.getBV(node.leftChild()).bv.obb, bvh.getBV(node.rightChild()).bv.obb);
        }
    }
}

// Replaces the BVH's vertices, then refits or rebuilds it. A rebuild goes through FCL's update
// calls (its tree builder is private) with the previous frame dropped: FCL fits every box of an
// updated model around both frames (for continuous collision, which this world does not use,
// and with the faulty RSS merge), and with no previous frame its boxes fit the current one.
void updateBvh(Bvh& bvh, const std::vector<sdk::Vec3>& vertices, bool refit) {
    if (refit) {
        std::copy(vertices.begin(), vertices.end(), bvh.vertices);
        refitBottomUp(bvh);
    } else {
        bvh.beginUpdateModel();
        bvh.updateSubModel(vertices);
        delete[] bvh.prev_vertices;  // allocated by FCL with new[]
        bvh.prev_vertices = nullptr;
        bvh.endUpdateModel(false, false);  // build the tree (and fit each node top-down)
        // Boxes as a refit makes them, so the cost measured now is what later refits compare
        // with: equal for the same shape, however it was scaled or moved.
        refitBottomUp(bvh);
    }
    bvh.computeLocalAABB();
}

std::uint64_t pairKey(int a, int b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

class FclWorld final : public sdk::CollisionWorld {
public:
    FclWorld(const sdk::SceneModel& model, const FclOptions& options)
        : sdk::CollisionWorld(model), options_(options) {
        std::map<std::string, std::shared_ptr<Bvh>> shared;
        for (std::size_t i = 0; i < model.bodies.size(); ++i) {
            const auto& body = model.bodies[i];
            if (!body.mesh || body.mesh->empty()) {  // in no pair (checked): a point stands in
                objects_.push_back(std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(1e-9)));
            } else {
                auto& geom = shared[body.meshHash.empty() ? std::to_string(i) : body.meshHash];
                if (!geom) geom = buildBvh(*body.mesh);
                objects_.push_back(std::make_unique<fcl::CollisionObjectd>(geom));
            }
            objects_.back()->setUserData(reinterpret_cast<void*>(std::intptr_t(i)));
            world_.emplace_back();
            deform_.emplace_back();
        }
        for (const auto& [a, b] : model.collisionPairs) allowed_.insert(pairKey(a, b));
        std::vector<fcl::CollisionObjectd*> raw;
        for (auto& o : objects_) raw.push_back(o.get());
        doUpdate(model.initialPoses());
        manager_.registerObjects(raw);
        manager_.setup();
    }

    sdk::CollisionCapabilities capabilities() const override {
        return {sdk::CollisionAccuracy::Exact, true, options_.containment, true};
    }

    std::int64_t exactRechecks() const { return exactRechecks_; }

    FclDeformStats deformStats(int body) const {
        if (body < 0 || body >= int(deform_.size())) throw std::invalid_argument("fclDeformStats: no body " + std::to_string(body));
        FclDeformStats st;
        if (const auto& d = deform_[std::size_t(body)]) st = d->stats;
        return st;
    }

protected:
    void doUpdate(std::span<const sdk::Pose> poses) override {
        for (std::size_t i = 0; i < poses.size(); ++i) place(int(i), poses[i]);
        broadPhaseStale_ = true;
    }

    void doUpdateBody(int body, const sdk::Pose& pose) override {
        place(body, pose);
        broadPhaseStale_ = true;
    }

    // The body gets a BVH of its own on its first update (its mesh may be shared with others),
    // then each update refits it bottom-up; when the refitted tree's cost exceeds rebuildFactor
    // times its cost after the last rebuild, it is rebuilt from the current vertices.
    void doUpdateVertices(int body, std::span<const sdk::Vec3> vertices) override {
        auto& d = deform_[std::size_t(body)];
        const bool first = !d;
        if (first) {
            d = std::make_unique<Deforming>();
            d->mesh = std::make_shared<sdk::Mesh>(*model().bodies[std::size_t(body)].mesh);
        }
        d->mesh->vertices.assign(vertices.begin(), vertices.end());
        auto& st = d->stats;
        st.deformed = true;
        ++st.updates;
        if (first) {
            d->bvh = buildBvh(*d->mesh);
            replaceObject(body, d->bvh);
        }
        bool rebuild = first || options_.deformUpdate == FclOptions::DeformUpdate::Rebuild;
        if (!rebuild) {
            updateBvh(*d->bvh, d->mesh->vertices, true);
            ++st.refits;
            st.quality = bvhQuality(*d->bvh, d->mesh->vertices);
            rebuild = st.quality > options_.rebuildFactor * st.baseline;
        }
        if (rebuild) {
            updateBvh(*d->bvh, d->mesh->vertices, false);
            ++st.rebuilds;
            st.quality = st.baseline = bvhQuality(*d->bvh, d->mesh->vertices);
        }
        objects_[std::size_t(body)]->computeAABB();
        broadPhaseStale_ = true;
    }

    void doCollide(const sdk::CollisionRequest& request, sdk::CollisionResult& result) override {
        if (!request.pairs.empty()) {
            for (const auto& [a, b] : request.pairs) {
                if (testPair(a, b, request, result) && request.stopAtFirst) return;
            }
            return;
        }
        // Broad phase over all objects, narrow phase on allowed pairs only. The tree is refitted
        // here, not on every pose update: explicit-pair queries never need it.
        if (broadPhaseStale_) {
            manager_.update();
            broadPhaseStale_ = false;
        }
        candidates_.clear();
        manager_.collide(this, [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* self) {
            auto* w = static_cast<FclWorld*>(self);
            const int a = int(reinterpret_cast<std::intptr_t>(o1->getUserData()));
            const int b = int(reinterpret_cast<std::intptr_t>(o2->getUserData()));
            if (w->allowed_.count(pairKey(a, b))) w->candidates_.emplace_back(std::min(a, b), std::max(a, b));
            return false;
        });
        // The broad phase misses nothing but reports in tree order; sort for determinism.
        std::sort(candidates_.begin(), candidates_.end());
        for (const auto& [a, b] : candidates_)
            if (testPair(a, b, request, result) && request.stopAtFirst) return;
    }

    void doDistance(const sdk::DistanceRequest& request, sdk::DistanceResult& result) override {
        const auto& pairs = request.pairs.empty() ? model().collisionPairs : request.pairs;
        for (const auto& [a, b] : pairs) {
            sdk::PairDistance d;
            d.pair = {a, b};
            fcl::DistanceRequestd req(request.nearestPoints);
            fcl::DistanceResultd res;
            fcl::distance(objects_[a].get(), objects_[b].get(), req, res);
            if (res.min_distance <= 0 && !contained(a, b) && !deforming(a) && !deforming(b) && !surfacesMeet(a, b)) {
                // FCL 0.7 answers 0 for some meshes that are apart (12.6 um, 0.2 nm gaps seen):
                // the surfaces do not meet, so the exact distance decides.
                const auto& ma = *model().bodies[std::size_t(a)].mesh;
                const auto& mb = *model().bodies[std::size_t(b)].mesh;
                const auto exact = sdk::meshPairDistance(ma, surfaceOf(a), world_[std::size_t(a)], mb, surfaceOf(b), world_[std::size_t(b)]);
                if (exact.found && exact.distance > 0) {
                    ++exactRechecks_;
                    res.min_distance = exact.distance;
                    res.nearest_points[0] = exact.pointA;
                    res.nearest_points[1] = exact.pointB;
                }
            }
            if (res.min_distance <= 0 || contained(a, b)) {
                d.distance = 0;
                d.penetrating = true;
            } else {
                d.distance = res.min_distance;
                d.pointA = res.nearest_points[0];
                d.pointB = res.nearest_points[1];
            }
            if (result.closest < 0 || d.distance < result.pairs[result.closest].distance)
                result.closest = int(result.pairs.size());
            result.pairs.push_back(d);
        }
    }

private:
    struct Deforming {
        std::shared_ptr<Bvh> bvh;
        std::shared_ptr<sdk::Mesh> mesh;  ///< the current vertices, the model's triangles
        FclDeformStats stats;
    };

    // The mesh a body has now: its deformed one, else the model's.
    const sdk::Mesh& meshOf(int body) const {
        const auto& d = deform_[std::size_t(body)];
        return d ? *d->mesh : *model().bodies[std::size_t(body)].mesh;
    }

    // FCL objects cannot change geometry: a new object takes the old one's place, pose and
    // slot in the broad phase.
    void replaceObject(int body, const std::shared_ptr<Bvh>& geom) {
        auto& old = objects_[std::size_t(body)];
        auto fresh = std::make_unique<fcl::CollisionObjectd>(geom);
        fresh->setUserData(old->getUserData());
        manager_.unregisterObject(old.get());
        old = std::move(fresh);
        place(body, world_[std::size_t(body)]);
        manager_.registerObject(old.get());
    }

    void place(int i, const sdk::Pose& pose) {
        world_[i] = pose;
        objects_[i]->setTransform(pose.orientation.toRotationMatrix(), pose.position);
        objects_[i]->computeAABB();
    }

    // True when the pair collides (surface contact or containment); appends to result.
    bool testPair(int a, int b, const sdk::CollisionRequest& request, sdk::CollisionResult& result) {
        const fcl::AABBd& ba = objects_[a]->getAABB();
        const fcl::AABBd& bb = objects_[b]->getAABB();
        if (!ba.overlap(bb)) return false;
        fcl::CollisionRequestd req(request.computeContacts ? std::size_t(request.maxContactsPerPair) : 1,
                                   request.computeContacts);
        fcl::CollisionResultd res;
        fcl::collide(objects_[a].get(), objects_[b].get(), req, res);
        if (res.isCollision()) {
            result.collidingPairs.emplace_back(a, b);
            if (request.computeContacts)
                for (std::size_t k = 0; k < res.numContacts(); ++k) {
                    const auto& c = res.getContact(k);  // FCL: normal from o1 to o2
                    sdk::Contact out;
                    out.bodyA = a;
                    out.bodyB = b;
                    out.point = c.pos;
                    out.normal = c.normal;
                    out.depth = std::max(0.0, c.penetration_depth);
                    result.contacts.push_back(out);
                }
            return true;
        }
        if (!options_.containment || !request.containment) return false;
        sdk::Contact c;
        if (containedContact(a, b, c)) {
            result.collidingPairs.emplace_back(a, b);
            if (request.computeContacts) result.contacts.push_back(c);
            return true;
        }
        return false;
    }

    bool deforming(int body) const { return bool(deform_[std::size_t(body)]); }

    // Whether the two surfaces intersect (FCL's collision test on the pair alone).
    bool surfacesMeet(int a, int b) {
        fcl::CollisionRequestd req(1, false);
        fcl::CollisionResultd res;
        fcl::collide(objects_[a].get(), objects_[b].get(), req, res);
        return res.isCollision();
    }

    bool contained(int a, int b) {
        sdk::Contact c;
        return options_.containment && containedContact(a, b, c);
    }

    // One body wholly inside the other: no surface intersects (checked by the caller), the
    // inner world box lies inside the outer one and a vertex of the inner body lies inside
    // the outer closed mesh.
    bool containedContact(int a, int b, sdk::Contact& c) {
        for (int pass = 0; pass < 2; ++pass) {
            const int inner = pass == 0 ? a : b;
            const int outer = pass == 0 ? b : a;
            const auto& ob = model().bodies[outer];
            if (!ob.closed || ob.hollow) continue;  // a hollow body's inside is free space
            const fcl::AABBd& bi = objects_[inner]->getAABB();
            const fcl::AABBd& bo = objects_[outer]->getAABB();
            if (!bo.contain(bi)) continue;
            const sdk::Mesh& outerMesh = meshOf(outer);
            const sdk::Vec3 v = world_[inner].transformPoint(meshOf(inner).vertices.front());
            const sdk::Vec3 local = world_[outer].inverseTransformPoint(v);
            sdk::Vec3 nearest;
            if (deforming(outer)) {  // its vertices move: no hierarchy to ask
                if (!sdk::containsPoint(outerMesh, local)) continue;
                nearest = sdk::closestSurfacePoint(outerMesh, local);
            } else {
                // The same parity test through the SDK's hierarchy of the mesh: O(log n), not O(n).
                if (!ob.localBounds.overlaps(sdk::Aabb{local, local}) || !surfaceOf(outer).inside(local)) continue;
                nearest = surfaceOf(outer).closest(local).point;
            }
            const sdk::Vec3 surface = world_[outer].transformPoint(nearest);
            c.bodyA = a;
            c.bodyB = b;
            c.point = v;
            c.depth = (surface - v).norm();
            // Direction that would take A out of B (or B out of A), expressed from A to B.
            const sdk::Vec3 out = c.depth > 0 ? sdk::Vec3((surface - v) / c.depth) : sdk::Vec3::UnitZ();
            c.normal = inner == a ? sdk::Vec3(-out) : out;
            return true;
        }
        return false;
    }

    FclOptions options_;
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects_;
    std::vector<sdk::Pose> world_;
    std::vector<std::unique_ptr<Deforming>> deform_;  ///< per body; null until it first deforms
    std::int64_t exactRechecks_ = 0;  ///< distances FCL answered 0 for surfaces that do not meet, re-measured exactly
    std::unordered_set<std::uint64_t> allowed_;
    fcl::DynamicAABBTreeCollisionManagerd manager_;
    std::vector<std::pair<int, int>> candidates_;
    bool broadPhaseStale_ = true;
};

}  // namespace

std::unique_ptr<sdk::CollisionWorld> makeFclWorld(const sdk::SceneModel& model,
                                                  const FclOptions& options) {
    return std::make_unique<FclWorld>(model, options);
}

std::int64_t fclExactRechecks(const sdk::CollisionWorld& world) {
    const auto* w = dynamic_cast<const FclWorld*>(&world);
    if (!w) throw std::invalid_argument("fclExactRechecks: not a world of the \"fcl\" backend");
    return w->exactRechecks();
}

FclDeformStats fclDeformStats(const sdk::CollisionWorld& world, int body) {
    const auto* w = dynamic_cast<const FclWorld*>(&world);
    if (!w) throw std::invalid_argument("fclDeformStats: not a world of the \"fcl\" backend");
    return w->deformStats(body);
}

}  // namespace protoplan::plugins::collision_fcl
