// Trajectory reading as `verify` and `render` do it: the input as trajectory.json, read, matched
// to the plain peg study (tests/data/bad_inputs/peg_plain.json) and, when it belongs to it,
// verified (at most 20 states, a coarse resolution: the fuzzer's time goes to the reading).
#include "plugins/plugin_registry.h"
#include "report/trajectory.h"
#include "study/limits.h"
#include "study/study_loader.h"
#include "verify/verifier.h"

#include <QCoreApplication>

namespace {

protoplan::app::PluginRegistry* registry = nullptr;
protoplan::app::LoadedStudy* study = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
    static QCoreApplication app(*argc, *argv);
    registry = new protoplan::app::PluginRegistry;
    registry->loadDirectories({PROTOPLAN_PLUGIN_DIR});
    study = new protoplan::app::LoadedStudy(protoplan::app::loadStudy(PROTOPLAN_SOURCE_DIR "/tests/data/bad_inputs/peg_plain.json", *registry));
    return study->ok() ? 0 : 1;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace protoplan;
    sdk::Diagnostics diag;
    auto t = app::parseTrajectory(std::string(reinterpret_cast<const char*>(data), size), "trajectory.json", diag);
    if (!t) return 0;
    const auto& model = *study->model;
    if (t->bodies.size() != model.bodies.size() || t->states.size() > 20) return 0;
    for (std::size_t i = 0; i < t->bodies.size(); ++i)
        if (t->bodies[i] != model.bodies[i].name) return 0;
    const double bound = app::positionBound(model);
    for (const auto& s : t->states)
        for (const auto& p : s.poses)
            if (!(p.position.cwiseAbs().maxCoeff() <= bound)) return 0;
    auto* provider = registry->get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, model.collision.name);
    auto world = provider->createWorld(model, model.collision.params, diag);
    app::VerifyOptions vo;
    vo.resolution = 0.05;
    (void)app::verifyTrajectory(model, *t, *world, vo);
    return 0;
}
