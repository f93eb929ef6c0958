#pragma once
// Primal-dual solution of a QP, also used to pass a warm start.

#include "hps/qp/qp_problem.hpp"

#include <Eigen/Core>

namespace hps::qp {

/// Sign convention (all inequality multipliers are ≥ 0):
///
///   H z + g + Aᵀ y + Cᵀ lambda − bound_lower + bound_upper = 0
///
/// i.e. the Lagrangian is ½zᵀHz + gᵀz + yᵀ(Az − b) + lambdaᵀ(Cz − d)
/// − bound_lowerᵀ(z − lower) + bound_upperᵀ(z − upper). The multiplier of
/// an absent (infinite) bound is 0.
///
/// After QpStatus::Infeasible, (y, lambda, bound_lower, bound_upper) is a
/// Farkas certificate scaled to max-norm 1: Aᵀy + Cᵀlambda − bound_lower +
/// bound_upper ≈ 0 with bᵀy + dᵀlambda − lowerᵀbound_lower +
/// upperᵀbound_upper < 0, and z is the last iterate. After
/// QpStatus::Unbounded, z is a direction of unbounded descent scaled to
/// max-norm 1 (Hz ≈ 0, Az ≈ 0, Cz ≤ 0, bounded sides respected, gᵀz < 0)
/// and the multipliers are zero.
struct QpSolution {
  Eigen::VectorXd z;            ///< n
  Eigen::VectorXd y;            ///< m_e, free
  Eigen::VectorXd lambda;       ///< m_i, ≥ 0
  Eigen::VectorXd bound_lower;  ///< n, ≥ 0
  Eigen::VectorXd bound_upper;  ///< n, ≥ 0

  QpSolution() = default;
  explicit QpSolution(const QpDimensions& dims) { resize(dims); }

  /// Sizes every member and sets it to zero.
  void resize(const QpDimensions& dims) {
    z.setZero(dims.num_variables);
    y.setZero(dims.num_equalities);
    lambda.setZero(dims.num_inequalities);
    bound_lower.setZero(dims.num_variables);
    bound_upper.setZero(dims.num_variables);
  }
};

}  // namespace hps::qp
