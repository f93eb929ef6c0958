// The batched surrogate evaluation against the plain one: Φ from
// PolynomialBasis::evaluate and each entry summed term by term. The batched
// form promises the same bits, so the comparisons are exact.

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "hps/chaos/basis_samples.hpp"

namespace hps::chaos {
namespace {

// Σ_k phi(s, k) c(k, j) in k order; `volatile` keeps the compiler from
// fusing the multiply into the add on a CPU that could.
double term_order_sum(const Eigen::VectorXd& phi, const Eigen::MatrixXd& c, Eigen::Index j) {
  double sum = 0;
  for (Eigen::Index k = 0; k < phi.size(); ++k) {
    volatile double product = phi(k) * c(k, j);
    sum += product;
  }
  return sum;
}

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
  return m;
}

// Germ points in each family's support.
Eigen::MatrixXd germ_points(const PolynomialBasis& basis, Eigen::Index samples, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::exponential_distribution<double> exponential;
  std::normal_distribution<double> normal;
  Eigen::MatrixXd xi(basis.dim(), samples);
  for (Eigen::Index s = 0; s < samples; ++s) {
    for (int d = 0; d < basis.dim(); ++d) {
      switch (basis.germs()[static_cast<std::size_t>(d)].family) {
        case GermFamily::Hermite: xi(d, s) = normal(rng); break;
        case GermFamily::Laguerre: xi(d, s) = exponential(rng); break;
        default: xi(d, s) = unit(rng);
      }
    }
  }
  return xi;
}

void expect_same_as_plain_evaluation(const PolynomialBasis& basis, Eigen::Index samples, Eigen::Index outputs) {
  std::mt19937_64 rng(7);
  const Eigen::MatrixXd xi = germ_points(basis, samples, rng);
  const Eigen::MatrixXd c = random_matrix(basis.size(), outputs, rng);
  BasisSamples table(basis, samples);
  // In two uneven pieces, as threads would.
  const Eigen::Index half = samples / 3;
  table.set_samples(half, xi.rightCols(samples - half));
  table.set_samples(0, xi.leftCols(half));
  BasisSamples::Workspace workspace;
  Eigen::MatrixXd values(samples, outputs);
  table.evaluate(c, values, workspace);

  Eigen::MatrixXd phi(samples, basis.size());
  Eigen::VectorXd row(basis.size());
  for (Eigen::Index s = 0; s < samples; ++s) {
    basis.evaluate(xi.col(s), row);
    phi.row(s) = row.transpose();
    for (Eigen::Index j = 0; j < outputs; ++j) ASSERT_EQ(values(s, j), term_order_sum(row, c, j)) << s << ", " << j;
  }
  // Samples from a multiple of 16 on, into rows of a larger matrix: the
  // same rows.
  if (samples > 16) {
    Eigen::MatrixXd part = Eigen::MatrixXd::Zero(samples + 1, outputs);
    table.evaluate(16, c, part.middleRows(1, samples - 16), workspace);
    EXPECT_EQ(part.middleRows(1, samples - 16), values.bottomRows(samples - 16));
    EXPECT_EQ(part.row(0).norm() + part.bottomRows(16).norm(), 0.0);  // nothing written outside
  }
  // The kernel alone, on a stored Φ, and on a block of a larger matrix.
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(samples + 5, outputs + 3);
  multiply_in_term_order(phi, c, big.block(2, 1, samples, outputs));
  EXPECT_EQ(big.block(2, 1, samples, outputs), values);
  EXPECT_EQ(big.row(0).norm() + big.col(0).norm(), 0.0);  // nothing written outside
}

TEST(BasisSamples, EqualsThePlainEvaluationBitForBit) {
  // Sizes on and off the 16-sample, 4-output tiles.
  expect_same_as_plain_evaluation(PolynomialBasis({Germ::legendre(), Germ::legendre()}, MultiIndexSet::total_degree(2, 19)),
                                  203, 14);
  expect_same_as_plain_evaluation(
      PolynomialBasis({Germ::hermite(), Germ::laguerre(), Germ::jacobi(1.0, 2.0)}, MultiIndexSet::total_degree(3, 4)),
      64, 8);
  expect_same_as_plain_evaluation(PolynomialBasis({Germ::hermite()}, MultiIndexSet::total_degree(1, 6)), 5, 3);
  expect_same_as_plain_evaluation(PolynomialBasis({Germ::legendre(), Germ::hermite()}, MultiIndexSet::tensor({3, 1})),
                                  17, 1);
}

TEST(BasisSamples, ASubsetOfTermsGivesWhatTheFullSumGivesWithZerosElsewhere) {
  const PolynomialBasis basis({Germ::hermite(), Germ::legendre(), Germ::hermite()}, MultiIndexSet::total_degree(3, 4));
  const Eigen::Index samples = 83, outputs = 6;
  std::mt19937_64 rng(11);
  const Eigen::MatrixXd xi = germ_points(basis, samples, rng);
  BasisSamples table(basis, samples);
  table.set_samples(0, xi);
  // Every third term, and term 0 (the mean) always.
  std::vector<int> terms;
  for (int k = 0; k < basis.size(); ++k) {
    if (k % 3 == 0 || k == 1) terms.push_back(k);
  }
  const Eigen::MatrixXd chosen = random_matrix(static_cast<Eigen::Index>(terms.size()), outputs, rng);
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(basis.size(), outputs);
  for (std::size_t t = 0; t < terms.size(); ++t) full.row(terms[t]) = chosen.row(static_cast<Eigen::Index>(t));
  BasisSamples::Workspace workspace;
  Eigen::MatrixXd expected(samples, outputs), values(samples, outputs);
  table.evaluate(full, expected, workspace);
  table.evaluate_terms(0, terms, chosen, values, workspace);
  EXPECT_EQ(values, expected);
  // From the second tile on, into part of a larger matrix.
  Eigen::MatrixXd part = Eigen::MatrixXd::Zero(samples, outputs);
  table.evaluate_terms(16, terms, chosen, part.bottomRows(samples - 16), workspace);
  EXPECT_EQ(part.bottomRows(samples - 16), expected.bottomRows(samples - 16));
  EXPECT_EQ(part.topRows(16).norm(), 0.0);
  // The terms must be rows of the basis, increasing; one row of c per term.
  EXPECT_THROW(table.evaluate_terms(0, {0, 2, 1}, Eigen::MatrixXd::Zero(3, outputs), values, workspace),
               std::invalid_argument);
  EXPECT_THROW(table.evaluate_terms(0, {0, basis.size()}, Eigen::MatrixXd::Zero(2, outputs), values, workspace),
               std::invalid_argument);
  EXPECT_THROW(table.evaluate_terms(0, {0, 1}, Eigen::MatrixXd::Zero(3, outputs), values, workspace),
               std::invalid_argument);
}

TEST(BasisSamples, RejectsShapesThatDoNotMatch) {
  const PolynomialBasis basis({Germ::legendre(), Germ::legendre()}, MultiIndexSet::total_degree(2, 2));
  BasisSamples table(basis, 10);
  BasisSamples::Workspace workspace;
  Eigen::MatrixXd values(10, 2);
  EXPECT_THROW(table.evaluate(Eigen::MatrixXd::Zero(5, 2), values, workspace), std::invalid_argument);  // 6 terms
  Eigen::MatrixXd wrong(9, 2);
  EXPECT_THROW(table.evaluate(Eigen::MatrixXd::Zero(6, 2), wrong, workspace), std::invalid_argument);
  EXPECT_THROW(table.set_samples(0, Eigen::MatrixXd::Zero(3, 4)), std::invalid_argument);  // dim 2
  EXPECT_THROW(table.set_samples(8, Eigen::MatrixXd::Zero(2, 4)), std::invalid_argument);  // past the end
  BasisSamples longer(basis, 40);
  Eigen::MatrixXd rows(8, 2);
  EXPECT_THROW(longer.evaluate(8, Eigen::MatrixXd::Zero(6, 2), rows, workspace), std::invalid_argument);  // not a tile
  EXPECT_THROW(longer.evaluate(-16, Eigen::MatrixXd::Zero(6, 2), rows, workspace), std::invalid_argument);
  Eigen::MatrixXd too_many(25, 2);
  EXPECT_THROW(longer.evaluate(16, Eigen::MatrixXd::Zero(6, 2), too_many, workspace), std::invalid_argument);
}

}  // namespace
}  // namespace hps::chaos
