#pragma once

// The "medial_axis" sampler (SPEC §4, Gayle et al. 2005): a guiding path along an approximate
// medial axis of the free workspace. The workspace box is voxelised; each voxel centre gets its
// exact distance to the obstacles (at their initial poses); the θ-simplified medial axis is read
// off that field; Dijkstra over the free voxels, cheap on the axis and dear off it, joins start
// and goal to the axis and follows it; the voxel path is smoothed (keeping clearance) and
// simplified. The path need not be collision-free for the robot: it is the middle of the
// passages, for a deformable robot that squeezes through them. Deterministic; no randomness.

#include "voxel_field.h"
#include "medial_path.h"

#include "protoplan/sampler.h"

namespace protoplan::plugins::sampler_medial_axis {

struct MedialAxisOptions {
    double voxelSize = 0;     ///< m; 0 = the box's longest side / 100
    sdk::Aabb bounds;         ///< empty = the scene's box grown by two voxels
    double clearance = 0;     ///< m: voxels closer than this to an obstacle are blocked
    double angle = 100 * M_PI / 180;  ///< θ, rad
    double offAxisPenalty = 10;
    double clearanceWeight = 0;
    int smoothingPasses = 5;
    bool simplify = true;
    double simplifyTolerance = 0;  ///< m; 0 = half a voxel
    std::int64_t maxVoxels = 4000000;
};

/// What the last plan() computed, for tests and the result message.
struct MedialAxisRun {
    VoxelGrid grid;
    std::int64_t evaluated = 0;    ///< voxels whose distance was computed
    std::int64_t settled = 0;      ///< voxels the search reached
    std::int64_t medial = 0;       ///< medial voxels found among those evaluated
    std::vector<sdk::Vec3> voxelPath;  ///< start, the voxel centres, goal
    std::vector<bool> voxelMedial;     ///< per voxelPath entry (false for start and goal)
    std::vector<sdk::Vec3> smoothed;   ///< voxelPath after smoothing
    double minClearance = 0;           ///< over the smoothed path's points, m
};

class MedialAxisSampler final : public sdk::Sampler {
public:
    MedialAxisSampler(const sdk::SceneModel& model, const MedialAxisOptions& o) : model_(model), o_(o) {}
protected:
    sdk::SamplerResult doPlan(sdk::SamplerQuery& query) override;
    /// The voxel budget (max_voxels) against the box the plan would voxelise.
    std::string doCheck(sdk::SamplerQuery& query) override;

public:
    const MedialAxisRun& lastRun() const { return run_; }

private:
    /// The box and voxel size a plan voxelises (the given bounds, or the obstacles' with start and
    /// goal, grown by two voxels); the reason when the voxel budget refuses it.
    std::string voxelBox(const sdk::Aabb& obstacleBounds, const sdk::Vec3& start, const sdk::Vec3& goal, sdk::Aabb& box,
                         double& voxel, bool& given) const;
    const sdk::SceneModel& model_;
    MedialAxisOptions o_;
    MedialAxisRun run_;
};

class MedialAxisSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                         sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::sampler_medial_axis
