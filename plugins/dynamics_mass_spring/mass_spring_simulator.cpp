#include "mass_spring_simulator.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace protoplan::plugins::dynamics_mass_spring {

void addSpringForces(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v, std::span<Vec3> f) {
    for (const auto& s : m.springs) {
        const Vec3 d = x[s.b] - x[s.a];
        const double l = d.norm();
        if (l <= 0) continue;
        const Vec3 u = d / l;
        const double mag = s.stiffness * (l - s.rest) + s.damping * (v[s.b] - v[s.a]).dot(u);
        f[s.a] += mag * u;
        f[s.b] -= mag * u;
    }
}

RigidSummary summarize(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v) {
    RigidSummary r;
    double total = 0;
    Vec3 momentum = Vec3::Zero();
    for (std::size_t i = 0; i < m.mass.size(); ++i) {
        r.centroid += m.mass[i] * x[i];
        momentum += m.mass[i] * v[i];
        total += m.mass[i];
    }
    if (!(total > 0)) return r;
    r.centroid /= total;
    r.velocity = momentum / total;
    Vec3 angular = Vec3::Zero();
    for (std::size_t i = 0; i < m.mass.size(); ++i) {
        const Vec3 p = x[i] - r.centroid;
        angular += m.mass[i] * p.cross(v[i] - r.velocity);
        r.inertia += m.mass[i] * (p.squaredNorm() * sdk::Mat3::Identity() - p * p.transpose());
    }
    Eigen::SelfAdjointEigenSolver<sdk::Mat3> eig(r.inertia);
    const Vec3 ev = eig.eigenvalues();
    const double floor = 1e-12 * std::max(ev.maxCoeff(), 0.0);
    Vec3 inv = Vec3::Zero();
    for (int k = 0; k < 3; ++k) inv[k] = ev[k] > floor && ev[k] > 0 ? 1 / ev[k] : 0;
    r.angularVelocity = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() * angular;
    return r;
}

void addWrench(const MassSpringModel& m, std::span<const Vec3> x, const sdk::Wrench& w, std::span<Vec3> f) {
    double total = 0;
    Vec3 c = Vec3::Zero();
    for (std::size_t i = 0; i < m.mass.size(); ++i) {
        c += m.mass[i] * x[i];
        total += m.mass[i];
    }
    if (!(total > 0)) return;
    c /= total;
    const Vec3 a = w.force / total;
    Vec3 alpha = Vec3::Zero();
    if (w.torque.squaredNorm() > 0) {
        sdk::Mat3 inertia = sdk::Mat3::Zero();
        for (std::size_t i = 0; i < m.mass.size(); ++i) {
            const Vec3 p = x[i] - c;
            inertia += m.mass[i] * (p.squaredNorm() * sdk::Mat3::Identity() - p * p.transpose());
        }
        Eigen::SelfAdjointEigenSolver<sdk::Mat3> eig(inertia);
        const Vec3 ev = eig.eigenvalues();
        const double floor = 1e-12 * std::max(ev.maxCoeff(), 0.0);
        Vec3 inv = Vec3::Zero();
        for (int k = 0; k < 3; ++k) inv[k] = ev[k] > floor && ev[k] > 0 ? 1 / ev[k] : 0;
        alpha = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() * w.torque;
    }
    for (std::size_t i = 0; i < m.mass.size(); ++i) f[i] += m.mass[i] * (a + alpha.cross(x[i] - c));
}

namespace {

Vec3 capped(const Vec3& a, double cap) {
    if (cap > 0 && a.norm() > cap) return a * (cap / a.norm());
    return a;
}

void addUniform(const MassSpringModel& m, const Vec3& a, std::span<Vec3> f) {
    for (std::size_t i = 0; i < m.mass.size(); ++i) f[i] += m.mass[i] * a;
}

}  // namespace

void addGoalSeeking(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v, const Vec3& goal,
                    const CentroidGains& g, std::span<Vec3> f) {
    const RigidSummary r = summarize(m, x, v);
    addUniform(m, capped(g.stiffness * (goal - r.centroid) - g.damping * r.velocity, g.maxAcceleration), f);
}

void addPathFollowing(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v,
                      std::span<const Vec3> path, double speed, const CentroidGains& g, std::span<Vec3> f) {
    if (path.empty()) return;
    const RigidSummary r = summarize(m, x, v);
    if (path.size() == 1) {
        addGoalSeeking(m, x, v, path[0], g, f);
        return;
    }
    double best = std::numeric_limits<double>::infinity();
    Vec3 closest = path[0], tangent = Vec3::Zero();
    std::size_t seg = 0;
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
        const double t = sdk::closestOnSegment(r.centroid, path[k], path[k + 1]);
        const Vec3 p = path[k] + t * (path[k + 1] - path[k]);
        const double d = (p - r.centroid).squaredNorm();
        if (d <= best * (1 + 1e-12)) {  // ties (at a corner) go to the later segment
            best = d;
            closest = p;
            seg = k;
            const Vec3 dir = path[k + 1] - path[k];
            tangent = dir.norm() > 0 ? Vec3(dir.normalized()) : Vec3::Zero();
        }
    }
    const Vec3& last = path.back();
    const double remaining = (last - closest).norm();
    // Within a braking distance of the end, seek the end instead (no overshoot at full speed).
    const double braking = g.stiffness > 0 ? speed / std::sqrt(g.stiffness) : 0.0;
    if (seg + 2 == path.size() && remaining <= braking) {
        addGoalSeeking(m, x, v, last, g, f);
        return;
    }
    const Vec3 a = g.stiffness * (closest - r.centroid) + g.damping * (speed * tangent - r.velocity);
    addUniform(m, capped(a, g.maxAcceleration), f);
}

