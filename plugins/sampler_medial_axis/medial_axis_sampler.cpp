#include "medial_axis_sampler.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace protoplan::plugins::sampler_medial_axis {
namespace {

std::string num(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", x);
    return b;
}

std::string vec(const sdk::Vec3& v) {
    std::string s = "(";
    s += num(v.x());
    s += ", ";
    s += num(v.y());
    s += ", ";
    s += num(v.z());
    return s += ")";
}

std::string boxText(const sdk::Aabb& b) {
    std::string s = "[";
    s += vec(b.min);
    s += ", ";
    s += vec(b.max);
    return s += "]";
}

const char* kOwner = "sampler \"medial_axis\": ";

// The obstacles of a robot: bodies outside it that are in a collision pair with one of its bodies.
std::vector<int> obstaclesOf(const sdk::SceneModel& model, const sdk::Robot& robot) {
    std::vector<int> own = robot.bodies, out;
    if (robot.referenceBody >= 0) own.push_back(robot.referenceBody);
    auto isOwn = [&](int i) { return std::find(own.begin(), own.end(), i) != own.end(); };
    for (int i = 0; i < int(model.bodies.size()); ++i) {
        const auto& b = model.bodies[std::size_t(i)];
        if (isOwn(i) || !b.mesh || b.mesh->empty()) continue;
        if (std::any_of(model.collisionPairs.begin(), model.collisionPairs.end(), [&](const auto& p) {
                return (p.first == i && isOwn(p.second)) || (p.second == i && isOwn(p.first));
            }))
            out.push_back(i);
    }
    return out;
}

}  // namespace

std::string MedialAxisSampler::voxelBox(const sdk::Aabb& obstacleBounds, const sdk::Vec3& start, const sdk::Vec3& goal, sdk::Aabb& box,
                                        double& voxel, bool& given) const {
    box = o_.bounds;
    voxel = o_.voxelSize;
    given = !box.empty();
    if (!given) {
        box = obstacleBounds;
        box.extend(start);
        box.extend(goal);
    }
    if (voxel <= 0) voxel = box.extents().maxCoeff() / 100;
    if (!(voxel > 0)) return "the box to voxelise has no extent (no obstacles and start = goal); give voxel_size";
    if (!given) box = box.grown(2 * voxel);
    const double count = VoxelGrid::countFor(box, voxel);
    if (count > double(o_.maxVoxels))
        return "a voxel grid of " + num(count) + " voxels (voxel_size " + num(voxel) + " m over the box " + boxText(box) +
               ") exceeds max_voxels " + std::to_string(o_.maxVoxels) + "; raise voxel_size or max_voxels, or give smaller bounds";
    return {};
}

std::string MedialAxisSampler::doCheck(sdk::SamplerQuery& q) {
    const auto& robot = model_.robots[std::size_t(q.robot)];
    sdk::Aabb bounds;
    for (int i : obstaclesOf(model_, robot)) bounds.extend(sdk::worldBounds(*model_.bodies[std::size_t(i)].mesh, model_.bodies[std::size_t(i)].initialPose));
    sdk::Aabb box;
    double voxel = 0;
    bool given = false;
    const std::string why = voxelBox(bounds, q.start.position, robot.goal.position, box, voxel, given);
    return why.empty() ? why : "sampler \"medial_axis\": " + why;
}

