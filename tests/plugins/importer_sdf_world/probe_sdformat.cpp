// libsdformat 12 against importer_sdf_world's own reader on the same SDF files, for the choice
// of docs/importers_libraries.md (built only where libsdformat-dev is installed):
//
//   probe_sdformat [--runs N] FILE.world[=ROOT] ...
//
// For each file: the median over N runs (default 5) of sdf::Root::Load alone (no geometry is
// made, no mesh read) with the model:// roots importer_sdf_world uses (the ROOT given, the
// world's ../models, models/ and own directory), and of importer_sdf_world's whole read (every
// mesh replaced by one triangle, as time_importer_sdf_world's "read ms"); the errors Load
// returns, with their file and line where it gives them; and, where both read the world, the
// top-level models each finds and the largest difference of their world poses.
#include "sdf_world_importer.h"

#include <sdf/sdf.hh>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;

template <class F>
double medianMs(int runs, F&& f) {
    std::vector<double> ms;
    for (int i = 0; i < runs; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

sdk::Pose toPose(const ignition::math::Pose3d& p) {
    sdk::Pose out;
    out.position = sdk::Vec3(p.Pos().X(), p.Pos().Y(), p.Pos().Z());
    out.orientation = sdk::Quat(p.Rot().W(), p.Rot().X(), p.Rot().Y(), p.Rot().Z());
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 5;
    std::vector<std::string> inputs;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
        else inputs.push_back(a);
    }
    if (inputs.empty()) {
        std::fprintf(stderr, "usage: probe_sdformat [--runs N] FILE.world[=ROOT] ...\n");
        return 2;
    }
    sdf::Console::Instance()->SetQuiet(true);
    for (const auto& input : inputs) {
        const auto eq = input.find('=');
        const fs::path file = input.substr(0, eq);
        std::vector<fs::path> roots;
        if (eq != std::string::npos) roots.push_back(input.substr(eq + 1));

        // The roots in importer_sdf_world's order (sdf_reader.cpp).
        sdf::ParserConfig config;
        const fs::path dir = file.parent_path();
        for (const fs::path& r : {roots.empty() ? fs::path() : roots[0], dir.parent_path() / "models", dir / "models", dir})
            if (!r.empty()) config.AddURIPath("model://", r.lexically_normal().string());
        config.SetFindCallback([](const std::string&) { return std::string(); });
        sdf::Errors errors;
        std::map<std::string, sdk::Pose> theirs;
        const double load = medianMs(runs, [&] {
            sdf::Root root;
            errors = root.Load(file.string(), config);
            theirs.clear();
            if (root.WorldCount() == 0) return;
            const sdf::World* w = root.WorldByIndex(0);
            for (uint64_t i = 0; i < w->ModelCount(); ++i) {
                ignition::math::Pose3d p;
                w->ModelByIndex(i)->SemanticPose().Resolve(p);
                theirs[w->ModelByIndex(i)->Name()] = toPose(p);
            }
        });

        sdk::ImportRequest req;
        req.file = file;
        req.searchRoots = roots;
        req.importNested = [](const sdk::ImportRequest&) {
            sdk::ImportResult one;
            one.status = sdk::ImportStatus::Loaded;
            one.scene.bodies.emplace_back();
            one.scene.bodies.back().mesh.vertices = {sdk::Vec3(0, 0, 0), sdk::Vec3(1, 0, 0), sdk::Vec3(0, 1, 0)};
            one.scene.bodies.back().mesh.triangles = {{0, 1, 2}};
            return one;
        };
        sdk::ImportResult ours;
        const double read = medianMs(runs, [&] { ours = plugins::importer_sdf_world::SdfWorldImporter().import(req); });

        std::printf("%s\n  libsdformat Load %.1f ms, %zu errors, %zu models; importer_sdf_world read %.1f ms, %s, %zu models\n",
                    file.filename().string().c_str(), load, errors.size(), theirs.size(), read,
                    ours.status == sdk::ImportStatus::Loaded ? "loaded" : "error", ours.scene.bodies.size());
        for (const auto& e : errors)
            std::printf("  libsdformat: %s:%s: code %d: %s\n", e.FilePath() ? fs::path(*e.FilePath()).filename().string().c_str() : "(no file)",
                        e.LineNumber() ? std::to_string(*e.LineNumber()).c_str() : "(no line)", int(e.Code()), e.Message().c_str());
        for (const auto& d : ours.diagnostics.items())
            if (d.severity == sdk::Severity::Error) std::printf("  ours: %s\n", d.format().c_str());
        double worst = 0;
        std::size_t matched = 0;
        for (const auto& b : ours.scene.bodies) {
            const auto it = theirs.find(b.name);
            if (it == theirs.end()) continue;
            ++matched;
            worst = std::max(worst, (b.pose.position - it->second.position).cwiseAbs().maxCoeff());
            worst = std::max(worst, (b.pose.orientation.toRotationMatrix() - it->second.orientation.toRotationMatrix()).cwiseAbs().maxCoeff());
        }
        if (matched) std::printf("  %zu models in both; largest difference of their world poses %.3g\n", matched, worst);
    }
    return 0;
}
