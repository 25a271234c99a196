#include "fcl_world.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <map>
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
        }
        for (const auto& [a, b] : model.collisionPairs) allowed_.insert(pairKey(a, b));
        std::vector<fcl::CollisionObjectd*> raw;
        for (auto& o : objects_) raw.push_back(o.get());
        doUpdate(model.initialPoses());
        manager_.registerObjects(raw);
        manager_.setup();
    }

    sdk::CollisionCapabilities capabilities() const override {
        return {sdk::CollisionAccuracy::Exact, true, options_.containment, false};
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
        if (!options_.containment) return false;
        sdk::Contact c;
        if (containedContact(a, b, c)) {
            result.collidingPairs.emplace_back(a, b);
            if (request.computeContacts) result.contacts.push_back(c);
            return true;
        }
        return false;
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
            if (!ob.closed) continue;
            const fcl::AABBd& bi = objects_[inner]->getAABB();
            const fcl::AABBd& bo = objects_[outer]->getAABB();
            if (!bo.contain(bi)) continue;
            const sdk::Vec3 v = world_[inner].transformPoint(model().bodies[inner].mesh->vertices.front());
            const sdk::Vec3 local = world_[outer].inverseTransformPoint(v);
            if (!sdk::containsPoint(*ob.mesh, local)) continue;
            const sdk::Vec3 surface = world_[outer].transformPoint(sdk::closestSurfacePoint(*ob.mesh, local));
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

}  // namespace protoplan::plugins::collision_fcl