sdk::SamplerResult MedialAxisSampler::doPlan(sdk::SamplerQuery& q) {
    run_ = {};
    sdk::SamplerResult result;
    const auto& robot = model_.robots[std::size_t(q.robot)];
    const sdk::Vec3 start = q.start.position, goal = robot.goal.position;
    const std::vector<int> bodies = obstaclesOf(model_, robot);
    ObstacleSet obstacles;
    for (int i : bodies) obstacles.add(q.collision, i, model_.bodies[std::size_t(i)].initialPose);

    // The box and the voxel size.
    sdk::Aabb box;
    double voxel = 0;
    bool given = false;
    if (std::string why = voxelBox(obstacles.bounds(), start, goal, box, voxel, given); !why.empty()) {
        result.message = why;
        return result;
    }

    // Start and goal: inside the box, outside every obstacle.
    const double slackBox = 1e-9 * std::max(1.0, box.extents().maxCoeff());
    const sdk::Aabb within = box.grown(slackBox);
    for (int which = 0; which < 2; ++which) {
        const sdk::Vec3& p = which == 0 ? start : goal;
        const std::string what = which == 0 ? "the start " : "the goal ";
        if (!within.contains({p, p})) {
            result.message = what + vec(p) + " lies outside the voxel box " + boxText(box) +
                             (given ? " (bounds_min/bounds_max)" : "");
            return result;
        }
        if (const int inside = obstacles.containing(p); inside >= 0) {
            result.message = what + vec(p) + " lies inside obstacle \"" + obstacles.name(inside) + "\"";
            return result;
        }
        if (const auto near = obstacles.nearest(p); near.obstacle >= 0 && near.distance <= 0) {
            result.message = what + vec(p) + " lies on the surface of obstacle \"" + obstacles.name(near.obstacle) + "\"";
            return result;
        }
    }

    run_.grid = VoxelGrid::covering(box, voxel);
    const VoxelGrid& grid = run_.grid;
    // A grid one layer thick along an axis is planar: the free space is the cross-section of
    // the obstacles with its centre plane, and distances are measured within that plane.
    int flat = -1, flats = 0;
    for (int a = 0; a < 3; ++a)
        if (grid.flat(a)) {
            flat = a;
            ++flats;
        }
    if (flats > 1) {
        result.message = "the voxel box " + boxText(box) + " is one voxel thick along two axes (voxel_size " + num(voxel) +
                         " m): it must span at least a plane";
        return result;
    }
    ObstacleSet section;
    if (flat >= 0)
        for (int i : bodies) {
            const auto& b = model_.bodies[std::size_t(i)];
            section.addCrossSection(*b.mesh, b.initialPose, flat, grid.box().center()[flat], voxel, b.name);
        }
    const ObstacleSet& walls = flat >= 0 ? section : obstacles;
    MedialField field(grid, walls, {o_.clearance, o_.angle}, q.termination);

    // Start and goal join the nearest free voxel around them whose segment to them is clear.
    auto join = [&](const sdk::Vec3& p) -> std::int64_t {
        const double dp = walls.nearest(p).distance;
        const auto c = grid.cellOf(p);
        std::int64_t best = -1;
        double bestLength = std::numeric_limits<double>::infinity();
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int i = c[0] + dx, j = c[1] + dy, k = c[2] + dz;
                    if (!grid.inside(i, j, k)) continue;
                    const std::int64_t w = grid.index(i, j, k);
                    const double length = (grid.centre(w) - p).norm();
                    if (length < bestLength && field.isFree(w) && dp + field.obstacleDistance(w) > length) {
                        best = w;
                        bestLength = length;
                    }
                }
        return best;
    };
    const std::int64_t s = join(start), g = join(goal);
    for (int which = 0; which < 2; ++which)
        if ((which == 0 ? s : g) < 0) {
            result.message = std::string(which == 0 ? "the start " + vec(start) : "the goal " + vec(goal)) +
                             " reaches no free voxel: the space around it is narrower than the grid resolves (voxel_size " +
                             num(voxel) + " m, clearance " + num(o_.clearance) + " m); try a smaller voxel_size or clearance";
            return result;
        }

    VoxelPath vp;
    const auto status = shortestVoxelPath(field, s, g, {o_.offAxisPenalty, o_.clearanceWeight}, vp);
    run_.evaluated = field.evaluated();
    run_.settled = vp.settled;
    run_.medial = field.medialCount();
    if (status == SearchStatus::Interrupted) {
        result.status = sdk::SamplerStatus::Interrupted;
        result.message = "interrupted while searching the voxel grid (" + std::to_string(run_.evaluated) + " voxels evaluated)";
        return result;
    }
    if (status == SearchStatus::Disconnected) {
        result.message = "start and goal lie in separate free regions of the voxel grid (" + std::to_string(vp.settled) +
                         " voxels reachable from the start; voxel_size " + num(voxel) + " m, clearance " + num(o_.clearance) +
                         " m): any passage between them is narrower than the grid resolves; try a smaller voxel_size or "
                         "clearance, or larger bounds";
        return result;
    }

    run_.voxelPath.push_back(start);
    run_.voxelMedial.push_back(false);
    for (const auto v : vp.voxels) {
        run_.voxelPath.push_back(grid.centre(v));
        run_.voxelMedial.push_back(field.isMedial(v));
    }
    run_.voxelPath.push_back(goal);
    run_.voxelMedial.push_back(false);
    const ClearanceFn clearance = [&](const sdk::Vec3& p) { return walls.nearest(p).distance; };
    run_.smoothed = smoothPath(run_.voxelPath, o_.smoothingPasses, o_.clearance, voxel, clearance);
    run_.minClearance = std::numeric_limits<double>::infinity();
    for (const auto& p : run_.smoothed) run_.minClearance = std::min(run_.minClearance, clearance(p));
    std::vector<sdk::Vec3> path =
        o_.simplify ? simplifyPath(run_.smoothed, o_.simplifyTolerance > 0 ? o_.simplifyTolerance : 0.5 * voxel) : run_.smoothed;
    path.erase(path.begin());  // the start is where the robot is
    path.back() = goal;
    double length = 0;
    for (std::size_t i = 1; i < run_.smoothed.size(); ++i) length += (run_.smoothed[i] - run_.smoothed[i - 1]).norm();
    result.path.milestones = std::move(path);
    result.status = sdk::SamplerStatus::Found;
    result.message = "medial axis over a " + std::to_string(grid.n[0]) + " x " + std::to_string(grid.n[1]) + " x " +
                     std::to_string(grid.n[2]) + " grid of " + num(voxel) + " m voxels (" + std::to_string(run_.evaluated) +
                     " evaluated, " + std::to_string(run_.medial) + " medial); path of " +
                     std::to_string(result.path.milestones.size()) + " milestones, " + num(length) + " m, " +
                     std::to_string(vp.medialOnPath) + " of its " + std::to_string(vp.voxels.size()) +
                     " voxels on the axis, least clearance " + num(run_.minClearance) + " m";
    return result;
}

