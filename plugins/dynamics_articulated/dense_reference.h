#pragma once

// Dense reference dynamics for tests (O(n^3)): classical-vector recursive Newton-Euler in world
// coordinates (no spatial algebra, independent of dca.h). Works for any tree ChainModel.
//   tau = M(q) qddot + C(q, qdot)   (C includes gravity)
// M column j = RNEA(q, 0, e_j) without gravity; qddot = M^-1 (tau - C) by LDLT.
// Free base (the BaseState overloads): a 6-DOF root joint with generalised velocity
// u = [w; v_o; qdot] (base angular velocity and velocity of its origin, world axes), so
// du/dt = [dw; a_o; qddot] with a_o the classical acceleration of the base origin, and
// generalised force [n_o; f; tau] (moment about the base origin and force on the base, world
// axes; joint forces). M is (6+n) x (6+n), built column by column the same way. The functions
// without a base state treat the base as the world (for a free-base model: base at rest at the
// world frame, and the base body is left out).

#include "chain_model.h"

#include <Eigen/Core>

#include <vector>

namespace protoplan::plugins::dynamics_articulated {

/// Inverse dynamics: joint forces/torques (N or N m) for the given motion.
Eigen::VectorXd inverseDynamics(const ChainModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                const Eigen::VectorXd& qddot, bool withGravity = true);
/// Joint-space mass matrix M(q), n x n, SPD.
Eigen::MatrixXd massMatrix(const ChainModel& model, const Eigen::VectorXd& q);
/// qddot = M^-1 (tau - C(q, qdot)).
Eigen::VectorXd denseForwardDynamics(const ChainModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                     const Eigen::VectorXd& tau);
/// Same with the joints where locked[i] != 0 held (qdot_i = qddot_i = 0 expected; their entries of
/// the result are 0): solves M_aa qddot_a = tau_a - C_a on the free joints only.
Eigen::VectorXd denseForwardDynamicsLocked(const ChainModel& model, const Eigen::VectorXd& q,
                                           const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                                           const std::vector<char>& locked);
/// Kinetic energy sum(1/2 m |v_c|^2 + 1/2 w^T I w), J.
double kineticEnergy(const ChainModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot);
/// Potential energy -sum m g . c (world com), J.
double potentialEnergy(const ChainModel& model, const Eigen::VectorXd& q);

/// Free base: generalised force [n_o; f; tau] (6+n) for the motion du/dt = acc (6+n).
Eigen::VectorXd inverseDynamics(const ChainModel& model, const BaseState& base, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& qdot, const Eigen::VectorXd& acc, bool withGravity = true);
/// Free base: mass matrix (6+n) x (6+n), SPD.
Eigen::MatrixXd massMatrix(const ChainModel& model, const Eigen::Isometry3d& basePose, const Eigen::VectorXd& q);
/// Free base: du/dt = M^-1 (force - C), force = [n_o; f; tau] (6+n).
Eigen::VectorXd denseForwardDynamics(const ChainModel& model, const BaseState& base, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& qdot, const Eigen::VectorXd& force);
/// Free base, joints with locked[i] != 0 held (the base stays free): entries 6 + i of the result are 0.
Eigen::VectorXd denseForwardDynamicsLocked(const ChainModel& model, const BaseState& base, const Eigen::VectorXd& q,
                                           const Eigen::VectorXd& qdot, const Eigen::VectorXd& force,
                                           const std::vector<char>& locked);
/// Free base: kinetic energy of the base body and the links, J.
double kineticEnergy(const ChainModel& model, const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot);
/// Free base: potential energy of the base body and the links, J.
double potentialEnergy(const ChainModel& model, const Eigen::Isometry3d& basePose, const Eigen::VectorXd& q);
/// Free base: time derivative of the total momentum [angular about the (fixed) point at the base
/// origin; linear] of base and links for the motion du/dt = acc, summed body by body
/// (sum m_b a_cb, sum (c_b - o) x m_b a_cb + I_b dw_b + w_b x I_b w_b), no gravity.
Eigen::Matrix<double, 6, 1> momentumRate(const ChainModel& model, const BaseState& base, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& qdot, const Eigen::VectorXd& acc);

}  // namespace protoplan::plugins::dynamics_articulated
