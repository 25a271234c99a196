#pragma once

// Dense reference dynamics for tests (O(n^3)): classical-vector recursive Newton-Euler in world
// coordinates (no spatial algebra, independent of dca.h). Works for any tree ChainModel.
//   tau = M(q) qddot + C(q, qdot)   (C includes gravity)
// M column j = RNEA(q, 0, e_j) without gravity; qddot = M^-1 (tau - C) by LDLT.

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

}  // namespace protoplan::plugins::dynamics_articulated
