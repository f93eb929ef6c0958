#include "hps/chaos/expansion.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/fourth_power_quadrature.hpp"
#include "hps/chaos/sampled_moments.hpp"

namespace hps::chaos {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Expansion::Expansion(PolynomialBasis basis, Eigen::MatrixXd coefficients)
    : basis_(std::move(basis)), coefficients_(std::move(coefficients)) {
  detail::require(coefficients_.rows() == basis_.size(), "Expansion", "coefficients.rows()",
                  "equal to the basis size " + std::to_string(basis_.size()), coefficients_.rows());
  detail::require(coefficients_.cols() >= 1, "Expansion", "coefficients.cols()",
                  ">= 1 (one column per output)", coefficients_.cols());
}

Eigen::VectorXd Expansion::mean() const { return coefficients_.row(0).transpose(); }

Eigen::VectorXd Expansion::variance() const {
  return coefficients_.bottomRows(coefficients_.rows() - 1).colwise().squaredNorm().transpose();
}

Eigen::VectorXd Expansion::std_dev() const { return variance().cwiseSqrt(); }

Eigen::Array<bool, Eigen::Dynamic, 1> Expansion::zero_variance() const {
  const Eigen::ArrayXd second_moment = coefficients_.colwise().squaredNorm().transpose();
  return variance().array() <= zero_variance_tolerance * zero_variance_tolerance * second_moment;
}

HigherMoments Expansion::higher_moments() const {
  return FourthPowerQuadrature::fits(basis_) ? FourthPowerQuadrature(basis_).moments(*this)
                                             : sampled_higher_moments(*this, kSampledMomentPoints);
}

Eigen::MatrixXd Expansion::sobol(bool total) const {
  const MultiIndexSet& alpha = basis_.indices();
  Eigen::MatrixXd partial = Eigen::MatrixXd::Zero(basis_.dim(), outputs());
  for (int k = 1; k < basis_.size(); ++k) {
    int active = 0;
    for (int i = 0; i < basis_.dim(); ++i) active += alpha(k, i) > 0 ? 1 : 0;
    if (!total && active != 1) continue;
    const Eigen::RowVectorXd share = coefficients_.row(k).array().square().matrix();
    for (int i = 0; i < basis_.dim(); ++i)
      if (alpha(k, i) > 0) partial.row(i) += share;
  }
  const Eigen::VectorXd var = variance();
  const auto zero = zero_variance();
  for (int q = 0; q < outputs(); ++q)
    partial.col(q) = zero[q] ? Eigen::VectorXd::Constant(basis_.dim(), nan)
                             : Eigen::VectorXd(partial.col(q) / var[q]);
  return partial;
}

Eigen::MatrixXd Expansion::first_order_sobol() const { return sobol(false); }
Eigen::MatrixXd Expansion::total_sobol() const { return sobol(true); }

Eigen::VectorXd Expansion::evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi) const {
  Eigen::VectorXd phi(basis_.size());
  basis_.evaluate(xi, phi);
  return coefficients_.transpose() * phi;
}

Eigen::MatrixXd Expansion::evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& xi) const {
  detail::require(xi.rows() == basis_.dim(), "Expansion::evaluate_batch", "xi.rows()",
                  "equal to dim() = " + std::to_string(basis_.dim()), xi.rows());
  PolynomialBasis::Workspace workspace = basis_.make_workspace();
  Eigen::MatrixXd phi(basis_.size(), xi.cols());
  for (Eigen::Index s = 0; s < xi.cols(); ++s) basis_.evaluate(xi.col(s), phi.col(s), workspace);
  return coefficients_.transpose() * phi;
}

}  // namespace hps::chaos
