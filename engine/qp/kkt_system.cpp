#include "hps/qp/kkt_system.hpp"

#include <algorithm>
#include <cmath>

namespace hps::qp::detail {

KktSystem::KktSystem(const QpDimensions& dims)
    : n_(dims.num_variables),
      me_(dims.num_equalities),
      mi_(dims.num_inequalities),
      has_blocks_(!dims.block_sizes.empty()),
      ldlt_(dims.num_variables + dims.num_equalities + dims.num_inequalities) {
  const int m = me_ + mi_, p = mi_ + 2 * n_, nd = n_ + m;
  D_.setZero(p);
  D_inverse_.setZero(p);
  sigma_.setZero(n_);
  if (has_blocks_) {
    blocks_ = BlockCholesky(n_, dims.block_sizes);
    schur_ = SchurComplement(m, n_);
    t_.setZero(n_);
    v_.setZero(m);
  }
  dense_.setZero(nd, nd);
  rhs_dense_.setZero(nd);
  sol_dense_.setZero(nd);
  for (Eigen::VectorXd* v : {&ex_, &cx_, &px_, &hx_}) v->setZero(n_);
  for (Eigen::VectorXd* v : {&ey_, &cy_}) v->setZero(me_);
  for (Eigen::VectorXd* v : {&ew_, &cw_, &pw_}) v->setZero(p);
}

void KktSystem::multiply_hessian(const QpProblem& problem, bool use_blocks,
                                 const Eigen::VectorXd& x, Eigen::VectorXd& out) const {
  if (use_blocks) {
    blocks_.multiply(problem.H, x, out);
  } else {
    out.noalias() = problem.H * x;
  }
}

bool KktSystem::factor(const QpProblem& problem, const InequalityRows& rows,
                       const Eigen::VectorXd& D, bool use_blocks, double rho, double delta) {
  problem_ = &problem;
  rows_ = &rows;
  use_blocks_ = use_blocks && has_blocks_;
  const int p = rows.size(), m = me_ + mi_;
  D_.head(p) = D.head(p);
  D_inverse_.head(p) = D_.head(p).cwiseInverse();

  sigma_.setConstant(rho);
  for (int k = 0; k < rows.num_lower(); ++k)
    sigma_[rows.lower_variable(k)] += D_inverse_[rows.lower_offset() + k];
  for (int k = 0; k < rows.num_upper(); ++k)
    sigma_[rows.upper_variable(k)] += D_inverse_[rows.upper_offset() + k];

  if (!use_blocks_) {
    dense_.topLeftCorner(n_, n_) = problem.H;
    dense_.diagonal().head(n_) += sigma_;
    if (me_ > 0) dense_.block(n_, 0, me_, n_) = problem.A;
    if (mi_ > 0) dense_.block(n_ + me_, 0, mi_, n_) = problem.C;
    if (m > 0) {
      dense_.bottomRightCorner(m, m).setZero();
      dense_.diagonal().segment(n_, me_).setConstant(-delta);
      dense_.diagonal().tail(mi_) = -D_.head(mi_);
    }
    ldlt_.compute(dense_);
    if (ldlt_.info() != Eigen::Success) return false;
    // Quasi-definite: exactly n positive pivots, else K is not positive definite.
    const auto& pivots = ldlt_.vectorD();
    int positive = 0;
    for (Eigen::Index i = 0; i < pivots.size(); ++i) positive += pivots[i] > 0.0 ? 1 : 0;
    return positive == n_ && pivots.allFinite();
  }

  const bool positive_definite =
      blocks_.factor(problem.H, [&](int o, auto block) { block.diagonal() += sigma_.segment(o, block.rows()); });
  if (!positive_definite) return false;
  if (m == 0) return true;
  // W = M L⁻ᵀ (m × n, so that each row of L⁻¹Mᵀ is a contiguous column here):
  // per block, column i of W becomes (W_i − Σ_{k<i} L_ik W_k) / L_ii.
  Eigen::MatrixXd& W = schur_.w();
  if (me_ > 0) W.topRows(me_) = problem.A;
  if (mi_ > 0) W.bottomRows(mi_) = problem.C;
  schur_.divide_by_block_factor(blocks_);
  schur_.form();
  schur_.diagonal_shift().head(me_).setConstant(delta);
  schur_.diagonal_shift().tail(mi_) = D_.head(mi_);
  return schur_.factor();
}

void KktSystem::solve_regularized(const Eigen::VectorXd& rx, const Eigen::VectorXd& ry,
                                  const Eigen::VectorXd& rw, Eigen::VectorXd& x,
                                  Eigen::VectorXd& y, Eigen::VectorXd& w) {
  const InequalityRows& rows = *rows_;
  const int lo = rows.lower_offset(), up = rows.upper_offset(), m = me_ + mi_;
  // Eliminate the bound rows: rhs of the reduced x-row.
  Eigen::VectorXd& phat = use_blocks_ ? t_ : hx_;
  phat = rx.head(n_);
  for (int k = 0; k < rows.num_lower(); ++k)
    phat[rows.lower_variable(k)] -= rw[lo + k] * D_inverse_[lo + k];
  for (int k = 0; k < rows.num_upper(); ++k)
    phat[rows.upper_variable(k)] += rw[up + k] * D_inverse_[up + k];

  if (use_blocks_) {
    blocks_.forward_substitute(t_);
    if (m > 0) {
      v_.head(me_) = ry.head(me_);
      v_.tail(mi_) = rw.head(mi_);
      schur_.eliminate(t_, v_);
    }
    blocks_.back_substitute(t_);
    x.head(n_) = t_;
    if (me_ > 0) y.head(me_) = v_.head(me_);
    if (mi_ > 0) w.head(mi_) = v_.tail(mi_);
  } else {
    rhs_dense_.head(n_) = phat;
    if (me_ > 0) rhs_dense_.segment(n_, me_) = ry.head(me_);
    if (mi_ > 0) rhs_dense_.tail(mi_) = rw.head(mi_);
    sol_dense_ = ldlt_.solve(rhs_dense_);
    x.head(n_) = sol_dense_.head(n_);
    if (me_ > 0) y.head(me_) = sol_dense_.segment(n_, me_);
    if (mi_ > 0) w.head(mi_) = sol_dense_.tail(mi_);
  }
  // Back out the bound multipliers from −x_i − D w = r (lower), x_i − D w = r (upper).
  for (int k = 0; k < rows.num_lower(); ++k)
    w[lo + k] = -(x[rows.lower_variable(k)] + rw[lo + k]) * D_inverse_[lo + k];
  for (int k = 0; k < rows.num_upper(); ++k)
    w[up + k] = (x[rows.upper_variable(k)] - rw[up + k]) * D_inverse_[up + k];
}

double KktSystem::residual(const Eigen::VectorXd& rx, const Eigen::VectorXd& ry,
                           const Eigen::VectorXd& rw, const Eigen::VectorXd& x,
                           const Eigen::VectorXd& y, const Eigen::VectorXd& w) {
  const QpProblem& problem = *problem_;
  const int p = rows_->size();
  multiply_hessian(problem, use_blocks_, x, hx_);
  ex_ = rx.head(n_) - hx_;
  if (me_ > 0) ex_.noalias() -= problem.A.transpose() * y.head(me_);
  px_.setZero();
  rows_->multiply_transpose_add(problem, w, px_);
  ex_ -= px_;
  double norm = ex_.lpNorm<Eigen::Infinity>();
  if (me_ > 0) {
    ey_ = ry.head(me_);
    ey_.noalias() -= problem.A * x.head(n_);
    norm = std::max(norm, ey_.lpNorm<Eigen::Infinity>());
  }
  if (p > 0) {
    rows_->multiply(problem, x, pw_);
    ew_.head(p) = rw.head(p) - pw_.head(p) + D_.head(p).cwiseProduct(w.head(p));
    norm = std::max(norm, ew_.head(p).lpNorm<Eigen::Infinity>());
  }
  return norm;
}

int KktSystem::solve(const Eigen::VectorXd& rx, const Eigen::VectorXd& ry,
                     const Eigen::VectorXd& rw, Eigen::VectorXd& x, Eigen::VectorXd& y,
                     Eigen::VectorXd& w, int max_refinement) {
  const int p = rows_->size();
  solve_regularized(rx, ry, rw, x, y, w);
  if (max_refinement <= 0) return 0;
  double scale = rx.head(n_).lpNorm<Eigen::Infinity>();
  if (me_ > 0) scale = std::max(scale, ry.head(me_).lpNorm<Eigen::Infinity>());
  if (p > 0) scale = std::max(scale, rw.head(p).lpNorm<Eigen::Infinity>());
  const double target = 1e-15 + refinement_tolerance_ * scale;
  // Each step: residual of the exact system, then a correction from the
  // regularized factorization. The last correction is not checked: the
  // interior-point iteration recomputes its true residuals anyway.
  int steps = 0;
  while (steps < max_refinement && residual(rx, ry, rw, x, y, w) > target) {
    solve_regularized(ex_, ey_, ew_, cx_, cy_, cw_);
    x.head(n_) += cx_;
    if (me_ > 0) y.head(me_) += cy_;
    if (p > 0) w.head(p) += cw_.head(p);
    ++steps;
  }
  return steps;
}

}  // namespace hps::qp::detail
