#pragma once

// A polynomial chaos expansion y(ξ) ≈ Σ_k a_k Φ_k(ξ) of Q outputs at once
// (e.g. a whole trajectory), and what follows from its coefficients: moments,
// Sobol indices and the surrogate itself.

#include <Eigen/Core>

#include "hps/chaos/grid.hpp"
#include "hps/chaos/polynomial_basis.hpp"

namespace hps::chaos {

// Skewness, kurtosis and the quadrature that produced them.
struct HigherMoments {
  Eigen::VectorXd skewness;  // E[(y - μ)³] / σ³
  Eigen::VectorXd kurtosis;  // E[(y - μ)⁴] / σ⁴, non-excess (3 for a Gaussian)
  int quadrature_nodes = 0;  // size of the rule used
  bool sparse = false;       // Smolyak (true) or full tensor (false) rule
};

class Expansion {
 public:
  // An output's variance counts as zero "to rounding" when its standard
  // deviation is at most this fraction of its root mean square √E[y²]
  // (constant outputs still get coefficients of order 1e-16 from the
  // quadrature); its skewness, kurtosis and Sobol indices are then NaN.
  static constexpr double zero_variance_tolerance = 1e-10;

  // coefficients: L × Q, row k holds a_k for each of the Q outputs.
  Expansion(PolynomialBasis basis, Eigen::MatrixXd coefficients);

  const PolynomialBasis& basis() const { return basis_; }
  const Eigen::MatrixXd& coefficients() const { return coefficients_; }
  int outputs() const { return static_cast<int>(coefficients_.cols()); }

  // Q-vectors. mean = a_0; variance = Σ_{k≥1} a_k² (population variance).
  Eigen::VectorXd mean() const;
  Eigen::VectorXd variance() const;
  Eigen::VectorXd std_dev() const;
  // Per output: whether the variance is zero to rounding (see above).
  Eigen::Array<bool, Eigen::Dynamic, 1> zero_variance() const;

  // Third and fourth moments of the surrogate by a quadrature that is exact
  // for the surrogate's powers: (y - μ)⁴ has degree ≤ 4 p_i in dimension i
  // and total degree ≤ 4 P. A tensor Gauss rule with 2 p_i + 1 points per
  // dimension is used while it has at most max_tensor_moment_nodes nodes,
  // otherwise the Smolyak grid (linear growth) of level 2 P, exact to total
  // degree 4 P + 1 (FourthPowerQuadrature), while that is of a size to build
  // (FourthPowerQuadrature::fits); beyond, in many dimensions, the surrogate
  // at kSampledMomentPoints Sobol points (sampled_moments.hpp). One pass
  // gives both; skewness()/kurtosis() call it.
  static constexpr double max_tensor_moment_nodes = 50000;
  HigherMoments higher_moments() const;
  Eigen::VectorXd skewness() const { return higher_moments().skewness; }
  Eigen::VectorXd kurtosis() const { return higher_moments().kurtosis; }

  // dim × Q. First order: share of the variance from terms in ξ_i alone;
  // total: share from every term that involves ξ_i.
  Eigen::MatrixXd first_order_sobol() const;
  Eigen::MatrixXd total_sobol() const;

  // The surrogate at one germ point (Q-vector) and at S points given as the
  // columns of a dim × S matrix; the batch result is Q × S, column s being
  // evaluate(xi.col(s)).
  Eigen::VectorXd evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi) const;
  Eigen::MatrixXd evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& xi) const;

 private:
  Eigen::MatrixXd sobol(bool total) const;

  PolynomialBasis basis_;
  Eigen::MatrixXd coefficients_;
};

}  // namespace hps::chaos
