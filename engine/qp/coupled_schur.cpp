#include "hps/qp/coupled_schur.hpp"

#include "hps/qp/block_kernels.hpp"
#include "hps/qp/dense_product.hpp"
#include "hps/qp/simd_lanes.hpp"
#include "hps/simd_clones.hpp"

namespace hps::qp::detail {

namespace {

// G(i, j) = Σ_k T(i, k) D(j, k) for i ≥ j (T, D: N × N, column-major),
// summed in ascending k: tiles of Rows rows (up to eight) by Columns
// columns of G in registers over the whole sum, as the dense route's Gram.
template <int Rows, int Columns>
[[gnu::always_inline]] inline void product_tile(const double* t, Eigen::Index ldt, const double* d, Eigen::Index ldd,
                                                int n, int i, int j, double* g, Eigen::Index ldg) {
  Lanes<Rows> sum[Columns] = {};
  for (int k = 0; k < n; ++k) {
    const Lanes<Rows> rows = lanes<Rows>(t + i + k * ldt);
    const double* column = d + k * ldd;
    for (int c = 0; c < Columns; ++c) sum[c] += rows * column[j + c];
  }
  for (int c = 0; c < Columns; ++c) lanes<Rows>(g + i + (j + c) * ldg) = sum[c];
}

// Columns j to j + Columns − 1 of G from row j down (the tiles at row j also
// write entries above the diagonal: unused).
template <int Columns>
[[gnu::always_inline]] inline void product_columns(const double* t, Eigen::Index ldt, const double* d,
                                                   Eigen::Index ldd, int n, int j, double* g, Eigen::Index ldg) {
  const int i = by_tiles(j, n, [&](auto rows, int row) __attribute__((always_inline)) {
    product_tile<rows(), Columns>(t, ldt, d, ldd, n, row, j, g, ldg);
  });
  if (i < n) {  // an odd row left below the tiles
    double sum[Columns] = {};
    for (int k = 0; k < n; ++k)
      for (int c = 0; c < Columns; ++c) sum[c] += t[i + k * ldt] * d[j + c + k * ldd];
    for (int c = 0; c < Columns; ++c) g[i + (j + c) * ldg] = sum[c];
  }
}

HPS_SIMD_CLONES void lower_product(const double* t, Eigen::Index ldt, const double* d, Eigen::Index ldd, int n,
                                   double* g, Eigen::Index ldg) {
  int j = 0;
  for (; j + 3 < n; j += 4) product_columns<4>(t, ldt, d, ldd, n, j, g, ldg);
  if (j + 1 < n) product_columns<2>(t, ldt, d, ldd, n, j, g, ldg), j += 2;
  if (j < n) {
    double sum = 0.0;
    for (int k = 0; k < n; ++k) sum += t[j + k * ldt] * d[j + k * ldd];
    g[j + j * ldg] = sum;
  }
}

// Σ_c a(row, c) b(row', c) over `size` columns of two r-row panels.
double row_dot(const Eigen::MatrixXd& a, int row_a, const Eigen::MatrixXd& b, int row_b, int offset, int size) {
  double sum = 0.0;
  for (int c = 0; c < size; ++c) sum += a(row_a, offset + c) * b(row_b, offset + c);
  return sum;
}

}  // namespace

CoupledSchur::CoupledSchur(const QpDimensions& dims)
    : n_(dims.num_variables),
      me_(dims.num_equalities),
      mi_(dims.num_inequalities),
      r_(dims.row_block_size),
      nodes_(static_cast<int>(dims.block_sizes.size())),
      sizes_(dims.block_sizes) {
  int offset = 0;
  for (const int size : sizes_) {
    offsets_.push_back(offset);
    coupled_.push_back(size >= r_ ? 1 : 0);
    offset += size;
  }
  d_.setZero(nodes_, nodes_);
  dt_.setZero(nodes_, nodes_);
  x_.setZero(r_, n_);
  y_.setZero(r_, n_);
  wc_.setZero(mi_, n_);
  p_.setZero(nodes_, r_ * r_);
  q_.setZero(nodes_, r_ * r_);
  rr_.setZero(nodes_, r_ * r_);
  weighted_.setZero(nodes_, nodes_);
  gram_.setZero(nodes_, nodes_ * r_ * (r_ + 1) / 2);
  node_.setZero(nodes_, r_);
  coupled_part_.setZero(nodes_, r_);
  column_.setZero(nodes_);
  node_column_.setZero(nodes_);
}

void CoupledSchur::form(const QpProblem& problem, const BlockCholesky& factor, const Eigen::VectorXi& fixed,
                        const Eigen::VectorXi& row_active, Eigen::MatrixXd& s) {
  const int r = r_, nodes = nodes_;
  const Eigen::MatrixXd& a = problem.A;
  for (int j = 0; j < nodes; ++j) {
    double* column = d_.col(j).data();
    if (!coupled_[j]) {
      for (int k = 0; k < nodes; ++k) column[k] = 0.0;
      continue;
    }
    const double* source = a.col(offsets_[j]).data();
    for (int k = 0; k < nodes; ++k) column[k] = source[k * r];
    column[j] = 0.0;
  }
  dt_ = d_.transpose();

  for (int j = 0; j < nodes; ++j) {
    const int o = offsets_[j], size = sizes_[j];
    refresh_block(j, problem, factor, fixed, row_active);
    for (int b = 0; b < r; ++b) {
      for (int i = 0; i < r; ++i) {
        p_(j, i * r + b) = row_dot(x_, i, x_, b, o, size);
        q_(j, i * r + b) = row_dot(x_, i, y_, b, o, size);
        rr_(j, i * r + b) = row_dot(y_, i, y_, b, o, size);
      }
    }
  }

  // Σ_j D_kj D_lj P_j(a, b) for each pair a ≥ b.
  int pair = 0;
  for (int b = 0; b < r; ++b) {
    for (int i = b; i < r; ++i, ++pair) {
      const double* weights = p_.col(i * r + b).data();
      for (int j = 0; j < nodes; ++j) {
        const double weight = weights[j];
        const double* from = d_.col(j).data();
        double* to = weighted_.col(j).data();
        for (int k = 0; k < nodes; ++k) to[k] = from[k] * weight;
      }
      lower_product(weighted_.data(), weighted_.outerStride(), d_.data(), d_.outerStride(), nodes,
                    &gram_(0, pair * nodes), gram_.outerStride());
    }
  }
  auto pair_index = [r](int i, int b) {  // i ≥ b, in the order of the loop above
    return b * r - b * (b - 1) / 2 + (i - b);
  };
  // Column (l, b) of S, rows (k, i) from the diagonal down: k ≥ l, and
  // i ≥ b in the diagonal block (D_ll = 0 there).
  const Eigen::Index lds = s.outerStride();
  for (int l = 0; l < nodes; ++l) {
    const double* dl = d_.col(l).data();   // D_kl over k
    const double* dtl = dt_.col(l).data();  // D_lk over k
    for (int b = 0; b < r; ++b) {
      double* target = s.data() + (l * r + b) * lds;
      for (int i = 0; i < r; ++i) {
        const double* gram = gram_.col((i >= b ? pair_index(i, b) : pair_index(b, i)) * nodes + l).data();
        const double ql = q_(l, i * r + b);
        const double* qk = q_.col(b * r + i).data();  // Q_k(b, i) over k
        for (int k = i >= b ? l : l + 1; k < nodes; ++k) target[k * r + i] = gram[k] + dl[k] * ql + dtl[k] * qk[k];
        if (i >= b) target[l * r + i] += rr_(l, i * r + b);
      }
    }
  }

  // The C rows: W_c Wᵀ = Σ_j D_kj (W_c,j X_jᵀ) + W_c,k Y_kᵀ, and W_c W_cᵀ.
  for (int c = 0; c < mi_; ++c) {
    for (int j = 0; j < nodes; ++j) {
      for (int i = 0; i < r; ++i) {
        node_(j, i) = row_dot(wc_, c, x_, i, offsets_[j], sizes_[j]);
        coupled_part_(j, i) = row_dot(wc_, c, y_, i, offsets_[j], sizes_[j]);
      }
    }
    for (int i = 0; i < r; ++i) {
      node_column_ = node_.col(i);
      detail::multiply(d_, node_column_, column_);
      for (int k = 0; k < nodes; ++k) s(me_ + c, k * r + i) = column_(k) + coupled_part_(k, i);
    }
    for (int other = 0; other <= c; ++other) s(me_ + c, me_ + other) = wc_.row(c).dot(wc_.row(other));
  }
}

void CoupledSchur::refresh_block(int j, const QpProblem& problem, const BlockCholesky& factor,
                                 const Eigen::VectorXi& fixed, const Eigen::VectorXi& row_active) {
  // The working set's rows in block j, then ← · L_j⁻ᵀ.
  const int r = r_, o = offsets_[j], size = sizes_[j];
  const Eigen::MatrixXd& a = problem.A;
  for (int c = 0; c < size; ++c) {
    const bool free = fixed(o + c) == 0;
    for (int i = 0; i < r; ++i) {
      x_(i, o + c) = free && coupled_[j] && c == i ? 1.0 : 0.0;
      y_(i, o + c) = free ? a(j * r + i, o + c) : 0.0;
    }
    for (int i = 0; i < mi_; ++i) wc_(i, o + c) = free && row_active(i) ? problem.C(i, o + c) : 0.0;
  }
  const Eigen::MatrixXd& factors = factor.factors();
  const Eigen::Index ldl = factors.outerStride();
  const double* l = &factors(o, 0);
  const double* inverse = &factor.inverse_diagonal()[o];
  kernels::right_solve_transposed(l, ldl, inverse, size, x_.col(o).data(), x_.outerStride(), r);
  kernels::right_solve_transposed(l, ldl, inverse, size, y_.col(o).data(), y_.outerStride(), r);
  if (mi_ > 0) kernels::right_solve_transposed(l, ldl, inverse, size, wc_.col(o).data(), wc_.outerStride(), mi_);
}

void CoupledSchur::block_product(int j, const double* q, Eigen::VectorXd& out) const {
  // W_kj q = D_kj X_j q + δ_kj Y_j q; the C rows W_c,j q.
  const int r = r_, o = offsets_[j], size = sizes_[j];
  for (int i = 0; i < r; ++i) {
    double xq = 0.0, yq = 0.0;
    for (int c = 0; c < size; ++c) {
      xq += x_(i, o + c) * q[c];
      yq += y_(i, o + c) * q[c];
    }
    for (int k = 0; k < nodes_; ++k) out(k * r + i) = d_(k, j) * xq;
    out(j * r + i) += yq;
  }
  for (int e = 0; e < mi_; ++e) {
    double sum = 0.0;
    for (int c = 0; c < size; ++c) sum += wc_(e, o + c) * q[c];
    out(me_ + e) = sum;
  }
}

void CoupledSchur::multiply_equalities(const QpProblem& problem, const Eigen::VectorXd& z, double* out) {
  const int r = r_, nodes = nodes_;
  const Eigen::MatrixXd& a = problem.A;
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < nodes; ++j) node_column_(j) = coupled_[j] ? z(offsets_[j] + i) : 0.0;
    detail::multiply(d_, node_column_, column_);
    for (int k = 0; k < nodes; ++k) out[k * r + i] = column_(k);
  }
  for (int k = 0; k < nodes; ++k) {
    const int o = offsets_[k];
    for (int c = 0; c < sizes_[k]; ++c) {
      const double zc = z(o + c);
      const double* column = a.col(o + c).data() + k * r;
      for (int i = 0; i < r; ++i) out[k * r + i] += column[i] * zc;
    }
  }
}

