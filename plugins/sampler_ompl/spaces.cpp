#include "spaces.h"

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>

#include <cmath>

namespace protoplan::plugins::sampler_ompl {
namespace ob = ompl::base;
namespace {

// OMPL's samplers with their generator seeded (rng_ is protected in ob::StateSampler).
template <class S>
class Seeded final : public S {
public:
    Seeded(const ob::StateSpace* space, std::uint32_t seed) : S(space) { this->rng_.setLocalSeed(seed); }
};

// The sampler of a compound space with every component seeded (SE(3): R^3 and SO(3); a joint
// space with continuous joints: R^1 and SO(2) components).
ob::StateSamplerPtr seededSampler(const ob::StateSpace* space, std::uint32_t& next) {
    if (auto* c = dynamic_cast<const ob::CompoundStateSpace*>(space)) {
        auto s = std::make_shared<ob::CompoundStateSampler>(space);
        for (unsigned i = 0; i < c->getSubspaceCount(); ++i)
            s->addSampler(seededSampler(c->getSubspace(i).get(), next), c->getSubspaceWeight(i));
        return s;
    }
    const std::uint32_t seed = next++;
    if (dynamic_cast<const ob::RealVectorStateSpace*>(space)) return std::make_shared<Seeded<ob::RealVectorStateSampler>>(space, seed);
    if (dynamic_cast<const ob::SO2StateSpace*>(space)) return std::make_shared<Seeded<ob::SO2StateSampler>>(space, seed);
    if (dynamic_cast<const ob::SO3StateSpace*>(space)) return std::make_shared<Seeded<ob::SO3StateSampler>>(space, seed);
    throw std::logic_error("sampler_ompl: no seeded sampler for state space " + space->getName());
}

// A fixed projection for planners that discretise a projection (KPIECE1, SBL, ProjEST, PDST,
// STRIDE): the first (up to) three degrees of freedom, the joints nearest the base, which move
// most of the arm. OMPL's default for R^n is a random matrix (not reproducible across plans).
class FirstDofs final : public ob::ProjectionEvaluator {
public:
    FirstDofs(const ob::StateSpace* space, const JointSpace& js) : ob::ProjectionEvaluator(space), js_(js) {}
    unsigned int getDimension() const override { return unsigned(std::min(js_.size(), 3)); }
    void defaultCellSizes() override {
        cellSizes_.assign(getDimension(), space_->getMaximumExtent() / 20.0);
    }
    void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
        const auto v = js_.fromState(state);
        for (unsigned i = 0; i < getDimension(); ++i) projection[i] = v[i];
    }

private:
    const JointSpace& js_;
};

}  // namespace

JointSpace::JointSpace(const sdk::SceneModel& model, int robot) {
    const sdk::RobotKinematics kin(model, robot);
    dofs_ = kin.dofs().size();
    std::vector<const sdk::Joint*> joints;
    for (int k : kin.dofs()) {
        joints.push_back(&kin.joint(k));
        compound_ = compound_ || joints.back()->type == sdk::JointType::Continuous;
    }
    auto bounds = [](const sdk::Joint& j) {
        if (j.limited) return std::pair{j.lower, j.upper};
        if (j.type == sdk::JointType::Prismatic) return std::pair{-1.0, 1.0};  // not reached: the builder needs limits
        return std::pair{-M_PI, M_PI};
    };
    if (!compound_) {
        auto rv = std::make_shared<ob::RealVectorStateSpace>(unsigned(dofs_));
        ob::RealVectorBounds b(static_cast<unsigned>(dofs_));
        for (std::size_t i = 0; i < dofs_; ++i) std::tie(b.low[i], b.high[i]) = bounds(*joints[i]);
        rv->setBounds(b);
        space_ = rv;
    } else {
        auto c = std::make_shared<ob::CompoundStateSpace>();
        for (std::size_t i = 0; i < dofs_; ++i) {
            if (joints[i]->type == sdk::JointType::Continuous) {
                c->addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
                continue;
            }
            auto rv = std::make_shared<ob::RealVectorStateSpace>(1);
            const auto [lo, hi] = bounds(*joints[i]);
            rv->setBounds(lo, hi);
            c->addSubspace(rv, 1.0);
        }
        c->lock();
        space_ = c;
    }
    auto seed = seed_;
    space_->setStateSamplerAllocator([seed](const ob::StateSpace* s) { return seededSampler(s, *seed); });
}

void JointSpace::registerProjection() {
    auto projection = std::make_shared<FirstDofs>(space_.get(), *this);
    projection->setup();
    space_->registerDefaultProjection(projection);
}

void JointSpace::toState(const std::vector<double>& v, ob::State* state) const {
    if (!compound_) {
        auto* rv = state->as<ob::RealVectorStateSpace::StateType>();
        for (std::size_t i = 0; i < dofs_; ++i) rv->values[i] = v[i];
        return;
    }
    auto* c = state->as<ob::CompoundState>();
    for (std::size_t i = 0; i < dofs_; ++i) {
        if (auto* so2 = dynamic_cast<ob::SO2StateSpace*>(space_->as<ob::CompoundStateSpace>()->getSubspace(unsigned(i)).get())) {
            (void)so2;
            c->as<ob::SO2StateSpace::StateType>(unsigned(i))->value = std::remainder(v[i], 2 * M_PI);
        } else {
            c->as<ob::RealVectorStateSpace::StateType>(unsigned(i))->values[0] = v[i];
        }
    }
}

std::vector<double> JointSpace::fromState(const ob::State* state) const {
    std::vector<double> v(dofs_);
    if (!compound_) {
        const auto* rv = state->as<ob::RealVectorStateSpace::StateType>();
        for (std::size_t i = 0; i < dofs_; ++i) v[i] = rv->values[i];
        return v;
    }
    const auto* c = state->as<ob::CompoundState>();
    for (std::size_t i = 0; i < dofs_; ++i) {
        if (dynamic_cast<ob::SO2StateSpace*>(space_->as<ob::CompoundStateSpace>()->getSubspace(unsigned(i)).get()))
            v[i] = c->as<ob::SO2StateSpace::StateType>(unsigned(i))->value;
        else
            v[i] = c->as<ob::RealVectorStateSpace::StateType>(unsigned(i))->values[0];
    }
    return v;
}

PoseSpace::PoseSpace(const sdk::Aabb& box) {
    auto se3 = std::make_shared<ob::SE3StateSpace>();
    ob::RealVectorBounds b(3);
    for (unsigned i = 0; i < 3; ++i) b.low[i] = box.min[i], b.high[i] = box.max[i];
    se3->setBounds(b);
    space_ = se3;
    auto seed = seed_;
    space_->setStateSamplerAllocator([seed](const ob::StateSpace* s) { return seededSampler(s, *seed); });
}

void PoseSpace::toState(const std::vector<double>& v, ob::State* state) const {
    auto* s = state->as<ob::SE3StateSpace::StateType>();
    s->setXYZ(v[0], v[1], v[2]);
    s->rotation().w = v[3], s->rotation().x = v[4], s->rotation().y = v[5], s->rotation().z = v[6];
}

std::vector<double> PoseSpace::fromState(const ob::State* state) const {
    const auto* s = state->as<ob::SE3StateSpace::StateType>();
    return {s->getX(), s->getY(), s->getZ(), s->rotation().w, s->rotation().x, s->rotation().y, s->rotation().z};
}

}  // namespace protoplan::plugins::sampler_ompl
