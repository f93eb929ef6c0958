#include "hps/qp/working_set_kkt.hpp"

#include <algorithm>

namespace hps::qp::detail {

namespace {

// A pivot of S below this fraction of its diagonal entry means the row is
// (up to rounding) a combination of the rows before it: a singular working
// set, not merely an ill-conditioned one (those keep ~1e-8 and more).
constexpr double kDependentRow = 1e-12;

// From this many blocks on, S comes from A's coupling structure when the
// problem declares one. Below it the dense W Wᵀ costs about as much, and
// its sums keep their order (the paper's plants have 4 and 10 nodes).
constexpr std::size_t kCoupledRouteBlocks = 16;

}  // namespace

WorkingSetKkt::WorkingSetKkt(const QpDimensions& dims)
    : n_(dims.num_variables),
      me_(dims.num_equalities),
      mi_(dims.num_inequalities),
      coupled_route_(dims.row_block_size > 0 && dims.block_sizes.size() >= kCoupledRouteBlocks),
      blocks_(dims.num_variables, dims.block_sizes),  // without a hint H is one dense block
      schur_(dims.num_equalities + dims.num_inequalities, coupled_route_ ? 0 : dims.num_variables) {
  if (coupled_route_) {
    coupled_ = CoupledSchur(dims);
    int largest = 0;
    for (std::size_t k = 0; k < dims.block_sizes.size(); ++k) {
      block_of_.insert(block_of_.end(), dims.block_sizes[k], static_cast<int>(k));
      largest = std::max(largest, dims.block_sizes[k]);
    }
    unit_.setZero(largest);
    update_.setZero(me_ + mi_);
    factored_fixed_.setZero(n_);
    factored_rows_.setZero(mi_);
  }
  t_.setZero(n_);
  product_.setZero(me_ + mi_);
}

void WorkingSetKkt::multiply_hessian(const QpProblem& problem, const Eigen::VectorXd& x,
                                     Eigen::VectorXd& out) const {
  blocks_.multiply(problem.H, x, out);
}

namespace {

// K̃'s block: the fixed variables' rows and columns replaced by the identity.
auto identity_on_fixed(const Eigen::VectorXi& fixed) {
  return [&fixed](int o, auto block) {
    for (Eigen::Index i = 0; i < block.rows(); ++i) {
      if (fixed(o + i) == 0) continue;
      block.row(i).setZero();
      block.col(i).setZero();
      block(i, i) = 1.0;
    }
  };
}

}  // namespace

bool WorkingSetKkt::factor(const QpProblem& problem, const Eigen::VectorXi& fixed, const Eigen::VectorXi& row_active,
                           bool after_change) {
  if (coupled_route_ && after_change && factored_ && row_active == factored_rows_) {
    int changed = -1, changes = 0;
    for (int i = 0; i < n_; ++i)
      if ((fixed(i) != 0) != (factored_fixed_(i) != 0)) changed = i, ++changes;
    if (changes == 1 && update(problem, changed, fixed, row_active)) {
      factored_fixed_ = fixed;
      return true;
    }
  }
  factored_ = factor_anew(problem, fixed, row_active);
  if (factored_ && coupled_route_) {
    factored_fixed_ = fixed;
    factored_rows_ = row_active;
  }
  return factored_;
}

bool WorkingSetKkt::update(const QpProblem& problem, int i, const Eigen::VectorXi& fixed,
                           const Eigen::VectorXi& row_active) {
  // Fixing variable i of block j removes it from K̃_j, which takes
  // (M̃ K̃⁻¹ e_i)(M̃ K̃⁻¹ e_i)ᵀ / (K̃⁻¹)_ii off S: with q = L_j⁻¹ e_i, the
  // rank-one downdate by u = W_j q / ‖q‖ with the factor before the change;
  // freeing it adds the same term with the factor after it.
  const int j = block_of_[i], o = blocks_.offsets()[j], size = blocks_.sizes()[j];
  const bool fixing = fixed(i) != 0;
  if (!fixing) {
    if (!blocks_.factor_block(j, problem.H, identity_on_fixed(fixed))) return false;
    coupled_.refresh_block(j, problem, blocks_, fixed, row_active);
  }
  for (int c = 0; c < size; ++c) unit_(c) = c == i - o ? 1.0 : 0.0;
  kernels::forward_substitute(&blocks_.factors()(o, 0), blocks_.factors().outerStride(), &blocks_.inverse_diagonal()[o],
                              size, unit_.data());
  const double norm = unit_.head(size).norm();
  if (!(norm > 0.0)) return false;
  coupled_.block_product(j, unit_.data(), update_);
  update_ *= 1.0 / norm;
  if (!schur_.rank_one_update(update_, fixing ? -1.0 : 1.0, kDependentRow)) return false;
  if (fixing) {
    if (!blocks_.factor_block(j, problem.H, identity_on_fixed(fixed))) return false;
    coupled_.refresh_block(j, problem, blocks_, fixed, row_active);
  }
  return true;
}

bool WorkingSetKkt::factor_anew(const QpProblem& problem, const Eigen::VectorXi& fixed,
                                const Eigen::VectorXi& row_active) {
  const bool positive_definite = blocks_.factor(problem.H, identity_on_fixed(fixed));
  if (!positive_definite) return false;
  const int m = me_ + mi_;
  if (m == 0) return true;
  if (coupled_route_) {
    coupled_.form(problem, blocks_, fixed, row_active, schur_.formed_elsewhere());
    for (int j = 0; j < mi_; ++j)
      if (!row_active(j)) schur_.diagonal_shift()(me_ + j) = 1.0;
    return schur_.factor() && schur_.smallest_pivot_ratio() > kDependentRow;
  }
  Eigen::MatrixXd& W = schur_.w();
  // Column by column (a plain copy: the rows of A are W's first me_ of m).
  for (int k = 0; k < n_ && me_ > 0; ++k) std::copy_n(problem.A.col(k).data(), me_, W.col(k).data());
  for (int j = 0; j < mi_; ++j) {
    if (row_active(j))
      W.row(me_ + j) = problem.C.row(j);
    else
      W.row(me_ + j).setZero();
  }
  for (int i = 0; i < n_; ++i)
    if (fixed(i) != 0) W.col(i).setZero();
  // W = M̃ L⁻ᵀ.
  schur_.divide_by_block_factor(blocks_);
  schur_.form();
  for (int j = 0; j < mi_; ++j)
    if (!row_active(j)) schur_.diagonal_shift()(me_ + j) = 1.0;
  return schur_.factor() && schur_.smallest_pivot_ratio() > kDependentRow;
}

double WorkingSetKkt::solve(const Eigen::VectorXd& rx, const Eigen::VectorXd& rv, Eigen::VectorXd& x,
                            Eigen::VectorXd& v) {
  const int m = me_ + mi_;
  t_ = rx;
  blocks_.forward_substitute(t_);
  const double norm2 = t_.squaredNorm();
  if (m > 0 && coupled_route_) {
    // v = S⁻¹(W t − rv), t ← t − Wᵀ v, as SchurComplement::eliminate.
    coupled_.multiply(t_, product_.data());
    v = product_ - rv;
    schur_.solve_in_place(v.data());
    coupled_.subtract_transposed(v.data(), t_);
  } else if (m > 0) {
    v = rv;
    schur_.eliminate(t_, v);
  }
  blocks_.back_substitute(t_);
  x = t_;
  return norm2;
}

}  // namespace hps::qp::detail
