#include "hps/mpc/sqp/sqp_qp_polish.hpp"

#include <algorithm>
#include <cmath>

namespace hps::mpc {

QpPolish::QpPolish(const qp::QpDimensions& dims)
    : n_(dims.num_variables),
      me_(dims.num_equalities),
      mi_(dims.num_inequalities),
      kkt_(n_ + me_ + mi_, n_ + me_ + mi_),
      rhs_(n_ + me_ + mi_),
      x_(n_ + me_ + mi_),
      stationarity_(n_),
      lu_(n_ + me_ + mi_),
      fixed_(n_),
      row_active_(mi_) {}

bool QpPolish::polish(const qp::QpProblem& p, qp::QpSolution* solution, double tolerance) {
  qp::QpSolution& s = *solution;
  // The guess: active where the multiplier exceeds the slack (at an IPM
  // solution one of the two is ~0; in a degenerate pair both are, and then
  // either choice gives the same point).
  for (int i = 0; i < n_; ++i) {
    const double lower_slack = s.z(i) - p.lower(i), upper_slack = p.upper(i) - s.z(i);
    fixed_(i) = 0;
    if (std::isfinite(p.lower(i)) && s.bound_lower(i) > lower_slack) fixed_(i) = -1;
    if (std::isfinite(p.upper(i)) && s.bound_upper(i) > upper_slack && s.bound_upper(i) > s.bound_lower(i)) fixed_(i) = 1;
  }
  for (int j = 0; j < mi_; ++j) row_active_(j) = s.lambda(j) > p.d(j) - p.C.row(j).dot(s.z) ? 1 : 0;

  // Unknowns (z, y, λ). Free variable i: (Hz + Aᵀy + Cᵀλ)_i = −g_i; fixed:
  // z_i = its bound. Equalities: Az = b. Active rows: Cz = d; inactive: λ = 0.
  kkt_.setZero();
  kkt_.topLeftCorner(n_, n_) = p.H;
  kkt_.block(0, n_, n_, me_) = p.A.transpose();
  kkt_.block(0, n_ + me_, n_, mi_) = p.C.transpose();
  kkt_.block(n_, 0, me_, n_) = p.A;
  rhs_.head(n_) = -p.g;
  rhs_.segment(n_, me_) = p.b;
  for (int i = 0; i < n_; ++i) {
    if (fixed_(i) == 0) continue;
    kkt_.row(i).setZero();
    kkt_(i, i) = 1.0;
    rhs_(i) = fixed_(i) < 0 ? p.lower(i) : p.upper(i);
  }
  for (int j = 0; j < mi_; ++j) {
    const int r = n_ + me_ + j;
    if (row_active_(j)) {
      kkt_.block(r, 0, 1, n_) = p.C.row(j);
      rhs_(r) = p.d(j);
    } else {
      kkt_(r, r) = 1.0;
      rhs_(r) = 0.0;
    }
  }
  lu_.compute(kkt_);
  x_ = lu_.solve(rhs_);
  if (!x_.allFinite()) return false;

  // Checks: bounds and rows hold, multipliers have the right signs, and the
  // linear system was solved (a singular guess gives garbage, not NaN).
  const auto z = x_.head(n_);
  const auto y = x_.segment(n_, me_);
  const auto lambda = x_.segment(n_ + me_, mi_);
  stationarity_.noalias() = p.H * z;
  stationarity_ += p.g;
  stationarity_.noalias() += p.A.transpose() * y;
  stationarity_.noalias() += p.C.transpose() * lambda;
  const double dual_scale = std::max(1.0, p.g.lpNorm<Eigen::Infinity>());
  const double tol_dual = tolerance * dual_scale;
  for (int i = 0; i < n_; ++i) {
    const double bound_scale = tolerance * std::max(1.0, std::max(std::abs(p.lower(i)), std::abs(p.upper(i))));
    if (z(i) < p.lower(i) - bound_scale || z(i) > p.upper(i) + bound_scale) return false;
    // A fixed variable's bound multiplier is what stationarity leaves over.
    if (fixed_(i) < 0 && stationarity_(i) < -tol_dual) return false;
    if (fixed_(i) > 0 && stationarity_(i) > tol_dual) return false;
    if (fixed_(i) == 0 && std::abs(stationarity_(i)) > tol_dual) return false;
  }
  if (me_ > 0) {
    rhs_.segment(n_, me_).noalias() = p.A * z;
    if ((rhs_.segment(n_, me_) - p.b).lpNorm<Eigen::Infinity>() > tolerance * std::max(1.0, p.b.lpNorm<Eigen::Infinity>()))
      return false;
  }
  for (int j = 0; j < mi_; ++j) {
    if (p.C.row(j).dot(z) > p.d(j) + tolerance * std::max(1.0, std::abs(p.d(j)))) return false;
    if (lambda(j) < -tol_dual) return false;
  }

  for (int i = 0; i < n_; ++i) {
    s.z(i) = std::clamp(z(i), p.lower(i), p.upper(i));
    s.bound_lower(i) = fixed_(i) < 0 ? std::max(stationarity_(i), 0.0) : 0.0;
    s.bound_upper(i) = fixed_(i) > 0 ? std::max(-stationarity_(i), 0.0) : 0.0;
  }
  s.y = y;
  s.lambda = lambda.cwiseMax(0.0);
  return true;
}

}  // namespace hps::mpc