void addObstacleAvoidance(const MassSpringModel& m, std::span<const Vec3> x, const ObstacleSet& obstacles,
                          double range, double accel, std::span<Vec3> f) {
    if (range <= 0 || accel == 0) return;
    for (int o = 0; o < int(obstacles.size()); ++o)
        for (std::size_t i = 0; i < x.size(); ++i) {
            Vec3 n;
            const double d = obstacles.signedDistance(o, x[i], &n, nullptr, range);
            if (!std::isfinite(d) || d >= range) continue;
            f[i] += m.mass[i] * accel * std::min(1.0, 1 - d / range) * n;
        }
}

MassSpringSimulator::MassSpringSimulator(MassSpringModel model, SimulationOptions options)
    : model_(std::move(model)), options_(options) {
    if (model_.rest.empty()) throw std::invalid_argument("a mass-spring model needs points");
    if (model_.mass.size() != model_.rest.size()) throw std::invalid_argument("one mass per point");
    place(sdk::Pose::identity());
}

void MassSpringSimulator::place(const sdk::Pose& pose, double scale) {
    const std::size_t n = model_.size();
    state_.x.resize(n);
    state_.v.assign(n, Vec3::Zero());
    for (std::size_t i = 0; i < n; ++i) state_.x[i] = pose.transformPoint(scale * model_.rest[i]);
}

void MassSpringSimulator::integrate(std::span<const Vec3> external, double h) {
    if (!(h > 0)) throw std::invalid_argument("time step must be positive");
    const std::size_t n = model_.size();
    if (!external.empty() && external.size() != n) throw std::invalid_argument("one external force per point");
    auto& x = state_.x;
    auto& v = state_.v;
    force_.assign(n, Vec3::Zero());
    addSpringForces(model_, x, v, force_);
    for (std::size_t i = 0; i < n; ++i) {
        Vec3& f = force_[i];
        f += model_.mass[i] * (options_.gravity - options_.linearDamping * v[i]);
        if (!external.empty()) f += external[i];
    }
    // Kick, then drift.
    for (std::size_t i = 0; i < n; ++i) {
        v[i] += (h / model_.mass[i]) * force_[i];
        if (options_.maxSpeed > 0 && v[i].norm() > options_.maxSpeed) v[i] *= options_.maxSpeed / v[i].norm();
        x[i] += h * v[i];
    }
}

StepReport MassSpringSimulator::step(std::span<const Vec3> external, double h) {
    integrate(external, h);
    const std::size_t n = model_.size();
    auto& x = state_.x;
    auto& v = state_.v;
    StepReport rep;
    predicted_ = x;
    vPredicted_ = v;

    raw_.clear();
    const int rounds = std::max(1, options_.iterations);
    for (int it = 0; it < rounds; ++it) {
        if (options_.surfaceTension > 0) rep.bendingError = projectBending(model_, x, options_.surfaceTension);
        if (options_.materialLimits) projectMaterialLimits(model_, x, options_.materialSweeps);
        if (options_.volumeTolerance >= 0) projectVolume(model_, x, options_.volumeTolerance);
        const double depth = obstacles_.project(x, &raw_);
        if (it == 0) rep.penetration = depth;
    }
    for (std::size_t i = 0; i < n; ++i)
        if (x[i] != predicted_[i]) v[i] += (x[i] - predicted_[i]) / h;

    // One contact per (point, obstacle): the last one found.
    contacts_.clear();
    std::stable_sort(raw_.begin(), raw_.end(), [](const auto& a, const auto& b) {
        return a.point != b.point ? a.point < b.point : a.obstacle < b.obstacle;
    });
    for (std::size_t k = 0; k < raw_.size(); ++k)
        if (k + 1 == raw_.size() || raw_[k + 1].point != raw_[k].point || raw_[k + 1].obstacle != raw_[k].obstacle)
            contacts_.push_back(raw_[k]);
    respondToContacts(obstacles_, contacts_, x, v, vPredicted_, options_.friction);

    int touching = 0;
    for (std::size_t k = 0; k < contacts_.size(); ++k)
        if (k == 0 || contacts_[k].point != contacts_[k - 1].point) ++touching;
    rep.contacts = touching;
    rep.volumeError = model_.restVolume > 0 ? std::abs(enclosedVolume(model_, x) - model_.restVolume) / model_.restVolume : 0;
    rep.maxStressRatio = maxStressRatio(model_, x);
    return rep;
}

double MassSpringSimulator::kineticEnergy() const {
    return dynamics_mass_spring::kineticEnergy(model_, state_.v);
}
double MassSpringSimulator::elasticEnergy() const {
    return dynamics_mass_spring::elasticEnergy(model_, state_.x);
}
double MassSpringSimulator::potentialEnergy() const {
    double e = 0;
    for (std::size_t i = 0; i < model_.size(); ++i) e -= model_.mass[i] * options_.gravity.dot(state_.x[i]);
    return e;
}

}  // namespace protoplan::plugins::dynamics_mass_spring
