#pragma once

// A small planning loop for plugin tests: rigid dynamics, soft constraints, the Gauss-Seidel
// solver with the point system, FCL collision — the engine's step without the host.

#include "fcl_provider.h"
#include "gauss_seidel.h"
#include "rigid_dynamics.h"
#include "protoplan/testing/scene_builders.h"

#include <functional>
#include <memory>

namespace protoplan::tests {

class Harness {
public:
    sdk::SceneModel model;
    sdk::RunState state, previous;
    std::unique_ptr<sdk::CollisionWorld> world;
    std::unique_ptr<sdk::PointSystem> points;
    std::vector<std::unique_ptr<sdk::HardConstraint>> hard;
    std::vector<std::unique_ptr<sdk::SoftConstraint>> soft;
    std::function<void(const sdk::RunState&, std::span<sdk::Wrench>)> extraForces;
    plugins::dynamics_rigid::RigidOptions dynamicsOptions;
    plugins::solver_gauss_seidel::GaussSeidelOptions solverOptions{200, 200, 1e-10};
    double h = 0.002;

    int addRobot(const std::string& name, const sdk::Mesh& mesh, const sdk::Pose& pose) {
        const int b = int(model.bodies.size());
        model.bodies.push_back(protoplan::testing::makeTestBody(name, mesh, pose, true));
        model.bodies[b].robot = int(model.robots.size());
        sdk::Robot r;
        r.name = name;
        r.type = "rigid";
        r.bodies = {b};
        r.referenceBody = b;
        r.start = pose;
        r.goal.position = pose.position;
        model.robots.push_back(r);
        return b;
    }
    int addObstacle(const std::string& name, const sdk::Mesh& mesh, const sdk::Pose& pose) {
        model.bodies.push_back(protoplan::testing::makeTestBody(name, mesh, pose, false));
        return int(model.bodies.size()) - 1;
    }
    /// Collision pairs (all robot pairs but joined ones), world, dynamics, state, points.
    void finish(bool collisions = true) {
        model.collisionPairs.clear();
        if (collisions) {
            protoplan::testing::addAllPairs(model);
            std::erase_if(model.collisionPairs, [&](const sdk::BodyPair& p) {
                return std::any_of(model.joints.begin(), model.joints.end(), [&](const sdk::Joint& j) {
                    return (j.parent == p.first && j.child == p.second) || (j.parent == p.second && j.child == p.first);
                });
            });
        }
        sdk::Diagnostics d;
        world = plugins::collision_fcl::FclCollisionProvider().createWorld(
            model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        dynamics_ = std::make_unique<plugins::dynamics_rigid::RigidDynamics>(model, dynamicsOptions);
        solver_ = std::make_unique<plugins::solver_gauss_seidel::GaussSeidel>(solverOptions);
        state.bodies.resize(model.bodies.size());
        for (std::size_t i = 0; i < model.bodies.size(); ++i) state.bodies[i].pose = model.bodies[i].initialPose;
        state.robots.resize(model.robots.size());
        dynamics_->initialize(state);
        points = std::make_unique<sdk::PointSystem>(model);
        for (auto& c : hard) c->registerPoints(*points);
    }
    sdk::SolverResult step() {
        previous = state;
        Field f(*this);
        dynamics_->step(state, f, h);
        state.time = double(previous.step + 1) * h;
        for (std::size_t i = 0; i < model.bodies.size(); ++i)
            if (model.bodies[i].role == sdk::BodyRole::Obstacle && !model.bodies[i].motion.isStatic()) {
                const sdk::Pose before = state.bodies[i].pose;
                state.bodies[i].pose = model.bodies[i].motion.sample(model.bodies[i].initialPose, state.time);
                state.bodies[i].linearVelocity = (state.bodies[i].pose.position - before.position) / h;
            }
        state.contacts.clear();
        std::vector<sdk::HardConstraint*> hs;
        for (auto& c : hard) hs.push_back(c.get());
        sdk::ConstraintContext cc{model, previous, state, *world, h, points.get()};
        sdk::SolverContext sc{cc, hs};
        auto r = solver_->relax(sc);
        state.step = previous.step + 1;
        return r;
    }
    bool colliding() {
        world->update(state.poses());
        sdk::CollisionResult res;
        world->collide({{}, false}, res);
        return res.colliding();
    }

private:
    class Field final : public sdk::ForceField {
    public:
        explicit Field(Harness& h) : h_(h) {}
        void evaluate(const sdk::RunState& s, std::span<sdk::Wrench> w) const override {
            h_.world->update(s.poses());
            const sdk::ForceContext ctx{h_.model, s, *h_.world};
            for (auto& c : h_.soft) c->addForces(ctx, w);
            if (h_.extraForces) h_.extraForces(s, w);
        }

    private:
        Harness& h_;
    };
    std::unique_ptr<plugins::dynamics_rigid::RigidDynamics> dynamics_;
    std::unique_ptr<plugins::solver_gauss_seidel::GaussSeidel> solver_;
};

inline sdk::Joint makeJoint(sdk::JointType type, int parent, int child, const sdk::Vec3& anchorWorld,
                            const sdk::Vec3& axisWorld, const sdk::SceneModel& m) {
    sdk::Joint j;
    j.name = "j" + std::to_string(m.joints.size());
    j.type = type;
    j.parent = parent;
    j.child = child;
    const sdk::Pose pp = parent >= 0 ? m.bodies[parent].initialPose : sdk::Pose{};
    j.origin.position = pp.inverseTransformPoint(anchorWorld);
    j.axis = pp.orientation.conjugate() * axisWorld.normalized();
    return j;
}

}  // namespace protoplan::tests