void CoupledSchur::add_transposed_equalities(const QpProblem& problem, const double* y, Eigen::VectorXd& out) {
  const int r = r_, nodes = nodes_;
  const Eigen::MatrixXd& a = problem.A;
  for (int i = 0; i < r; ++i) {
    for (int k = 0; k < nodes; ++k) node_column_(k) = y[k * r + i];
    detail::multiply(dt_, node_column_, column_);  // (Dᵀ y)_j, row i of each block
    node_.col(i) = column_;
  }
  for (int j = 0; j < nodes; ++j) {
    const int o = offsets_[j];
    for (int c = 0; c < sizes_[j]; ++c) {
      const double* column = a.col(o + c).data() + j * r;
      double sum = 0.0;
      for (int i = 0; i < r; ++i) sum += column[i] * y[j * r + i];
      if (coupled_[j] && c < r) sum += node_(j, c);
      out(o + c) += sum;
    }
  }
}

void CoupledSchur::multiply(const Eigen::VectorXd& t, double* out) {
  const int r = r_, nodes = nodes_;
  for (int j = 0; j < nodes; ++j) {
    const int o = offsets_[j], size = sizes_[j];
    for (int i = 0; i < r; ++i) {
      double xt = 0.0, yt = 0.0;
      for (int c = 0; c < size; ++c) {
        xt += x_(i, o + c) * t(o + c);
        yt += y_(i, o + c) * t(o + c);
      }
      node_(j, i) = xt;
      coupled_part_(j, i) = yt;
    }
  }
  for (int i = 0; i < r; ++i) {
    node_column_ = node_.col(i);
    detail::multiply(d_, node_column_, column_);
    for (int k = 0; k < nodes; ++k) out[k * r + i] = column_(k) + coupled_part_(k, i);
  }
  for (int c = 0; c < mi_; ++c) out[me_ + c] = wc_.row(c).dot(t);
}

void CoupledSchur::subtract_transposed(const double* v, Eigen::VectorXd& t) {
  const int r = r_, nodes = nodes_;
  for (int i = 0; i < r; ++i) {
    for (int k = 0; k < nodes; ++k) column_(k) = v[k * r + i];
    detail::multiply(dt_, column_, node_.col(i));  // (Dᵀ v)_j, row i of each block
  }
  for (int j = 0; j < nodes; ++j) {
    const int o = offsets_[j], size = sizes_[j];
    for (int c = 0; c < size; ++c) {
      double sum = 0.0;
      for (int i = 0; i < r; ++i) sum += x_(i, o + c) * node_(j, i) + y_(i, o + c) * v[j * r + i];
      for (int e = 0; e < mi_; ++e) sum += wc_(e, o + c) * v[me_ + e];
      t(o + c) -= sum;
    }
  }
}

}  // namespace hps::qp::detail
