#include "hps/chaos/basis_samples.hpp"

#include <algorithm>
#include <string>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/orthonormal_polynomials.hpp"
#include "hps/simd_clones.hpp"

// This file is compiled with -ffp-contract=off (engine/chaos/CMakeLists.txt):
// a fused multiply-add rounds once where a multiply and an add round twice,
// so contracting on the CPUs that have one would change the bits.

namespace hps::chaos {
namespace {

using Index = Eigen::Index;

// A tile of 16 samples (contiguous in Φ's columns and in the values'
// columns) by 4 outputs keeps its 64 sums in vector registers while k runs;
// Φ's tile, 16 · terms doubles, stays in the L1 cache across the outputs.
// The vectors run across samples, so each lane is one entry's own sum.
using Lanes = double __attribute__((vector_size(64)));  // 8 samples
constexpr int kLanes = 8, kTileSamples = 2 * kLanes, kTileOutputs = 4;

#define HPS_LOAD(v, p) __builtin_memcpy(&(v), (p), sizeof(Lanes))
#define HPS_STORE(p, v) __builtin_memcpy((p), &(v), sizeof(Lanes))

// values(s, j) = Σ_k phi[k · phi_stride + s] · c[j · c_stride + k].
HPS_SIMD_CLONES
void product(const double* __restrict phi, Index phi_stride, const double* __restrict c, Index c_stride,
             double* __restrict values, Index values_stride, Index samples, Index terms, Index outputs) {
  Index s0 = 0;
  for (; s0 + kTileSamples <= samples; s0 += kTileSamples) {
    Index j0 = 0;
    for (; j0 + kTileOutputs <= outputs; j0 += kTileOutputs) {
      Lanes sum[kTileOutputs][2] = {};
      const double* ck = c + j0 * c_stride;
      for (Index k = 0; k < terms; ++k) {
        Lanes p0, p1;
        HPS_LOAD(p0, phi + k * phi_stride + s0);
        HPS_LOAD(p1, phi + k * phi_stride + s0 + kLanes);
        for (int j = 0; j < kTileOutputs; ++j) {
          const double ckj = ck[j * c_stride + k];
          sum[j][0] += p0 * ckj;
          sum[j][1] += p1 * ckj;
        }
      }
      for (int j = 0; j < kTileOutputs; ++j) {
        HPS_STORE(values + (j0 + j) * values_stride + s0, sum[j][0]);
        HPS_STORE(values + (j0 + j) * values_stride + s0 + kLanes, sum[j][1]);
      }
    }
    for (; j0 < outputs; ++j0) {
      Lanes sum0 = {}, sum1 = {};
      for (Index k = 0; k < terms; ++k) {
        const double ckj = c[j0 * c_stride + k];
        Lanes p0, p1;
        HPS_LOAD(p0, phi + k * phi_stride + s0);
        HPS_LOAD(p1, phi + k * phi_stride + s0 + kLanes);
        sum0 += p0 * ckj;
        sum1 += p1 * ckj;
      }
      HPS_STORE(values + j0 * values_stride + s0, sum0);
      HPS_STORE(values + j0 * values_stride + s0 + kLanes, sum1);
    }
  }
  for (; s0 < samples; ++s0) {
    for (Index j = 0; j < outputs; ++j) {
      double sum = 0;
      for (Index k = 0; k < terms; ++k) sum += phi[k * phi_stride + s0] * c[j * c_stride + k];
      values[j * values_stride + s0] = sum;
    }
  }
}

// tile[k · 16 + s] = Φ_k at the block's sample s: 1 · u_0 · u_1 · …, in
// PolynomialBasis::evaluate's order, so the same bits. A dimension at
// degree 0 contributes the factor 1 exactly (orthonormal_values), which
// leaves a product's bits alone, so only a term's other dimensions are
// multiplied: rows[start[k]], …, rows[start[k + 1] − 1], the block rows of
// term k's nonzero degrees in dimension order. n ≤ 16 samples are valid.
HPS_SIMD_CLONES
void build_tile(const double* __restrict block, const int* __restrict start, const int* __restrict rows, Index terms,
                Index n, double* __restrict tile) {
  if (n == kTileSamples) {
    for (Index k = 0; k < terms; ++k) {
      Lanes r0 = {}, r1 = {};
      r0 += 1.0;
      r1 += 1.0;
      for (int i = start[k]; i < start[k + 1]; ++i) {
        const double* u = block + rows[i] * kTileSamples;
        Lanes u0, u1;
        HPS_LOAD(u0, u);
        HPS_LOAD(u1, u + kLanes);
        r0 *= u0;
        r1 *= u1;
      }
      HPS_STORE(tile + k * kTileSamples, r0);
      HPS_STORE(tile + k * kTileSamples + kLanes, r1);
    }
    return;
  }
  for (Index k = 0; k < terms; ++k) {
    for (Index s = 0; s < n; ++s) {
      double value = 1.0;
      for (int i = start[k]; i < start[k + 1]; ++i) value *= block[rows[i] * kTileSamples + s];
      tile[k * kTileSamples + s] = value;
    }
  }
}

void check_product_shapes(const char* where, Index phi_rows, Index terms, const Eigen::Ref<const Eigen::MatrixXd>& c,
                          const Eigen::Ref<Eigen::MatrixXd>& values) {
  if (c.rows() != terms) detail::throw_invalid(where, "c.rows()", "equal to the terms " + std::to_string(terms), c.rows());
  if (values.rows() != phi_rows)
    detail::throw_invalid(where, "values.rows()", "equal to the samples " + std::to_string(phi_rows), values.rows());
  if (values.cols() != c.cols())
    detail::throw_invalid(where, "values.cols()", "equal to c.cols() = " + std::to_string(c.cols()), values.cols());
}

}  // namespace

BasisSamples::BasisSamples(const PolynomialBasis& basis, Eigen::Index samples) : basis_(basis), samples_(samples) {
  for (int d = 0; d < basis.dim(); ++d) {
    max_degree_.push_back(basis.indices().max_degree(d));
    first_row_.push_back(rows_);
    rows_ += max_degree_.back() + 1;
  }
  const Index tiles = (samples + kTileSamples - 1) / kTileSamples;
  blocks_ = HugePageBuffer(static_cast<std::size_t>(tiles * rows_ * kTileSamples));  // uninitialized
  const MultiIndexSet::IndexMatrix& alpha = basis.indices().indices();
  term_start_.push_back(0);
  for (Index k = 0; k < alpha.rows(); ++k) {
    for (int d = 0; d < basis.dim(); ++d) {
      if (alpha(k, d) > 0) term_rows_.push_back(first_row_[static_cast<std::size_t>(d)] + alpha(k, d));
    }
    term_start_.push_back(static_cast<int>(term_rows_.size()));
  }
}

void BasisSamples::set_samples(Eigen::Index first, const Eigen::Ref<const Eigen::MatrixXd>& xi) {
  if (xi.rows() != basis_.dim())
    detail::throw_invalid("BasisSamples::set_samples", "xi.rows()", "equal to dim() = " + std::to_string(basis_.dim()),
                          xi.rows());
  if (first < 0 || first + xi.cols() > samples_)
    detail::throw_invalid("BasisSamples::set_samples", "first + xi.cols()",
                          "within the " + std::to_string(samples_) + " samples", first + xi.cols());
  Eigen::VectorXd values;
  for (int d = 0; d < basis_.dim(); ++d) {
    const auto du = static_cast<std::size_t>(d);
    values.resize(max_degree_[du] + 1);
    for (Index i = 0; i < xi.cols(); ++i) {
      const Index s = first + i;
      orthonormal_values(basis_.germs()[du], xi(d, i), max_degree_[du], values);
      double* block = blocks_.data() + (s / kTileSamples) * rows_ * kTileSamples + s % kTileSamples;
      for (int j = 0; j <= max_degree_[du]; ++j) block[(first_row_[du] + j) * kTileSamples] = values(j);
    }
  }
}

void BasisSamples::evaluate(const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::Ref<Eigen::MatrixXd> values,
                            Workspace& workspace) const {
  check_product_shapes("BasisSamples::evaluate", samples_, basis_.size(), c, values);
  evaluate(0, c, values, workspace);
}

void BasisSamples::evaluate(Eigen::Index first, const Eigen::Ref<const Eigen::MatrixXd>& c,
                            Eigen::Ref<Eigen::MatrixXd> values, Workspace& workspace) const {
  if (first < 0 || first % kTileSamples != 0 || first + values.rows() > samples_)
    detail::throw_invalid("BasisSamples::evaluate", "first",
                          "a multiple of 16 with first + values.rows() within the " + std::to_string(samples_) + " samples",
                          first);
  const Index terms = basis_.size();
  check_product_shapes("BasisSamples::evaluate", values.rows(), terms, c, values);
  std::vector<double>& tile = workspace.tile;
  tile.resize(static_cast<std::size_t>(terms * kTileSamples));
  for (Index s0 = 0; s0 < values.rows(); s0 += kTileSamples) {
    const Index n = std::min<Index>(kTileSamples, values.rows() - s0);
    build_tile(blocks_.data() + ((first + s0) / kTileSamples) * rows_ * kTileSamples, term_start_.data(),
               term_rows_.data(), terms, n, tile.data());
    product(tile.data(), kTileSamples, c.data(), c.outerStride(), values.data() + s0, values.outerStride(), n, terms,
            c.cols());
  }
}

void BasisSamples::evaluate_terms(Eigen::Index first, const std::vector<int>& terms,
                                  const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::Ref<Eigen::MatrixXd> values,
                                  Workspace& workspace) const {
  if (first < 0 || first % kTileSamples != 0 || first + values.rows() > samples_)
    detail::throw_invalid("BasisSamples::evaluate_terms", "first",
                          "a multiple of 16 with first + values.rows() within the " + std::to_string(samples_) + " samples",
                          first);
  const auto count = static_cast<Index>(terms.size());
  check_product_shapes("BasisSamples::evaluate_terms", values.rows(), count, c, values);
  std::vector<int>& start = workspace.start;
  std::vector<int>& rows = workspace.rows;
  start.assign(1, 0);
  rows.clear();
  for (Index k = 0; k < count; ++k) {
    const int term = terms[static_cast<std::size_t>(k)];
    if (term < 0 || term >= basis_.size() || (k > 0 && term <= terms[static_cast<std::size_t>(k - 1)]))
      detail::throw_invalid("BasisSamples::evaluate_terms", "terms", "increasing rows of the basis", term);
    const auto u = static_cast<std::size_t>(term);
    rows.insert(rows.end(), term_rows_.begin() + term_start_[u], term_rows_.begin() + term_start_[u + 1]);
    start.push_back(static_cast<int>(rows.size()));
  }
  std::vector<double>& tile = workspace.tile;
  tile.resize(static_cast<std::size_t>(std::max<Index>(count, 1) * kTileSamples));
  for (Index s0 = 0; s0 < values.rows(); s0 += kTileSamples) {
    const Index n = std::min<Index>(kTileSamples, values.rows() - s0);
    build_tile(blocks_.data() + ((first + s0) / kTileSamples) * rows_ * kTileSamples, start.data(), rows.data(), count,
               n, tile.data());
    product(tile.data(), kTileSamples, c.data(), c.outerStride(), values.data() + s0, values.outerStride(), n, count,
            c.cols());
  }
}

void multiply_in_term_order(const Eigen::Ref<const Eigen::MatrixXd>& phi, const Eigen::Ref<const Eigen::MatrixXd>& c,
                            Eigen::Ref<Eigen::MatrixXd> values) {
  check_product_shapes("multiply_in_term_order", phi.rows(), phi.cols(), c, values);
  product(phi.data(), phi.outerStride(), c.data(), c.outerStride(), values.data(), values.outerStride(), phi.rows(),
          phi.cols(), c.cols());
}

}  // namespace hps::chaos
