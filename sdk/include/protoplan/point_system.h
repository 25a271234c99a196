#pragma once

/// @file
/// The point system of SPEC §1 (Garber & Lin §4.2.4): hard constraints between bodies are
/// written as constraints between points. Every body that carries points gets a *rigid
/// structure* — four affinely independent points held by six distance constraints — and every
/// point attached to the body is tied to those four by distance constraints. Point constraints
/// (distances, planar angles, the joints built from them) move points; afterwards each body's
/// pose is read back from its structure by a best-fit rigid transform.
///
/// One PointSystem per run, owned by the host, built before the first step from the points the
/// point-level hard constraints register (HardConstraint::registerPoints). Positions are world
/// coordinates in metres. Not thread-safe.
///
/// Who calls what: point-level constraints add their points in registerPoints() (addPoint())
/// and move them in project() (projectDistance() or position()); the solver places the points
/// from the bodies, sweeps the structures and reads the bodies back. Point indices are stable
/// for the run. Indices and bodies are not range-checked: a bad one is undefined behaviour.

#include "protoplan/geometry.h"
#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"

#include <array>
#include <vector>

namespace protoplan::sdk {

/// A point fixed in the world (`body` = -1, `local` in world coordinates) or in a body's mesh
/// frame.
struct PointAnchor {
    int body = -1;              ///< index into SceneModel::bodies, -1: the world
    Vec3 local = Vec3::Zero();  ///< m, in the body's mesh frame (world coordinates for -1)
};

/// The run's points, the rigid structures of the bodies that carry points and the distance
/// constraints that hold them; see the file comment.
class PointSystem {
public:
    /// An empty system over `model` (which must outlive it). The host builds one per run, after
    /// the start check, and passes it to every hard constraint's registerPoints().
    explicit PointSystem(const SceneModel& model) : model_(&model), structureOfBody_(model.bodies.size(), -1) {}

    /// Adds a point and returns its index. A body point ties the body into the system (its
    /// structure is created on first use: four more points and six distance constraints, then
    /// four constraints tying the new point to them). The point starts where the anchor is at
    /// the body's initial pose; it has the weight of its body (see weight()).
    int addPoint(const PointAnchor& anchor);

    /// Number of points (structure points included).
    std::size_t size() const { return positions_.size(); }
    /// True when no point was added (no point-level constraint in the run).
    bool empty() const { return positions_.empty(); }
    /// Where point `i` is anchored.
    const PointAnchor& anchor(int i) const { return anchors_[i]; }
    /// Point `i`'s current world position, m, for a constraint's own projection (set it to
    /// move the point; weight 0 points should be left where they are):
    Vec3& position(int i) { return positions_[i]; }
    const Vec3& position(int i) const { return positions_[i]; }
    /// 1 for points that may move (on robot bodies), 0 for points that cannot (world points,
    /// points on kinematic obstacles).
    double weight(int i) const { return weights_[i]; }

    /// Places every point from the body poses in `state` (world points at their anchors):
    /// structures and attachments are then exactly satisfied.
    void placeFromBodies(const RunState& state);

    /// Moves points i and j along the line between them to distance `d`: half the error each,
    /// or all of it on the one that can move. Returns the residual |(|p_i - p_j|) - d| before.
    double projectDistance(int i, int j, double d);
    /// Successive over-relaxation of projectDistance(): each correction is multiplied by
    /// `omega` in [1, 2) (1: plain Gauss-Seidel; the range is not checked). Set by the solver
    /// at the start of every relaxation.
    void setRelaxation(double omega) { relaxation_ = omega; }
    /// The factor projectDistance() applies (1 until setRelaxation() is called).
    double relaxation() const { return relaxation_; }
    /// |(|p_i - p_j|) - d| at the current positions, m; moves nothing.
    double distanceResidual(int i, int j, double d) const;

    /// One Gauss-Seidel sweep over the structure and attachment distance constraints.
    void projectStructures();
    /// Sum of their residuals, m.
    double structureResidual() const;
    /// Number of structure and attachment distance constraints (6 per structure, 4 per
    /// attached point).
    std::size_t structureConstraintCount() const { return links_.size(); }

    /// Reads the pose of every robot body with a structure back from its four points (best
    /// fit, Kabsch). A body whose pose this changes gets the velocity of its motion over the
    /// step, (pose - previous pose) / h, as in position-based dynamics: a body held against a
    /// force by its joints then has no velocity. Bodies the read-back leaves where they were
    /// keep their velocity.
    void updateBodies(RunState& state, const RunState& previous, double h) const;

    /// Bodies that carry a structure, in the order their structures were created.
    std::vector<int> structuredBodies() const;

private:
    int structureFor(int body);
    struct Link {
        int a, b;
        double d;
    };
    struct Structure {
        int body;
        int first;  ///< index of its first point; the four are consecutive
        std::array<Vec3, 4> local;
    };
    const SceneModel* model_;
    std::vector<PointAnchor> anchors_;
    std::vector<Vec3> positions_;
    std::vector<double> weights_;
    std::vector<Structure> structures_;
    std::vector<int> structureOfBody_;
    std::vector<Link> links_;
    double relaxation_ = 1.0;
};

}  // namespace protoplan::sdk
