#include "fcl_provider.h"

#include "fcl_world.h"

namespace protoplan::plugins::collision_fcl {

sdk::ProviderInfo FclCollisionProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "fcl";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "exact mesh collision and distance (FCL, BVH of OBBRSS) with broad phase and "
                "containment detection";
    i.parameters = {sdk::param("containment", sdk::ParamType::Bool,
                               "also report a body wholly inside a closed mesh (FCL alone "
                               "tests surfaces only)")
                        .withDefault(true),
                    sdk::param("deform_update", sdk::ParamType::Enum,
                               "how a deforming body's BVH follows its vertices: refit (rebuilt "
                               "when degraded) or rebuild on every update")
                        .withDefault("refit")
                        .oneOf({"refit", "rebuild"}),
                    sdk::param("rebuild_factor", sdk::ParamType::Double,
                               "rebuild a refitted BVH when its cost (node box areas over the "
                               "mesh's box area) exceeds this factor times its cost when built")
                        .withDefault(2.0)
                        .atLeast(1)};
    i.capabilities = {"exact", "distance", "containment", "broadphase", "deformable"};
    return i;
}

sdk::CollisionCapabilities FclCollisionProvider::capabilities(const sdk::ParamValues& params) const {
    return {sdk::CollisionAccuracy::Exact, true, params.getBool("containment"), true};
}

std::unique_ptr<sdk::CollisionWorld> FclCollisionProvider::createWorld(
    const sdk::SceneModel& model, const sdk::ParamValues& params, sdk::Diagnostics& diag) const {
    // A body without triangles (a robot link that is only a frame) is fine when nothing
    // collides with it.
    for (std::size_t i = 0; i < model.bodies.size(); ++i)
        if ((!model.bodies[i].mesh || model.bodies[i].mesh->empty()) && !model.pairsOf(int(i)).empty()) {
            diag.error("", "fcl: body \"" + model.bodies[i].name + "\" has no triangles but is in a collision pair");
            return nullptr;
        }
    FclOptions options;
    options.containment = params.getBool("containment");
    // Hand-built parameter sets (tests, tools) may predate these two: the defaults apply.
    if (params.has("deform_update") && params.getString("deform_update") == "rebuild")
        options.deformUpdate = FclOptions::DeformUpdate::Rebuild;
    if (params.has("rebuild_factor")) options.rebuildFactor = params.getDouble("rebuild_factor");
    if (!(options.rebuildFactor >= 1)) {
        diag.error("/rebuild_factor", "fcl: rebuild_factor must be at least 1");
        return nullptr;
    }
    return makeFclWorld(model, options);
}

}  // namespace protoplan::plugins::collision_fcl
