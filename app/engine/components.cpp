#include "engine/components.h"

namespace protoplan::app {
namespace {

template <class P>
const P* provider(const PluginRegistry& registry, sdk::ProviderKind kind, const sdk::ComponentSpec& spec,
                  nlohmann::json& provenance, sdk::Diagnostics& diag) {
    const ProviderEntry* e = registry.find(kind, spec.name);
    const P* p = e ? dynamic_cast<const P*>(e->provider) : nullptr;
    if (!p) {
        diag.error(spec.pointer, std::string("no ") + sdk::kindName(kind) + " provider \"" + spec.name + "\"");
        return nullptr;
    }
    provenance.push_back({{"kind", sdk::kindName(kind)}, {"name", e->name}, {"version", e->version},
                          {"library", e->library}, {"parameters", spec.params.json()}});
    return p;
}

// Diagnostics from a provider carry no pointer; place them at the component.
// A provider's pointers are within its own parameters ("/target"): placed under the
// component's place in the study ("/components/sampler/target"); one written as a URI
// fragment ("#/scene/robots/0/options") is already a place in the study and kept as it is.
void placeAt(sdk::Diagnostics& from, const std::string& pointer, sdk::Diagnostics& to) {
    for (auto d : from.items()) {
        d.pointer = d.pointer.rfind('#', 0) == 0 ? d.pointer.substr(1) : pointer + d.pointer;
        to.add(std::move(d));
    }
}

}  // namespace

std::unique_ptr<RunComponents> createComponents(const sdk::SceneModel& model,
                                                const PluginRegistry& registry,
                                                sdk::Diagnostics& diag) {
    auto rc = std::make_unique<RunComponents>();
    const int before = diag.errorCount();
    sdk::Diagnostics local;
    if (auto* p = provider<sdk::DynamicsProvider>(registry, sdk::ProviderKind::Dynamics, model.dynamics, rc->provenance, diag)) {
        rc->dynamics = p->create(model, model.dynamics.params, local);
        placeAt(local, model.dynamics.pointer, diag);
        local = {};
    }
    if (auto* p = provider<sdk::CollisionProvider>(registry, sdk::ProviderKind::Collision, model.collision, rc->provenance, diag)) {
        rc->collision = p->createWorld(model, model.collision.params, local);
        placeAt(local, model.collision.pointer, diag);
        local = {};
        if (rc->collision) rc->verification = p->createWorld(model, model.collision.params, local);
        local = {};
    }
    if (auto* p = provider<sdk::SolverProvider>(registry, sdk::ProviderKind::Solver, model.solver, rc->provenance, diag)) {
        rc->solver = p->create(model, model.solver.params, local);
        placeAt(local, model.solver.pointer, diag);
        local = {};
    }
    if (auto* p = provider<sdk::SamplerProvider>(registry, sdk::ProviderKind::Sampler, model.sampler, rc->provenance, diag)) {
        rc->sampler = p->create(model, model.sampler.params, local);
        placeAt(local, model.sampler.pointer, diag);
        local = {};
    }
    for (const auto& spec : model.constraints) {
        sdk::ComponentSpec as{spec.type, spec.params, spec.pointer};
        auto* p = provider<sdk::ConstraintProvider>(registry, sdk::ProviderKind::Constraint, as, rc->provenance, diag);
        if (!p) continue;
        auto c = p->create(model, spec.params, local);
        placeAt(local, spec.pointer, diag);
        local = {};
        if (!c) continue;
        if (auto* s = dynamic_cast<sdk::SoftConstraint*>(c.get())) rc->soft.push_back(s);
        else if (auto* h = dynamic_cast<sdk::HardConstraint*>(c.get())) rc->hard.push_back(h);
        else {
            diag.error(spec.pointer, "constraint \"" + spec.type + "\" is neither soft nor hard");
            continue;
        }
        rc->constraints.push_back(std::move(c));
    }
    if (diag.errorCount() != before || !rc->dynamics || !rc->collision || !rc->solver || !rc->sampler)
        return nullptr;
    rc->dynamics->setCollisionWorld(rc->collision.get());
    return rc;
}

}  // namespace protoplan::app
