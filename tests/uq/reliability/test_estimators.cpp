#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <boost/math/distributions/normal.hpp>

#include "hps/uq/reliability/binomial_interval.hpp"
#include "hps/uq/reliability/importance_sampling.hpp"
#include "hps/uq/reliability/monte_carlo_risk.hpp"
#include "hps/uq/reliability/subset_simulation.hpp"
#include "tests/support/analytic_limit_states.hpp"

// The estimators on analytic limit states whose probabilities are known in
// closed form, and the coverage of their intervals over repetitions.

namespace {

namespace rel = hps::uq::reliability;

using hps::testing::phi_upper;
using hps::testing::plane;

// A union: |ξ1| > β, P = 2Φ(−β) (two failure regions).
rel::FunctionLimitState two_sided(double beta) {
  return rel::FunctionLimitState(2, [beta](const Eigen::Ref<const Eigen::VectorXd>& z) {
    return std::abs(z(0)) - beta;
  });
}

// Whether the truth is inside, and whether the estimate is within 4 of its
// own standard deviations (on the log scale) of the truth.
void expect_consistent(const rel::RiskEstimate& e, double truth) {
  ASSERT_GT(e.probability, 0.0);
  const double sigma = std::sqrt(std::log1p(e.cov * e.cov));
  EXPECT_LT(std::abs(std::log(e.probability / truth)), 4.0 * sigma)
      << "P = " << e.probability << " truth " << truth << " CoV " << e.cov;
}

TEST(MonteCarloRisk, CountsAndClopperPearson) {
  auto g = plane(2.0);
  rel::MonteCarloRiskOptions o;
  o.runs = 20000;
  o.seed = 7;
  const rel::RiskEstimate e = rel::estimate_monte_carlo(g, o);
  EXPECT_EQ(e.runs, 20000);
  EXPECT_DOUBLE_EQ(e.probability, static_cast<double>(e.hits) / 20000.0);
  EXPECT_LE(e.lower, phi_upper(2.0));
  EXPECT_GE(e.upper, phi_upper(2.0));
  EXPECT_EQ(e.interval_kind, "clopper-pearson");
  EXPECT_NEAR(e.cov, std::sqrt((1 - e.probability) / (20000 * e.probability)), 1e-15);
}

TEST(MonteCarloRisk, ZeroFailureCertificate) {
  auto g = plane(6.0);  // P = 1e-9: no hit in 3000
  rel::MonteCarloRiskOptions o;
  o.runs = 3000;
  const rel::RiskEstimate e = rel::estimate_monte_carlo(g, o);
  EXPECT_EQ(e.hits, 0);
  EXPECT_TRUE(e.zero_failure);
  EXPECT_NEAR(e.upper, 1.0 - std::pow(0.05, 1.0 / 3000.0), 1e-15);
}

TEST(MonteCarloRisk, ClopperPearsonCoversAtLeastItsConfidence) {
  auto g = plane(2.326);  // P ≈ 0.01
  const double truth = phi_upper(2.326);
  int covered = 0;
  const int repetitions = 300;
  for (int r = 0; r < repetitions; ++r) {
    rel::MonteCarloRiskOptions o;
    o.runs = 1000;
    o.seed = 1000 + static_cast<std::uint64_t>(r);
    const rel::RiskEstimate e = rel::estimate_monte_carlo(g, o);
    covered += e.lower <= truth && truth <= e.upper;
  }
  // Clopper–Pearson is conservative: ≥ 95 % by construction; 93 % leaves room
  // for 300 repetitions' own spread (σ ≈ 1.3 %).
  EXPECT_GE(covered, static_cast<int>(0.93 * repetitions));
}

TEST(SubsetSimulation, PlaneAtOneInAMillion) {
  const double beta = 4.753424308822899;  // Φ(−β) = 1e-6 (scipy.stats.norm.ppf(1e-6))
  auto g = plane(beta);
  rel::SubsetOptions o;
  o.samples_per_level = 1000;
  o.seed = 11;
  const rel::RiskEstimate e = rel::estimate_subset(g, o);
  expect_consistent(e, 1e-6);
  EXPECT_LE(e.lower, 1e-6);
  EXPECT_GE(e.upper, 1e-6);
  EXPECT_TRUE(e.complete);
  // 1e-6 = p0⁶: six or seven levels, 1000 + 900 per level after the first at
  // most (candidates that did not move are not run).
  EXPECT_GE(e.levels.size(), 6u);
  EXPECT_LE(e.levels.size(), 7u);
  EXPECT_LE(e.runs, 1000 + 900 * static_cast<long long>(e.levels.size() - 1));
  EXPECT_LT(e.cov_uncorrelated, 0.5);
  EXPECT_LT(e.cov, 0.7);
  for (const rel::EventHit& h : e.hit_samples) EXPECT_GT(h.z(0) + h.z(1) - beta * std::sqrt(2.0), 0.0);
}

TEST(SubsetSimulation, UnionOfTwoRegions) {
  const double beta = 3.5;
  auto g = two_sided(beta);
  rel::SubsetOptions o;
  o.samples_per_level = 2000;
  o.seed = 5;
  const rel::RiskEstimate e = rel::estimate_subset(g, o);
  expect_consistent(e, 2.0 * phi_upper(beta));
}

// What R repetitions of a subset simulation show against the exact P.
struct SubsetRepetitions {
  int covered = 0, covered_uncorrelated = 0, covered_correlated = 0;
  double mean = 0.0, observed_cov = 0.0, mean_cov = 0.0, mean_acceptance = 0.0;
  double mean_genealogy_cov = 0.0;
};

SubsetRepetitions repeat_subset(rel::LimitState& g, double truth, rel::SubsetOptions o, int repetitions,
                                std::uint64_t first_seed) {
  SubsetRepetitions r;
  double sum2 = 0.0;
  int levels = 0;
  const auto inside = [truth](double p, double cov) {
    const auto i = rel::lognormal_interval(p, cov, 0.95);
    return i.lower <= truth && truth <= i.upper;
  };
  for (int k = 0; k < repetitions; ++k) {
    o.seed = first_seed + static_cast<std::uint64_t>(k);
    const rel::RiskEstimate e = rel::estimate_subset(g, o);
    r.covered += e.lower <= truth && truth <= e.upper;
    r.covered_uncorrelated += inside(e.probability, e.cov_uncorrelated);
    r.covered_correlated += inside(e.probability, e.cov_correlated);
    EXPECT_LE(e.cov_uncorrelated, e.cov);
    EXPECT_LE(e.cov, e.cov_correlated);
    r.mean += e.probability / repetitions;
    sum2 += e.probability * e.probability;
    r.mean_cov += e.cov / repetitions;
    r.mean_genealogy_cov += e.cov_genealogy / repetitions;
    for (std::size_t l = 1; l < e.levels.size(); ++l, ++levels) r.mean_acceptance += e.levels[l].acceptance;
  }
  r.observed_cov = std::sqrt(sum2 / repetitions - r.mean * r.mean) / r.mean;
  r.mean_acceptance /= levels;
  return r;
}

// The interval's coverage where P is exact, at 1e-3 with 500 and 800 points
// per level (1,600–2,600 evaluations), at 1e-6, on a union of two regions
// and on a curved limit state: 95 % intervals hold the truth in 90–99 % of
// 400 repetitions (σ ≈ 1.1 %) — neither too narrow nor too wide — while
// the levels-uncorrelated CoV alone is too narrow somewhere and the
// fully-correlated bound too wide everywhere.
TEST(SubsetSimulation, IntervalCoverage) {
  const double beta3 = 3.090232306167813;  // P = 1e-3
  const double beta6 = 4.753424308822899;  // P = 1e-6
  // g = ξ1 − 3 − ξ2²/2: P = ∫ φ(x) Φ̄(3 + x²/2) dx (trapezoidal rule on [−10, 10], converged).
  double curved_truth = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    const double x = -10.0 + 20.0 * i / 20000.0, w = (i == 0 || i == 20000) ? 0.5 : 1.0;
    curved_truth += w * 0.001 * std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi) * phi_upper(3.0 + 0.5 * x * x);
  }
  auto curved = rel::FunctionLimitState(2, [](const Eigen::Ref<const Eigen::VectorXd>& z) {
    return z(0) - 3.0 - 0.5 * z(1) * z(1);
  });
  auto plane3 = plane(beta3), plane6 = plane(beta6);
  auto union3 = two_sided(3.2905267314918945);  // 2Φ(−β) = 1e-3
  struct Case {
    const char* name;
    rel::LimitState* g;
    double truth;
    std::int64_t n;
  };
  const int repetitions = 400;
  int too_narrow = 0;
  for (const Case& c : {Case{"plane 1e-3, N 500", &plane3, 1e-3, 500}, Case{"plane 1e-3, N 800", &plane3, 1e-3, 800},
                        Case{"plane 1e-6, N 1000", &plane6, 1e-6, 1000}, Case{"union 1e-3, N 800", &union3, 1e-3, 800},
                        Case{"curved 6.4e-4, N 800", &curved, curved_truth, 800}}) {
    SCOPED_TRACE(c.name);
    rel::SubsetOptions o;
    o.samples_per_level = c.n;
    const SubsetRepetitions r = repeat_subset(*c.g, c.truth, o, repetitions, 100);
    EXPECT_GE(r.covered, static_cast<int>(0.90 * repetitions)) << r.covered;
    EXPECT_LE(r.covered, static_cast<int>(0.99 * repetitions)) << r.covered;
    EXPECT_GE(r.covered_correlated, static_cast<int>(0.99 * repetitions)) << r.covered_correlated;
    too_narrow += r.covered_uncorrelated < static_cast<int>(0.93 * repetitions);
    // Unbiased to within 3.5 standard errors; the reported CoV at least the
    // observed one and not twice it.
    EXPECT_NEAR(r.mean, c.truth, 3.5 * r.observed_cov * c.truth / std::sqrt(repetitions));
    EXPECT_GE(r.mean_cov, 0.95 * r.observed_cov);
    EXPECT_LE(r.mean_cov, 2.0 * r.observed_cov);
    // Where the chains' family tree is all the estimates share, the CoV it
    // measures is the observed spread (±15 %; the observed CoV of 400 is
    // itself within about ±4 %).
    EXPECT_NEAR(r.mean_genealogy_cov, r.observed_cov, 0.15 * r.observed_cov);
  }
  EXPECT_GE(too_narrow, 1);
}

