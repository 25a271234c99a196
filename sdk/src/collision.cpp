#include "protoplan/collision.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace protoplan::sdk {
namespace {

class ScopedTimer {
public:
    explicit ScopedTimer(double& sink) : sink_(sink), start_(std::chrono::steady_clock::now()) {}
    ~ScopedTimer() {
        sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

private:
    double& sink_;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace

CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::checkPairs(const std::vector<BodyPair>& pairs) const {
    const int n = int(model_->bodies.size());
    for (const auto& [a, b] : pairs)
        if (a < 0 || b < 0 || a >= n || b >= n || a == b)
            throw std::invalid_argument("collision query: invalid body pair (" +
                                        std::to_string(a) + ", " + std::to_string(b) +
                                        ") for a model of " + std::to_string(n) + " bodies");
}

void CollisionWorld::update(std::span<const Pose> poses) {
    if (poses.size() != model_->bodies.size())
        throw std::invalid_argument("CollisionWorld::update: " + std::to_string(poses.size()) +
                                    " poses for " + std::to_string(model_->bodies.size()) +
                                    " bodies");
    ++stats_.updateCalls;
    doUpdate(poses);
}

void CollisionWorld::updateBody(int body, const Pose& pose) {
    if (body < 0 || body >= int(model_->bodies.size()))
        throw std::invalid_argument("CollisionWorld::updateBody: no body " + std::to_string(body));
    ++stats_.updateCalls;
    doUpdateBody(body, pose);
}

void CollisionWorld::updateVertices(int body, std::span<const Vec3> vertices) {
    if (body < 0 || body >= int(model_->bodies.size()))
        throw std::invalid_argument("CollisionWorld::updateVertices: no body " +
                                    std::to_string(body));
    if (vertices.size() != model_->bodies[body].mesh->vertices.size())
        throw std::invalid_argument("CollisionWorld::updateVertices: vertex count differs from "
                                    "the mesh of body \"" + model_->bodies[body].name + "\"");
    if (!capabilities().deformable)
        throw std::logic_error("this collision backend does not support deforming bodies");
    ScopedTimer t(stats_.seconds);
    ++stats_.updateCalls;
    if (deformed_.empty()) {
        surfaces_.resize(model_->bodies.size());
        deformed_.resize(model_->bodies.size(), 0);
    }
    deformed_[std::size_t(body)] = 1;
    doUpdateVertices(body, vertices);
}

const MeshDistance& CollisionWorld::surface(int body) {
    if (body < 0 || body >= int(model_->bodies.size()))
        throw std::invalid_argument("collision point query: no body " + std::to_string(body));
    if (surfaces_.empty()) {
        surfaces_.resize(model_->bodies.size());
        deformed_.resize(model_->bodies.size(), 0);
    }
    if (deformed_[std::size_t(body)])
        throw std::logic_error("collision point query: body \"" + model_->bodies[body].name +
                               "\" deforms; point queries answer rigid bodies only");
    auto& s = surfaces_[std::size_t(body)];
    if (!s) {
        const Mesh* mesh = model_->bodies[body].mesh.get();
        if (!mesh) throw std::invalid_argument("collision point query: body \"" + model_->bodies[body].name + "\" has no mesh");
        for (std::size_t i = 0; i < surfaces_.size() && !s; ++i)  // a mesh shared by bodies is indexed once
            if (surfaces_[i] && model_->bodies[i].mesh.get() == mesh && !deformed_[i]) s = surfaces_[i];
        if (!s) s = std::make_shared<const MeshDistance>(*mesh);
    }
    return *s;
}

void CollisionWorld::closestPoint(const PointQuery& q, PointResult& result) {
    const MeshDistance& m = surface(q.body);
    const MeshDistance::Closest c = m.closest(q.pose.inverseTransformPoint(q.point), q.maxDistance);
    result.distance = c.distance;
    result.triangle = c.triangle < 0 ? -1 : m.originalTriangle(c.triangle);
    result.point = c.triangle < 0 ? Vec3::Zero() : q.pose.transformPoint(c.point);
}

bool CollisionWorld::surfaceMayMeet(int body, const Pose& pose, const Aabb& box) {
    return surface(body).overlapsAny(box.transformed(pose.inverse()));
}

void CollisionWorld::doUpdateVertices(int, std::span<const Vec3>) {
    throw std::logic_error("this collision backend does not support deforming bodies");
}

void CollisionWorld::collide(const CollisionRequest& request, CollisionResult& result) {
    checkPairs(request.pairs);
    result.clear();
    ScopedTimer t(stats_.seconds);
    ++stats_.collideCalls;
    doCollide(request, result);
}

void CollisionWorld::distance(const DistanceRequest& request, DistanceResult& result) {
    checkPairs(request.pairs);
    if (!capabilities().distance)
        throw std::logic_error("this collision backend does not support distance queries");
    result.clear();
    ScopedTimer t(stats_.seconds);
    ++stats_.distanceCalls;
    doDistance(request, result);
}

}  // namespace protoplan::sdk
