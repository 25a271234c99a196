#include "validity.h"

#include <algorithm>

namespace protoplan::plugins::sampler_ompl {

Validity::Validity(const sdk::SceneModel& model, int robot, sdk::CollisionWorld& world, std::vector<sdk::Pose> poses)
    : model_(model), robot_(robot), world_(world), kin_(model, robot), poses_(std::move(poses)) {
    for (const auto& p : model.collisionPairs) {
        const bool mine = model.bodies[std::size_t(p.first)].robot == robot || model.bodies[std::size_t(p.second)].robot == robot;
        if (!mine) continue;
        if (std::find(model.initialContactPairs.begin(), model.initialContactPairs.end(), p) != model.initialContactPairs.end()) continue;
        pairs_.push_back(p);
    }
    request_.computeContacts = false;
    request_.stopAtFirst = true;
    world_.update(poses_);
}

bool Validity::check() {
    ++checks_;
    request_.pairs.clear();
    for (const auto& [a, b] : pairs_) {
        const sdk::Aabb ba = model_.bodies[std::size_t(a)].localBounds.transformed(poses_[std::size_t(a)]);
        const sdk::Aabb bb = model_.bodies[std::size_t(b)].localBounds.transformed(poses_[std::size_t(b)]);
        if (ba.distance(bb) > 0) continue;
        request_.pairs.emplace_back(a, b);
    }
    if (request_.pairs.empty()) return true;
    for (int b : model_.robots[std::size_t(robot_)].bodies) world_.updateBody(b, poses_[std::size_t(b)]);
    world_.collide(request_, result_);
    if (!result_.colliding()) return true;
    failed_ = result_.collidingPairs;
    return false;
}

bool Validity::joints(const std::vector<double>& dofValues) {
    kin_.poses(kin_.expand(dofValues), poses_);
    return check();
}

bool Validity::pose(const sdk::Pose& bodyPose) {
    poses_[std::size_t(model_.robots[std::size_t(robot_)].referenceBody)] = bodyPose;
    return check();
}

double Validity::clearance(const std::vector<double>& dofValues) {
    kin_.poses(kin_.expand(dofValues), poses_);
    for (int b : model_.robots[std::size_t(robot_)].bodies) world_.updateBody(b, poses_[std::size_t(b)]);
    if (!world_.capabilities().distance || pairs_.empty()) return -1;
    sdk::DistanceRequest req;
    req.nearestPoints = false;
    req.pairs = pairs_;
    sdk::DistanceResult res;
    world_.distance(req, res);
    return res.closest >= 0 ? res.pairs[std::size_t(res.closest)].distance : -1;
}

std::string Validity::lastCollision() const {
    std::string out;
    for (const auto& [a, b] : failed_)
        out += (out.empty() ? "\"" : ", \"") + model_.bodies[std::size_t(a)].name + "\" with \"" + model_.bodies[std::size_t(b)].name + "\"";
    return out;
}

}  // namespace protoplan::plugins::sampler_ompl
