#include "cli/cli.h"
#include "cli/options.h"
#include "cli/saved_run.h"

#include "verify/verifier.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace protoplan::app::cli {

int cmdVerify(const QStringList& args) {
    Options o("verify STUDY TRAJECTORY [--fraction F] [--resolution M] [--joint-tolerance RAD] [--force] [--plugin-dir DIR]",
              {"STUDY", "TRAJECTORY"});
    o.add({"fraction", "Largest vertex motion between checks, as a fraction of the smallest feature (default 0.1).", "F"});
    o.add({"resolution", "Largest vertex motion between checks in metres (overrides --fraction).", "M"});
    o.add({"joint-tolerance", "Radians beyond a joint limit still accepted (default 1e-4).", "RAD"});
    o.add({"force", "Check a trajectory recorded from another version of the study file (or with no record of it)."});
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    VerifyOptions vo;
    bool ok = true;
    if (o.isSet("fraction")) vo.fraction = o.value("fraction").toDouble(&ok);
    if (!ok || !(vo.fraction > 0 && vo.fraction <= 1)) {
        std::fprintf(stderr, "protoplan verify: --fraction must be a number in (0, 1]\n");
        return kExitBadInput;
    }
    if (o.isSet("resolution")) vo.resolution = o.value("resolution").toDouble(&ok);
    if (!ok || !(vo.resolution >= 0) || !std::isfinite(vo.resolution)) {
        std::fprintf(stderr, "protoplan verify: --resolution must be a positive length in metres\n");
        return kExitBadInput;
    }
    if (o.isSet("joint-tolerance")) vo.jointTolerance = o.value("joint-tolerance").toDouble(&ok);
    if (!ok || !(vo.jointTolerance >= 0) || !std::isfinite(vo.jointTolerance)) {
        std::fprintf(stderr, "protoplan verify: --joint-tolerance must be a non-negative angle in radians\n");
        return kExitBadInput;
    }
    SavedRun saved;
    if (!loadSavedRun(o.positional(0), o.positional(1), o.pluginDirs(), saved, {true, o.isSet("force")})) return kExitBadInput;
    const auto& trajectory = saved.trajectory;
    sdk::Diagnostics diag;
    const auto& model = *saved.study.model;
    auto* provider = saved.registry.get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, model.collision.name);
    auto world = provider ? provider->createWorld(model, model.collision.params, diag) : nullptr;
    if (!world) {
        std::fputs(formatDiagnostics(diag).c_str(), stderr);
        return kExitBadInput;
    }
    const VerifyReport rep = verifyTrajectory(model, *trajectory, *world, vo);
    for (const auto& e : rep.errors) std::fprintf(stderr, "%s: error: %s\n", o.positional(1).c_str(), e.c_str());
    if (!rep.errors.empty()) return kExitBadInput;
    std::printf("checked %zu states and %zu motions (%zu collision checks, resolution %.3g m) with collision "
                "backend \"%s\"\n",
                rep.states, rep.motions, rep.samples, rep.resolution, model.collision.name.c_str());
    std::printf("resolution: %s\n", rep.resolutionRule.c_str());
    if (rep.distances || rep.boxQueries)
        std::printf("pairs proven apart left out of the checks: %zu box tests, %zu exact distances\n", rep.boxQueries, rep.distances);
    for (const auto& e : rep.exemptions) {
        std::printf("allowed initial contact \"%s\" with \"%s\": %.4g mm deep at the start, ", e.bodyA.c_str(), e.bodyB.c_str(),
                    e.initialDepth * 1e3);
        if (e.releasedAt >= 0) std::printf("apart from step %lld", (long long)e.releasedAt);
        else std::printf("never apart");
        std::printf(", grew at most %.4g mm (tolerance %.4g mm)\n", std::max(0.0, e.largestGrowth) * 1e3, model.initialContactTolerance * 1e3);
    }
    if (rep.jointsChecked)
        std::printf("joint limits: %zu limited joints checked at every state (tolerance %.3g rad), worst excursion %.3g rad\n",
                    rep.jointsChecked, vo.jointTolerance, rep.worstJointExcess);
    else
        std::printf("joint limits: none in this study\n");
    if (rep.edgesChecked)
        std::printf("material limits: %zu edges of deformable robots checked at every state, worst strain %.4g of its limit\n",
                    rep.edgesChecked, rep.worstStrainRatio);
    if (rep.violations.empty()) {
        std::printf("valid: no collisions\n");
        return kExitOk;
    }
    std::printf("%zu violation(s):\n", rep.violations.size());
    const std::size_t shown = std::min<std::size_t>(rep.violations.size(), 50);
    for (std::size_t i = 0; i < shown; ++i) std::printf("  %s\n", rep.violations[i].c_str());
    if (shown < rep.violations.size()) std::printf("  ... and %zu more\n", rep.violations.size() - shown);
    return kExitFailed;
}

}  // namespace protoplan::app::cli