// Adaptive conditional sampling against component-wise Metropolis (unit
// spread) with the same points per level: its chains accept about the
// 0.44 it steers for and decorrelate faster, so its estimates spread less
// — at 1e-6 by much.
TEST(SubsetSimulation, AdaptiveConditionalSamplingSpreadsLessThanComponentwiseMetropolis) {
  auto plane6 = plane(4.753424308822899);
  rel::SubsetOptions adaptive, metropolis;
  adaptive.samples_per_level = metropolis.samples_per_level = 1000;
  metropolis.proposal = rel::SubsetProposal::ComponentwiseMetropolis;
  const SubsetRepetitions a = repeat_subset(plane6, 1e-6, adaptive, 300, 500);
  const SubsetRepetitions m = repeat_subset(plane6, 1e-6, metropolis, 300, 500);
  EXPECT_LT(a.observed_cov, 0.7 * m.observed_cov) << a.observed_cov << " " << m.observed_cov;
  EXPECT_NEAR(a.mean_acceptance, rel::ConditionalSampler::kTargetAcceptance, 0.08);
}

// A closed-loop event is a union (over instants, over directions): the same
// coverage where the event is two regions, |ξ1| > β with P = 2Φ(−β) = 1e-3,
// which the chains must keep populating both of.
TEST(SubsetSimulation, IntervalCoverageOnAUnionOfTwoRegions) {
  const double beta = 3.2905267314918945;  // scipy.stats.norm.isf(5e-4)
  const double truth = 2.0 * phi_upper(beta);
  auto g = two_sided(beta);
  int covered = 0;
  double sum = 0.0;
  const int repetitions = 200;
  for (int r = 0; r < repetitions; ++r) {
    rel::SubsetOptions o;
    o.samples_per_level = 500;
    o.seed = 700 + static_cast<std::uint64_t>(r);
    const rel::RiskEstimate e = rel::estimate_subset(g, o);
    covered += e.lower <= truth && truth <= e.upper;
    sum += e.probability;
  }
  EXPECT_GE(covered, static_cast<int>(0.93 * repetitions)) << covered << " of " << repetitions;
  // The estimates centre on the truth (a lost region would halve them): the
  // mean of 200 with CoV ≈ 0.4 lies within ±10 % (3.5 standard errors).
  EXPECT_NEAR(sum / repetitions, truth, 0.1 * truth);
}

