// The model's collision pairs — every pair of solid bodies with a robot body among them, minus
// bodies joined to each other, a robot's own links unless it checks self-collision, and the
// allowed pairs — with the pairs allowed to start in contact, the constraints the scene's joints
// imply, and the check that the study's dynamics simulates every robot's type.

#include "study/compilation.h"

#include "protoplan/dynamics.h"

#include <algorithm>

namespace protoplan::app {
namespace {

using sdk::childPointer;

// A constraint the scene implies (its joints), added with default parameters at /scene/joints
// when the scene needs it and the study's constraints do not name it.
void addImplicitConstraint(StudyCompilation& c, const std::string& type, bool needed, const std::string& what) {
    auto& list = c.model->constraints;
    if (!needed || std::any_of(list.begin(), list.end(), [&](const sdk::ConstraintSpec& s) { return s.type == type; })) return;
    const ProviderEntry* e = c.registry.find(sdk::ProviderKind::Constraint, type);
    if (!e) {
        c.diag.error("/scene/joints", "the scene has " + what + " but no plugin provides the constraint type \"" + type + "\"");
        return;
    }
    sdk::ConstraintSpec spec;
    spec.type = type;
    spec.pointer = "/scene/joints";
    spec.params = sdk::resolveParams(e->info.parameters, nlohmann::json::object(), "/scene/joints", {}, &c.names,
                                     "constraint \"" + type + "\"", c.diag);
    list.push_back(std::move(spec));
}

}  // namespace

void assemblePairs(StudyCompilation& c) {
    auto& m = *c.model;
    std::set<std::pair<int, int>> joined;
    for (const auto& jt : m.joints) joined.insert(std::minmax(jt.parent, jt.child));
    for (std::size_t a = 0; a < m.bodies.size(); ++a)
        for (std::size_t b = a + 1; b < m.bodies.size(); ++b) {
            const auto& ba = m.bodies[a];
            const auto& bb = m.bodies[b];
            if (!ba.solid || !bb.solid) continue;
            if (ba.role == sdk::BodyRole::Obstacle && bb.role == sdk::BodyRole::Obstacle) continue;
            if (ba.robot >= 0 && ba.robot == bb.robot && !m.robots[ba.robot].selfCollision) continue;
            if (joined.count({int(a), int(b)})) continue;  // bodies joined to each other touch at the joint
            if (c.allowed.count(std::minmax(ba.name, bb.name))) continue;
            m.collisionPairs.emplace_back(int(a), int(b));
            if (c.initialContact.count(std::minmax(ba.name, bb.name))) m.initialContactPairs.emplace_back(int(a), int(b));
        }
    for (const auto& [x, y] : c.initialContact) {
        const int a = m.findBody(x), b = m.findBody(y);
        if (a >= 0 && b >= 0 &&
            std::find(m.collisionPairs.begin(), m.collisionPairs.end(), std::pair<int, int>(std::minmax(a, b))) == m.collisionPairs.end())
            c.diag.error(c.initialContactPtr, "allow_initial_contact: \"" + x + "\" and \"" + y + "\" are not a collision pair "
                                            "(two obstacles, a permeable body, or already in allow_contact)");
    }
    // The scene's joints are enforced by the "joints" constraint and their limits by the
    // body-level "joint_limits"; each is added when needed and the study did not list it.
    // A robot in reduced coordinates (a chain) keeps its joints in its dynamics: no constraint holds them.
    auto ofChain = [&](const sdk::Joint& j) {
        return j.child >= 0 && m.bodies[j.child].robot >= 0 && m.robots[m.bodies[j.child].robot].properties.reducedCoordinates;
    };
    // ("joint_limits" also holds mimic joints to their sources.)
    const bool anyLimited =
        std::any_of(m.joints.begin(), m.joints.end(), [&](const sdk::Joint& j) { return (j.limited || j.mimic >= 0) && !ofChain(j); });
    addImplicitConstraint(c, "joints", std::any_of(m.joints.begin(), m.joints.end(), [&](const sdk::Joint& j) { return !ofChain(j); }), "joints");
    addImplicitConstraint(c, "joint_limits", anyLimited, "limited joints");
    // Robot types the chosen dynamics cannot simulate.
    if (const auto* d = c.registry.get<sdk::DynamicsProvider>(sdk::ProviderKind::Dynamics, m.dynamics.name)) {
        const auto types = d->robotTypes();
        for (std::size_t i = 0; i < m.robots.size(); ++i)
            if (std::find(types.begin(), types.end(), m.robots[i].type) == types.end())
            {
                // Which providers would: the fix, as far as the registry knows it.
                std::vector<std::string> by;
                for (const ProviderEntry* e : c.registry.all(sdk::ProviderKind::Dynamics))
                    if (const auto* p = dynamic_cast<const sdk::DynamicsProvider*>(e->provider)) {
                        const auto t = p->robotTypes();
                        if (std::find(t.begin(), t.end(), m.robots[i].type) != t.end()) by.push_back(e->name);
                    }
                c.diag.error(childPointer(c.robotPointers[i], "type"),
                             "dynamics \"" + m.dynamics.name + "\" does not simulate robots of type \"" + m.robots[i].type +
                                 "\"; it simulates: " + sdk::joinNames(types) +
                                 (by.empty() ? std::string() : "; robots of type \"" + m.robots[i].type + "\" are simulated by: " + sdk::joinNames(by)));
            }
    }
}


}  // namespace protoplan::app
