#include "engine/recording_world.h"

#include <algorithm>

namespace protoplan::app {
namespace {

bool samePose(const sdk::Pose& a, const sdk::Pose& b) {
    return a.position == b.position && a.orientation.coeffs() == b.orientation.coeffs();
}

}  // namespace

RecordingWorld::RecordingWorld(sdk::CollisionWorld& inner) : sdk::CollisionWorld(inner.model()), inner_(inner) {}

std::vector<std::pair<std::string, double>> RecordingWorld::phaseSeconds() const {
    const auto* t = dynamic_cast<const sdk::PhaseTiming*>(&inner_);
    return t ? t->phaseSeconds() : std::vector<std::pair<std::string, double>>{};
}

void RecordingWorld::moved() {
    tested_.clear();
    measured_.clear();
}

bool RecordingWorld::inSync() {
    if (placed_ && inner_.stats().updateCalls == innerUpdates_) return true;
    placed_ = false;
    moved();
    return false;
}

void RecordingWorld::doUpdate(std::span<const sdk::Pose> poses) {
    const bool same = placed_ && inSync() && std::equal(poses.begin(), poses.end(), poses_.begin(), samePose);
    if (!same) {
        moved();
        poses_.assign(poses.begin(), poses.end());
        placed_ = true;
    }
    inner_.update(poses);
    innerUpdates_ = inner_.stats().updateCalls;
}

void RecordingWorld::doUpdateBody(int body, const sdk::Pose& pose) {
    if (placed_ && inSync()) {
        sdk::Pose& p = poses_[std::size_t(body)];
        if (!samePose(p, pose)) {
            moved();
            p = pose;
        }
    }
    inner_.updateBody(body, pose);
    innerUpdates_ = inner_.stats().updateCalls;
}

void RecordingWorld::doUpdateVertices(int body, std::span<const sdk::Vec3> vertices) {
    moved();
    deformed_ = true;
    inner_.updateVertices(body, vertices);
    innerUpdates_ = inner_.stats().updateCalls;
}

void RecordingWorld::doCollide(const sdk::CollisionRequest& request, sdk::CollisionResult& result) {
    const bool known = inSync();
    inner_.collide(request, result);
    if (!known || deformed_ || (request.stopAtFirst && result.colliding())) return;  // untested pairs: unknown
    Tested t;
    t.pairs = request.pairs;
    t.colliding = result.collidingPairs;
    std::sort(t.colliding.begin(), t.colliding.end());
    t.containment = request.containment && inner_.capabilities().containment;
    tested_.push_back(std::move(t));
}

void RecordingWorld::doDistance(const sdk::DistanceRequest& request, sdk::DistanceResult& result) {
    const bool known = inSync();
    inner_.distance(request, result);
    if (!known || deformed_) return;
    for (const auto& d : result.pairs)
        if (!d.penetrating) measured_.push_back(d);
}

std::vector<KnownPair> RecordingWorld::knownAt(std::span<const sdk::Pose> poses) const {
    std::vector<KnownPair> out;
    // Only an exact backend's answers are the verifier's whatever the request: an approximate
    // or conservative one (overlap25d) may answer a pair differently by the way it was asked.
    if (inner_.capabilities().accuracy != sdk::CollisionAccuracy::Exact) return out;
    if (!placed_ || inner_.stats().updateCalls != innerUpdates_ || deformed_ || poses.size() != poses_.size() || (tested_.empty() && measured_.empty())) return out;
    if (!std::equal(poses.begin(), poses.end(), poses_.begin(), samePose)) return out;
    auto ordered = [](sdk::BodyPair p) { return sdk::BodyPair{std::min(p.first, p.second), std::max(p.first, p.second)}; };
    for (const auto& t : tested_) {
        const auto& asked = t.pairs.empty() ? model().collisionPairs : t.pairs;
        for (const auto& p : asked)
            if (!std::binary_search(t.colliding.begin(), t.colliding.end(), p)) {
                KnownPair k;
                k.pair = ordered(p);
                k.free = true;
                k.containment = t.containment;
                out.push_back(k);
            }
    }
    for (const auto& d : measured_) {
        KnownPair k;
        k.pair = ordered(d.pair);
        k.lower = d.distance;
        k.exact = true;  // not `free`: the verifier judges a distance against its own margin
        out.push_back(k);
    }
    // One entry per pair, everything known of it.
    std::sort(out.begin(), out.end(), [](const KnownPair& a, const KnownPair& b) { return a.pair < b.pair; });
    std::size_t w = 0;
    for (std::size_t r = 0; r < out.size(); ++r) {
        if (w > 0 && out[w - 1].pair == out[r].pair) {
            KnownPair& k = out[w - 1];
            if (out[r].exact && (!k.exact || out[r].lower > k.lower)) k.lower = out[r].lower, k.exact = true;
            else if (!k.exact) k.lower = std::max(k.lower, out[r].lower);
            k.free = k.free || out[r].free;
            k.containment = k.containment || out[r].containment;
        } else {
            out[w++] = out[r];
        }
    }
    out.resize(w);
    return out;
}

}  // namespace protoplan::app