sdk::ProviderInfo MedialAxisSamplerProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "medial_axis";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "guiding path along the θ-simplified medial axis of the voxelised free workspace (Dijkstra, smoothed)";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("voxel_size", ParamType::Double, "voxel side; 0 = the box's longest side / 100").withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("bounds_min", ParamType::Vec3, "voxelised box; default: the obstacles, start and goal grown by two voxels")
            .optional().inUnit("m"),
        sdk::param("bounds_max", ParamType::Vec3, "voxelised box; default: the obstacles, start and goal grown by two voxels")
            .optional().inUnit("m"),
        sdk::param("clearance", ParamType::Double, "voxels whose centre is this close to an obstacle are blocked")
            .withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("angle_deg", ParamType::Double, "θ of the simplified medial axis: least angle between the directions to "
                                                  "the nearest obstacle on either side of it")
            .withDefault(100.0).range(0, 180).above(0).inUnit("deg"),
        sdk::param("off_axis_penalty", ParamType::Double, "cost factor of path length off the medial axis").withDefault(10.0).atLeast(1),
        sdk::param("clearance_weight", ParamType::Double, "cost factor 1 + w * voxel / clearance on every edge; 0 = length only")
            .withDefault(0.0).atLeast(0),
        sdk::param("smoothing_passes", ParamType::Int, "Laplacian smoothing passes (each keeps clearance within a voxel)")
            .withDefault(5).range(0, 1000),
        sdk::param("simplify", ParamType::Bool, "drop milestones within simplify_tolerance of the path (Ramer-Douglas-Peucker)")
            .withDefault(true),
        sdk::param("simplify_tolerance", ParamType::Double, "0 = half a voxel").withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("max_voxels", ParamType::Int, "refuse grids larger than this").withDefault(4000000).range(1, 2147483647)};
    i.capabilities = {"medial_axis", "deterministic"};
    return i;
}

std::unique_ptr<sdk::Sampler> MedialAxisSamplerProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                                sdk::Diagnostics& diag) const {
    MedialAxisOptions o;
    o.voxelSize = params.getDouble("voxel_size");
    o.clearance = params.getDouble("clearance");
    o.angle = params.getDouble("angle_deg") * M_PI / 180;
    o.offAxisPenalty = params.getDouble("off_axis_penalty");
    o.clearanceWeight = params.getDouble("clearance_weight");
    o.smoothingPasses = int(params.getInt("smoothing_passes"));
    o.simplify = params.getBool("simplify");
    o.simplifyTolerance = params.getDouble("simplify_tolerance");
    o.maxVoxels = params.getInt("max_voxels");
    bool ok = true;
    if (params.getDouble("angle_deg") >= 180) {
        diag.error("/angle_deg", std::string(kOwner) + "angle_deg must be below 180 (no two directions differ by more)");
        ok = false;
    }
    if (params.has("bounds_min") != params.has("bounds_max")) {
        diag.error(params.has("bounds_min") ? "/bounds_min" : "/bounds_max",
                   std::string(kOwner) + "give both bounds_min and bounds_max, or neither");
        return nullptr;
    }
    if (params.has("bounds_min")) {
        o.bounds = {params.getVec3("bounds_min"), params.getVec3("bounds_max")};
        if ((o.bounds.min.array() > o.bounds.max.array()).any()) {
            diag.error("/bounds_min", std::string(kOwner) + "bounds_min " + vec(o.bounds.min) + " exceeds bounds_max " +
                                          vec(o.bounds.max) + " on some axis");
            return nullptr;
        }
        const double voxel = o.voxelSize > 0 ? o.voxelSize : o.bounds.extents().maxCoeff() / 100;
        if (!(voxel > 0)) {
            diag.error("/voxel_size", std::string(kOwner) + "the bounds are a single point; give voxel_size");
            return nullptr;
        }
        const double count = VoxelGrid::countFor(o.bounds, voxel);
        if (count > double(o.maxVoxels)) {
            diag.error("/voxel_size", std::string(kOwner) + "voxel_size " + num(voxel) + " m over the bounds gives " + num(count) +
                                          " voxels, more than max_voxels " + std::to_string(o.maxVoxels) +
                                          "; raise voxel_size or max_voxels");
            return nullptr;
        }
    }
    if (!ok) return nullptr;
    return std::make_unique<MedialAxisSampler>(model, o);
}

}  // namespace protoplan::plugins::sampler_medial_axis