TEST(SubsetSimulation, RejectsLevelSizesThatAreNoChains) {
  auto g = plane(2.0);
  rel::SubsetOptions o;
  o.samples_per_level = 105;
  EXPECT_THROW(rel::estimate_subset(g, o), std::invalid_argument);
}

TEST(ImportanceSampling, CrossEntropyFindsTheDesignPoint) {
  const double beta = 4.753424308822899;
  auto g = plane(beta);
  rel::BiasingOptions b;
  b.seed = 3;
  const rel::BiasingFit fit = rel::fit_biasing_density(g, b);
  EXPECT_TRUE(fit.reached_event);
  // The design point of the plane is (β/√2, β/√2); the optimal density's
  // mean lies just beyond it. The surrogate's estimate has its own CoV of
  // √(unit_cov2 / samples).
  EXPECT_GT(fit.density.mean()(0), beta / std::sqrt(2.0) - 0.2);
  EXPECT_NEAR(fit.density.mean()(0), fit.density.mean()(1), 0.2);
  EXPECT_NEAR(fit.probability, 1e-6, 4.0 * std::sqrt(fit.unit_cov2 / 20000.0) * 1e-6);
  EXPECT_LT(fit.unit_cov2, 10.0);
}

TEST(ImportanceSampling, UnbiasedWithAWrongSurrogate) {
  const double beta = 4.753424308822899;
  auto truth = plane(beta);
  // A surrogate with the wrong slope and offset: its density is off, the
  // estimate on the true limit state still right (only less efficient).
  rel::FunctionLimitState surrogate(2, [beta](const Eigen::Ref<const Eigen::VectorXd>& z) {
    return 1.2 * z(0) + 0.8 * z(1) - 0.9 * beta * std::sqrt(2.0);
  });
  rel::BiasingOptions b;
  const rel::BiasingFit fit = rel::fit_biasing_density(surrogate, b);
  rel::ImportanceOptions o;
  o.runs = 2000;
  o.seed = 9;
  const rel::RiskEstimate e = rel::estimate_importance(truth, fit.density, o);
  expect_consistent(e, 1e-6);
  EXPECT_LE(e.lower, 1e-6);
  EXPECT_GE(e.upper, 1e-6);
  EXPECT_LT(e.cov, 0.3);
}

TEST(ImportanceSampling, IntervalCoverage) {
  const double beta = 3.090232306167813;
  auto g = plane(beta);
  rel::FunctionLimitState surrogate(2, [beta](const Eigen::Ref<const Eigen::VectorXd>& z) {
    return z(0) + 0.9 * z(1) - beta * std::sqrt(2.0);
  });
  const rel::BiasingFit fit = rel::fit_biasing_density(surrogate, rel::BiasingOptions{});
  int covered = 0;
  const int repetitions = 200;
  for (int r = 0; r < repetitions; ++r) {
    rel::ImportanceOptions o;
    o.runs = 300;
    o.seed = 500 + static_cast<std::uint64_t>(r);
    const rel::RiskEstimate e = rel::estimate_importance(g, fit.density, o);
    covered += e.lower <= 1e-3 && 1e-3 <= e.upper;
  }
  EXPECT_GE(covered, static_cast<int>(0.90 * repetitions));
  EXPECT_LE(covered, static_cast<int>(0.99 * repetitions));
}

}  // namespace
