#pragma once

#include <vector>

#include "hps/chaos/expansion_projector.hpp"
#include "hps/uq/result.hpp"
#include "hps/uq/sample_result.hpp"

namespace hps::uq {

// The gPC projection a_k(t) = Σ_i y_i(t) Φ_k(ξ_i) β_i, streamed in
// sample-index order. A failed node cannot be dropped from a quadrature: its
// NaN values poison the coefficients from its failed instant on, and finish()
// marks every moment invalid (NaN) from the earliest such instant. It also
// keeps every node's values (a gPC grid is small: M × quantities × instants)
// for the error estimate of the mean and variance, which needs them all.
class GpcReducer {
 public:
  GpcReducer(const chaos::PolynomialBasis& basis, const chaos::PolynomialBasis& resolved, int quantities, int instants,
             bool keep_samples);
  void consume(const SampleResult& sample, Result& result);
  void finish(Result& result) const;

 private:
  chaos::ExpansionProjector projector_;
  chaos::PolynomialBasis resolved_;
  std::vector<Eigen::VectorXd> node_xi_;
  std::vector<double> node_weight_;
  std::vector<Eigen::VectorXd> node_values_;
  int quantities_, instants_;
  bool keep_samples_;
  int first_invalid_instant_ = -1;
};

}  // namespace hps::uq
