#pragma once

// Featherstone's divide-and-conquer articulated-body forward dynamics (DCA) for a serial chain
// with a fixed base (SPEC §3). O(n) time.
//
// Spatial algebra: Featherstone's Plücker coordinates, every vector in the world frame at the
// world origin. Motion vector [w; v_O] (angular first; v_O = velocity of the body-fixed point at
// the origin), force vector [n_O; f]. Spatial acceleration is the time derivative of the spatial
// velocity (not the classical acceleration); gravity enters as the body force I [0; g].
//
// Assembly tree: leaves are bodies 0..n (body 0 = fixed base, body b = link b-1), internal nodes
// are joints; node over bodies [lo, hi] splits at the middle joint m = (lo+hi)/2 (dof m joins
// bodies m and m+1), so the root is the middle joint and the depth is ceil(log2(n+1)). A
// subassembly's handles are its end bodies lo (1) and hi (2); with f_k the external spatial force
// on handle k, its spatial accelerations are a_i = sum_k Phi_ik f_k + b_i (Phi = inverse
// articulated inertias and cross-coupling, b = bias accelerations).
// Bottom-up pass: Phi, b of every node. Top-down pass: from the root (no force on either end),
// each joint's constraint force and acceleration.

#include "chain_model.h"

#include <Eigen/Core>

#include <vector>

namespace protoplan::plugins::dynamics_articulated {

namespace spatial {
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
Eigen::Matrix3d skew(const Eigen::Vector3d& v);
Mat6 crm(const Vec6& v);  ///< motion cross product v x
Mat6 crf(const Vec6& v);  ///< force cross product v x* = -crm(v)^T
/// Spatial inertia at the origin of a body with mass m, world com c, world inertia Ic about c.
Mat6 inertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic);
/// Its inverse, in closed form.
Mat6 inverseInertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic);
}  // namespace spatial

class Dca {
public:
    struct Node {
        int left = -1, right = -1;  ///< children, -1 for a leaf
        int parent = -1;
        int joint = -1;             ///< dof index of the joint at this node, -1 for a leaf
        int lo = 0, hi = 0;         ///< bodies lo..hi; joints (dofs) lo..hi-1 lie in the subtree
        bool leaf() const { return left < 0; }
    };

    /// Throws std::invalid_argument unless model is a valid serial chain. Keeps a reference.
    explicit Dca(const ChainModel& model);

    const std::vector<Node>& nodes() const { return nodes_; }
    int root() const { return root_; }
    const ChainModel& model() const { return model_; }

    /// qddot for the given state and joint forces (gravity from the model).
    Eigen::VectorXd forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau);

    /// Same, with every node where rigid[node] != 0 (size nodes().size(), or empty = none) treated
    /// as one rigid body: all joints in it locked, qddot = 0 there, and the recursion does not
    /// descend into it (its composite inertia is summed from its bodies). The joints inside a
    /// rigid node must have qdot = 0. Result written into qddot (resized to dof()).
    void forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                         const std::vector<char>& rigid, Eigen::VectorXd& qddot);

private:
    struct Data {
        spatial::Mat6 P11, P12, P21, P22;  // Phi blocks
        spatial::Vec6 b1, b2;
        spatial::Mat6 K;                   // W^-1 - W^-1 S D^-1 S^T W^-1 (joint nodes)
        spatial::Vec6 WiS, g, beta;        // W^-1 S, constraint-force offset, relative bias
        double Dinv = 0;                   // D^-1 = (S^T W^-1 S)^-1
    };
    int build(int lo, int hi, int parent);
    void kinematics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot);
    void rigidBody(int node);
    void up(int node, const Eigen::VectorXd& tau, const std::vector<char>& rigid);
    void down(int node, const spatial::Vec6& f1, const spatial::Vec6& f2, const Eigen::VectorXd& tau,
              const std::vector<char>& rigid, Eigen::VectorXd& qddot);

    const ChainModel& model_;
    std::vector<Node> nodes_;
    int root_ = -1;
    std::vector<Data> data_;
    // per body (0 = base): world spatial inertia, its inverse, velocity; per dof: S, bias v x S qdot
    std::vector<spatial::Mat6> I_, Iinv_;
    std::vector<spatial::Vec6> v_, S_, c_;
    spatial::Vec6 ag_;  // [0; g]
};

}  // namespace protoplan::plugins::dynamics_articulated
