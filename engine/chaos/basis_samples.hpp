#pragma once

// The surrogate at many germ samples: values = Φ · C (samples × terms times
// terms × outputs), the cost of every quantile of a gPC result.
//
// Φ itself is never stored (8 · samples · terms bytes, 168 MB for 100,000
// samples of 210 terms): each dimension's univariate polynomials are
// tabulated at the samples, and Φ is rebuilt from them 16 samples at a time,
// in cache, as the product needs it. The product sums every entry in the
// same order with a separate multiply and add on every CPU (Eigen's order
// depends on its blocking and instruction set), so the values are the same
// bits whatever the machine, the tiling or the thread.

#include <Eigen/Core>
#include <vector>

#include "hps/chaos/polynomial_basis.hpp"
#include "hps/huge_page_buffer.hpp"

namespace hps::chaos {

class BasisSamples {
 public:
  // Scratch space for evaluate(): one tile of Φ. One per thread, reused.
  struct Workspace {
    std::vector<double> tile;
    std::vector<int> start, rows;  // evaluate_terms: the chosen terms' rows
  };

  // Room for `samples` germ samples of this basis (the basis must outlive it).
  BasisSamples(const PolynomialBasis& basis, Eigen::Index samples);

  Eigen::Index samples() const { return samples_; }
  const PolynomialBasis& basis() const { return basis_; }

  // Tabulates samples first, first + 1, … at the germ points xi.col(0),
  // xi.col(1), … (xi has dim rows). Calls for different samples may run at
  // once. Every sample must be set before evaluate(): the table starts
  // uninitialized, so that its pages are first touched here, on the threads
  // that fill it.
  void set_samples(Eigen::Index first, const Eigen::Ref<const Eigen::MatrixXd>& xi);

  // values(s, j) = Σ_k Φ_k(ξ_s) · c(k, j) for every sample s, summed over
  // k = 0, 1, … in that order, from 0, with a separate multiply and add
  // (never fused); Φ_k(ξ_s) is exactly what PolynomialBasis::evaluate gives.
  // c is terms × outputs, values samples × outputs. Runs on the widest
  // vector unit the CPU has (AVX-512, AVX2 or SSE2, chosen at load time).
  void evaluate(const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::Ref<Eigen::MatrixXd> values,
                Workspace& workspace) const;
  // The same for the samples first, first + 1, …, first + values.rows() − 1
  // only (first a multiple of 16, the tiles' size): calls for different
  // samples may run at once.
  void evaluate(Eigen::Index first, const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::Ref<Eigen::MatrixXd> values,
                Workspace& workspace) const;
  // The same sum over the terms listed only (increasing rows of the basis; c
  // has one row per listed term): where c is zero on every other term, the
  // values are those of evaluate() — the skipped products are ±0 — but for
  // the sign of an exact zero.
  void evaluate_terms(Eigen::Index first, const std::vector<int>& terms, const Eigen::Ref<const Eigen::MatrixXd>& c,
                      Eigen::Ref<Eigen::MatrixXd> values, Workspace& workspace) const;

 private:
  const PolynomialBasis& basis_;
  Eigen::Index samples_;
  std::vector<int> max_degree_;  // per dimension
  std::vector<int> first_row_;   // per dimension: its degree-0 row in a tile's block
  int rows_ = 0;                 // Σ (degree + 1)
  // Term k's nonzero degrees: the rows term_rows_[term_start_[k]], …,
  // term_rows_[term_start_[k + 1] − 1], one per dimension it depends on.
  std::vector<int> term_start_, term_rows_;
  // The univariate polynomials at the samples, in blocks of 16 samples: block
  // t holds, for every dimension d and degree j, row first_row_[d] + j of 16
  // values (samples 16 t … 16 t + 15). A tile of Φ reads one block,
  // contiguous, rather than one cache line from each of rows_ columns.
  HugePageBuffer blocks_;
};

// values(s, j) = Σ_k phi(s, k) · c(k, j) with the summation rule above: the
// kernel of BasisSamples::evaluate, for a Φ already stored.
void multiply_in_term_order(const Eigen::Ref<const Eigen::MatrixXd>& phi, const Eigen::Ref<const Eigen::MatrixXd>& c,
                            Eigen::Ref<Eigen::MatrixXd> values);

}  // namespace hps::chaos
