#pragma once

// Surface repulsion (soft; SPEC §1, Garber & Lin §5.3.1) of a robot from obstacles with
// threshold r and coefficient k. Quick reject when the robot's world box misses the obstacle's
// grown by r; otherwise every surface sample p of the robot inside the overlap of the two boxes,
// closer than r to the obstacle, is pushed along the obstacle's distance gradient with
// k a_p (1/d - 1/r): zero at d >= r, unbounded as d -> 0 (a_p is the sample's share of the
// robot's surface, so refining the samples does not change the total). Forces and torques about
// the centre of mass are summed. Distances come from a distance field of the obstacle in its own
// frame (computed once, cached on disk by mesh hash, moved with the obstacle), or from exact
// point-mesh queries. An articulated robot is repelled link by link: every body of the robot
// carries its own samples and gets its own forces.

#include "distance_field.h"
#include "protoplan/constraint.h"
#include "protoplan/util/mesh_query.h"

#include <memory>

namespace protoplan::plugins::constraints_standard {

struct RepulsionOptions {
    int robot = -1;
    std::vector<int> obstacles;  ///< body indices
    double threshold = 0.005;    ///< r, m
    double coefficient = 1.0;    ///< k, N/m
    double spacing = 0.002;      ///< between surface samples, m
    bool exact = false;          ///< exact point-mesh distances instead of the field
    double fieldCell = 0;        ///< m; 0 = auto
};

class SurfaceRepulsion final : public sdk::SoftConstraint {
public:
    SurfaceRepulsion(const sdk::SceneModel& model, double priority, const RepulsionOptions& o);
    std::string type() const override { return "surface_repulsion"; }
    std::string describe() const override;

    /// Force on one sample at distance d (the law, for tests and docs).
    static double magnitude(double k, double area, double d, double r);
    std::size_t sampleCount() const;
    /// Of the robot's first body (its only one when rigid).
    const SurfaceSamples& samples() const { return parts_.front().samples; }
    const std::vector<SampleCluster>& clusters() const { return parts_.front().clusters; }

protected:
    void computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) override;

private:
    struct Obstacle {
        int body;
        std::unique_ptr<DistanceField> field;  ///< null with method "exact": the collision world's point queries
        bool fromCache = false;
    };
    struct Part {
        int body;
        SurfaceSamples samples;  ///< ordered by cluster
        /// Samples in clusters with bounding spheres, so that a whole cluster farther than r is
        /// skipped with one distance lookup at its centre.
        std::vector<SampleCluster> clusters;
    };
    void repel(const Part& part, const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) const;
    const sdk::SceneModel& model_;
    RepulsionOptions o_;
    std::vector<Part> parts_;  ///< the robot's bodies with a surface
    std::vector<Obstacle> obstacles_;
};

class SurfaceRepulsionProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return false; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
