// The study's simulation settings (time step, limits, stuck test, recording, backtracking) and
// outputs (trajectory, clearance metric, pictures, report, coverage, route, sampler comparison).

#include "study/compilation.h"
#include "study/limits.h"
#include "report/output_names.h"

#include <cmath>
#include <set>

namespace protoplan::app {
namespace {

using sdk::childPointer;
using sdk::param;
using sdk::ParamType;

nlohmann::json readCoverage(StudyCompilation& c, const nlohmann::json& j) {
    const std::string ptr = "/outputs/coverage";
    const sdk::ParamValues v = sdk::resolveParams(
        {param("robot", ParamType::RobotName, "the robot holding the spray tool"),
         param("target", ParamType::BodyName, "the body painted"),
         param("region", ParamType::String, "the named region of the target measured"),
         param("axis", ParamType::Vec3, "spray axis in the robot's end-effector frame").withDefault({0, 0, 1}),
         param("cone_half_angle_deg", ParamType::Double, "half the spray cone's apex angle").withDefault(15.0).range(0.1, 89).inUnit("deg"),
         param("max_distance", ParamType::Double, "reach of the spray along its axis").above(0).inUnit("m"),
         param("resolution", ParamType::Double, "edge of the surface samples").withDefault(0.01).above(0).inUnit("m")},
        j, ptr, {}, &c.names, "outputs coverage", c.diag);
    if (!v.has("target") || !v.has("robot") || !v.has("region")) return j;
    const int t = c.model->findBody(v.getString("target"));
    if (t >= 0 && !c.model->bodies[t].findRegion(v.getString("region"))) {
        std::vector<std::string> names;
        for (const auto& r : c.model->bodies[t].regions) names.push_back(r.name);
        c.diag.error(childPointer(ptr, "region"), "\"" + v.getString("target") + "\" has no region \"" + v.getString("region") +
                                                     "\"; its regions: " + sdk::joinNames(names));
    }
    if (v.getVec3("axis").norm() < 1e-12) c.diag.error(childPointer(ptr, "axis"), "the spray axis must be a non-zero direction");
    return v.json();
}

}  // namespace

void readSimulation(StudyCompilation& c, const nlohmann::json& j) {
    const std::vector<sdk::ParamSpec> specs = {
        param("time_step", ParamType::Double, "h").withDefault(0.002).range(1e-7, 0.1).inUnit("s"),
        param("max_steps", ParamType::Int, "step limit").withDefault(100000).range(0, 1e10),
        param("stuck_time", ParamType::Double, "simulated time without progress that counts as stuck (default 2 s)")
            .optional().above(0).inUnit("s"),
        param("stuck_steps", ParamType::Int, "the same as a number of steps (instead of stuck_time)").optional().range(1, 1e10),
        param("stuck_progress", ParamType::Double, "improvement that counts as progress").withDefault(1e-4).atLeast(0).inUnit("m"),
        param("milestone_tolerance", ParamType::Double, "distance at which a waypoint counts as passed").withDefault(2e-3).above(0).inUnit("m"),
        param("milestone_angle_tolerance_deg", ParamType::Double, "on a guiding path of poses (a screw): the angle within which a "
                                                                  "milestone's orientation counts as reached").withDefault(3.0).above(0).range(0, 180).inUnit("deg"),
        param("milestone_joint_tolerance", ParamType::Double, "on a guiding path in joint space (sampler \"ompl\"): the largest "
                                                              "joint error within which a milestone's configuration counts as passed")
            .withDefault(0.05).above(0).inUnit("rad or m"),
        param("record_every", ParamType::Int, "steps between recorded states").withDefault(1).range(1, 1e9),
        param("max_backtracks", ParamType::Int, "failures answered by backing up to the last valid milestone and planning "
                                                "a new path from there (SPEC 4)").withDefault(0).range(0, 1000)};
    const int before = c.diag.errorCount();
    sdk::ParamValues v = sdk::resolveParams(specs, j, "/simulation", {}, nullptr, "simulation", c.diag);
    if (c.diag.errorCount() != before) return;
    auto& s = c.model->simulation;
    s.timeStep = v.getDouble("time_step");
    s.maxSteps = v.getInt("max_steps");
    if (v.has("stuck_time") && v.has("stuck_steps")) {
        c.diag.error("/simulation/stuck_steps", "give stuck_time (simulated seconds) or stuck_steps, not both");
        return;
    }
    // Counted in steps: stuck_time rounded up to whole steps.
    s.stuckSteps = v.has("stuck_steps") ? v.getInt("stuck_steps")
                                        : std::int64_t(std::ceil((v.has("stuck_time") ? v.getDouble("stuck_time") : 2.0) / s.timeStep - 1e-9));
    s.stuckProgress = v.getDouble("stuck_progress");
    s.milestoneTolerance = v.getDouble("milestone_tolerance");
    s.milestoneAngleTolerance = v.getDouble("milestone_angle_tolerance_deg") * M_PI / 180;
    s.milestoneJointTolerance = v.getDouble("milestone_joint_tolerance");
    s.recordEvery = v.getInt("record_every");
    c.engine.maxBacktracks = int(v.getInt("max_backtracks"));
}


void readOutputs(StudyCompilation& c, const nlohmann::json& j) {
    const std::vector<sdk::ParamSpec> specs = {
        param("trajectory_csv", ParamType::Bool, "also write trajectory.csv").withDefault(true),
        param("clearance_every", ParamType::Int, "steps between minimum-clearance measurements (0 = never)").withDefault(1).range(0, 1e9),
        param("frames", ParamType::Object, "PNG frames: true, false or {\"every\": steps}").withDefault(false),
        param("video", ParamType::Object, "MP4 video: true, false or {\"fps\", \"speed\", \"view\"}").withDefault(false),
        param("report", ParamType::Bool, "write report.html").withDefault(false),
        param("size", ParamType::Array, "[width, height] of frames and video, pixels").withDefault({1280, 720}),
        param("antialiasing", ParamType::Int, "multisamples per pixel").withDefault(4).range(1, 16),
        param("background", ParamType::Vec3, "linear RGB in [0, 1]").withDefault({0.97, 0.97, 0.96}),
        param("grid", ParamType::Bool, "ground grid under the scene").withDefault(true),
        param("traces", ParamType::Bool, "the path each robot's reference point has travelled").withDefault(true),
        param("guides", ParamType::Bool, "each robot's guiding path and milestones").withDefault(true),
        param("contacts", ParamType::Bool, "markers at the contacts of each frame's step").withDefault(true),
        param("views", ParamType::Array, "named cameras [{name, eye, target, up, fov_deg}]; default: one framed automatically")
            .withDefault(nlohmann::json::array()),
        param("coverage", ParamType::Object, "spray coverage of a surface region {robot, target, region, ...}").optional(),
        param("route", ParamType::Object, "how chain robots (cables) lie at the end: {support_distance, span_threshold}")
            .withDefault(nlohmann::json::object()),
        param("sampler_comparison", ParamType::Object, "other samplers planned (and run) after the study's own, for the report: "
                                                       "{samplers, simulate, guide_support_distance}").optional()};
    nlohmann::json shape = j.is_object() ? j : nlohmann::json::object();
    for (const char* k : {"frames", "video"})
        if (shape.contains(k) && shape[k].is_boolean()) shape[k] = nlohmann::json::object();
    const int before = c.diag.errorCount();
    sdk::ParamValues v = sdk::resolveParams(specs, j.is_object() ? shape : j, "/outputs", {}, nullptr, "outputs", c.diag);
    if (c.diag.errorCount() != before) return;
    nlohmann::json out = v.json();
    for (const char* k : {"frames", "video"})
        if (j.contains(k)) out[k] = j[k];
    if (out["frames"].is_object())
        sdk::resolveParams({param("every", ParamType::Int, "steps between frames").withDefault(100).range(1, 1e9)},
                           out["frames"], "/outputs/frames", {}, nullptr, "outputs frames", c.diag);
    if (out["route"].is_object())
        out["route"] = sdk::resolveParams(
                           {param("support_distance", ParamType::Double,
                                  "a cable surface point this close to an obstacle is supported")
                                .withDefault(0.01).above(0).inUnit("m"),
                            param("span_threshold", ParamType::Double, "unsupported spans longer than this are counted")
                                .withDefault(0.25).above(0).inUnit("m")},
                           out["route"], "/outputs/route", {}, nullptr, "outputs route", c.diag)
                           .json();
    if (j.is_object() && j.contains("sampler_comparison")) {
        const std::string cptr = "/outputs/sampler_comparison";
        const auto cv = sdk::resolveParams(
            {param("samplers", ParamType::Array, "sampler components as in /components/sampler, each planned after the study's"),
             param("simulate", ParamType::Bool, "also run the study with each (same seed), for the route quality").withDefault(true),
             param("guide_support_distance", ParamType::Double, "a guiding-path point this near a surface lies along it")
                 .withDefault(0.1).above(0).inUnit("m")},
            j["sampler_comparison"], cptr, {}, nullptr, "outputs sampler_comparison", c.diag);
        if (cv.has("samplers")) {
            const nlohmann::json list = cv.get("samplers");
            if (list.empty()) c.diag.error(childPointer(cptr, "samplers"), "sampler_comparison needs at least one sampler");
            for (std::size_t i = 0; i < list.size(); ++i)
                c.engine.compareSamplers.push_back(readComponent(c, list[i], childPointer(childPointer(cptr, "samplers"), std::to_string(i)),
                                                            sdk::ProviderKind::Sampler, "sampler"));
            c.engine.compareSimulate = cv.getBool("simulate");
            c.engine.guideSupportDistance = cv.getDouble("guide_support_distance");
        }
        out["sampler_comparison"] = j["sampler_comparison"];
    }
    if (out["video"].is_object()) {
        const auto vv = sdk::resolveParams(
            {param("fps", ParamType::Double, "frames per second").withDefault(30.0).range(1, 240),
             param("speed", ParamType::Double, "simulated seconds per second of video").withDefault(1.0).range(0, 1e6).above(0),
             param("view", ParamType::String, "which view; default the first").optional()},
            out["video"], "/outputs/video", {}, nullptr, "outputs video", c.diag);
        out["video"] = vv.json();
    }
    const auto& size = out["size"];
    if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() || !size[1].is_number_integer() ||
        size[0].get<int>() < 16 || size[1].get<int>() < 16 || size[0].get<int>() > 8192 || size[1].get<int>() > 8192)
        c.diag.error("/outputs/size", "size must be [width, height], whole pixels in 16..8192, got " + size.dump());
    else if (out["antialiasing"].is_number_integer()) {
        // The cost of a frame: 4K at 4x anti-aliasing is the most a frame may take.
        const std::uint64_t samples = size[0].get<std::uint64_t>() * size[1].get<std::uint64_t>() * out["antialiasing"].get<std::uint64_t>();
        if (samples > kMaxFrameSamples)
            c.diag.error("/outputs/size", "a frame of " + std::to_string(size[0].get<int>()) + " x " + std::to_string(size[1].get<int>()) +
                                             " pixels at " + std::to_string(out["antialiasing"].get<int>()) +
                                             "x anti-aliasing is " + std::to_string(samples) + " samples; at most " +
                                             std::to_string(kMaxFrameSamples) + " (3840 x 2160 at 4x) are rendered");
    }
    const auto bg = v.getVec3("background");
    if ((bg.array() < 0).any() || (bg.array() > 1).any())
        c.diag.error("/outputs/background", "colour components must be in [0, 1], got " + v.get("background").dump());
    std::set<std::string> viewNames;
    const auto& views = v.get("views");
    for (std::size_t i = 0; i < views.size(); ++i) {
        const std::string vp = childPointer("/outputs/views", i);
        const auto cv = sdk::resolveParams(
            {param("name", ParamType::String, "the view's name (frames/<name>/)"), param("eye", ParamType::Vec3, "camera position, m"),
             param("target", ParamType::Vec3, "point looked at, m"), param("up", ParamType::Vec3, "up direction").withDefault({0, 0, 1}),
             param("fov_deg", ParamType::Double, "vertical field of view").withDefault(40.0).range(1, 170).inUnit("deg")},
            views[i], vp, {}, nullptr, "view", c.diag);
        if (cv.has("name") && cv.get("name").is_string()) {
            const std::string n = cv.getString("name");
            if (!isPlainOutputName(n))
                c.diag.error(childPointer(vp, "name"), "a view name (its folder frames/<name>/) is 1 to 64 letters, digits, '_', '-' "
                                                       "or '.', not starting with '.', got \"" + n + "\"");
            if (!viewNames.insert(n).second) c.diag.error(childPointer(vp, "name"), "duplicate view name \"" + n + "\"");
        }
    }
    if (out["video"].is_object() && out["video"].contains("view") &&
        !viewNames.count(out["video"]["view"].get<std::string>()))
        c.diag.error("/outputs/video/view", "no view named \"" + out["video"]["view"].get<std::string>() + "\"; views: " +
                                               sdk::joinNames({viewNames.begin(), viewNames.end()}));
    if (out.contains("coverage")) out["coverage"] = readCoverage(c, out["coverage"]);
    if (c.diag.errorCount() != before) return;
    c.outputs = out;
    c.engine.clearanceEvery = out.value("clearance_every", std::int64_t(1));
    if (out["route"].is_object()) {
        c.engine.route.supportDistance = out["route"].value("support_distance", c.engine.route.supportDistance);
        c.engine.route.spanThreshold = out["route"].value("span_threshold", c.engine.route.spanThreshold);
    }
}


}  // namespace protoplan::app
