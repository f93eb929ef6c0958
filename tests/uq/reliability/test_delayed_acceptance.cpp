#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <boost/math/distributions/normal.hpp>

#include "hps/uq/reliability/binomial_interval.hpp"
#include "hps/uq/reliability/delayed_acceptance.hpp"
#include "hps/uq/reliability/standard_normal_space.hpp"
#include "hps/uq/reliability/subset_proposal.hpp"
#include "hps/uq/reliability/subset_simulation.hpp"
#include "hps/uq/study/sample_plan.hpp"
#include "tests/support/analytic_limit_states.hpp"

// Subset simulation whose chains screen their candidates on a surrogate
// (delayed acceptance): the chain kernel against the truncated normal it must
// leave invariant, and the estimator against closed forms, with surrogates
// that are right, wrong and useless.

namespace {

namespace rel = hps::uq::reliability;

const boost::math::normal_distribution<double> kNormal;
using hps::testing::phi_upper;
using hps::testing::plane;

// Surrogates of it: close (a wiggle of 0.1), and deliberately wrong — a
// rotated plane shifted outwards by 0.5, which calls part of the true event
// safe and part of the safe side failing.
rel::FunctionLimitState close_surrogate(double beta) {
  return rel::FunctionLimitState(2, [beta](const Eigen::Ref<const Eigen::VectorXd>& z) {
    return (z(0) + z(1)) / std::sqrt(2.0) - beta + 0.1 * std::sin(3.0 * z(0));
  });
}
rel::FunctionLimitState wrong_surrogate(double beta) {
  return rel::FunctionLimitState(2, [beta](const Eigen::Ref<const Eigen::VectorXd>& z) {
    return 0.9 * z(0) + 0.2 * z(1) - beta - 0.5;
  });
}

TEST(DelayedAcceptance, LogNormalCdfAgreesWithBoostAndStaysFinite) {
  for (double x : {-35.0, -30.5, -30.0, -29.5, -10.0, -1.0, 0.0, 2.0, 8.0}) {
    EXPECT_NEAR(rel::log_normal_cdf(x), std::log(boost::math::cdf(kNormal, x)), 1e-9 * (1.0 + std::abs(x * x)))
        << x;
  }
  EXPECT_TRUE(std::isfinite(rel::log_normal_cdf(-1e9)));
  EXPECT_TRUE(std::isfinite(rel::log_normal_cdf(std::nan(""))));
  EXPECT_LT(rel::log_normal_cdf(-1e9), rel::log_normal_cdf(-1e3));
}

TEST(DelayedAcceptance, ScreenIsTheSurrogatesErrorNearTheThreshold) {
  // g − ĝ = 0.3 + 0.2·(±1) near b = 1: offset 0.3, spread 0.2·√(n/(n − 1)).
  const int n = 400;
  Eigen::VectorXd g(n), ghat(n);
  for (int i = 0; i < n; ++i) {
    ghat(i) = 1.0 + 0.001 * (i - n / 2);
    g(i) = ghat(i) + 0.3 + (i % 2 ? 0.2 : -0.2);
  }
  const rel::SurrogateScreen s = rel::fit_surrogate_screen(g, ghat, 1.0, n, 1.0, 0.0);
  EXPECT_NEAR(s.offset, 0.3, 1e-12);
  EXPECT_NEAR(s.spread, 0.2 * std::sqrt(n / (n - 1.0)), 1e-12);
  EXPECT_EQ(rel::fit_surrogate_screen(g, ghat, 1.0, n, 2.0, 0.0).spread, 2.0 * s.spread);
  // Too few usable points: nothing is screened out.
  EXPECT_TRUE(std::isinf(rel::fit_surrogate_screen(g, ghat, 1.0, 2, 1.0, 0.0).spread));
}

// What a chain's state is after `steps` steps of the two-stage kernel from a
// state drawn exactly from the truncated normal (u > b in the rotated
// coordinate u = (z1 + z2)/√2): independent chains, so their end states are
// an iid sample of the kernel's output. `corrected` false drops stage 2's
// factor min(1, w(z)/w(ẑ)), the mistake the test must catch.
std::vector<double> end_states(double beta, rel::LimitState& surrogate, const rel::SurrogateScreen& screen, int chains,
                               int steps, bool corrected) {
  auto g = plane(beta);
  std::vector<double> u_end;
  const double tail = phi_upper(beta);
  Eigen::MatrixXd seeds(2, chains);
  for (int c = 0; c < chains; ++c) {
    std::mt19937_64 rng = rel::stream_generator(77, rel::StreamFamily::Chain, 0, static_cast<std::uint64_t>(c));
    const double u = boost::math::quantile(boost::math::complement(kNormal, tail * hps::uq::to_unit_interval(rng())));
    const double v = rel::standard_normal_draw(rng);
    seeds(0, c) = (u + v) / std::sqrt(2.0);
    seeds(1, c) = (u - v) / std::sqrt(2.0);
  }
  rel::ConditionalSampler sampler;
  sampler.start_level(seeds);  // λ fixed: no adapt()
  for (int c = 0; c < chains; ++c) {
    std::mt19937_64 rng = rel::stream_generator(77, rel::StreamFamily::Chain, 1, static_cast<std::uint64_t>(c));
    Eigen::MatrixXd z = seeds.col(c);
    double lw = screen.log_weight(surrogate.evaluate(z).g(0));
    for (int s = 0; s < steps; ++s) {
      const Eigen::MatrixXd candidate = sampler.propose(z.col(0), rng);
      const double u1 = hps::uq::to_unit_interval(rng()), u2 = hps::uq::to_unit_interval(rng());
      const double lw_candidate = screen.log_weight(surrogate.evaluate(candidate).g(0));
      if (!rel::passes_screen(lw_candidate, lw, u1)) continue;
      const double value = g.evaluate(candidate).g(0);
      const bool accept = corrected ? rel::accepted_after_screen(value, 0.0, lw_candidate, lw, u2) : value > 0.0;
      if (accept) {
        z = candidate;
        lw = lw_candidate;
      }
    }
    u_end.push_back((z(0, 0) + z(1, 0)) / std::sqrt(2.0));
  }
  return u_end;
}

// Kolmogorov–Smirnov distance of a sample from the normal truncated to (b, ∞).
double ks_truncated_normal(std::vector<double> x, double b) {
  std::sort(x.begin(), x.end());
  const double lower = boost::math::cdf(kNormal, b), mass = 1.0 - lower;
  double d = 0.0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = (boost::math::cdf(kNormal, x[i]) - lower) / mass;
    d = std::max({d, std::abs(f - static_cast<double>(i) / n), std::abs(f - static_cast<double>(i + 1) / n)});
  }
  return d;
}

TEST(DelayedAcceptance, ChainsKeepTheTruncatedNormalWhateverTheSurrogate) {
  const double beta = 2.0;
  const int chains = 4000, steps = 8;
  // KS at 4,000 points: the 0.1 % critical distance is 1.95/√n = 0.031.
  const double critical = 1.95 / std::sqrt(static_cast<double>(chains));
  auto right = close_surrogate(beta), wrong = wrong_surrogate(beta);
  // A confident screen (s = 0.05) on the wrong surrogate: it passes the
  // candidates it believes are further out, which stage 2 must correct.
  rel::SurrogateScreen confident{0.0, 0.0, 0.05, 0.0};
  const double d_right = ks_truncated_normal(end_states(beta, right, confident, chains, steps, true), beta);
  const double d_wrong = ks_truncated_normal(end_states(beta, wrong, confident, chains, steps, true), beta);
  EXPECT_LT(d_right, critical) << d_right;
  EXPECT_LT(d_wrong, critical) << d_wrong;
  // Without stage 2's correction the wrong screen drags the chains outwards
  // (the test can fail).
  const double d_naive = ks_truncated_normal(end_states(beta, wrong, confident, chains, steps, false), beta);
  EXPECT_GT(d_naive, 3.0 * critical) << d_naive;
}

struct Repetitions {
  int covered = 0;
  double mean = 0.0, observed_cov = 0.0, mean_cov = 0.0, mean_runs = 0.0, mean_pass = 0.0;
};

Repetitions repeat(rel::LimitState& g, rel::LimitState* surrogate, double truth, rel::SubsetOptions o,
                   int repetitions) {
  Repetitions r;
  double sum2 = 0.0;
  int levels = 0;
  for (int k = 0; k < repetitions; ++k) {
    o.seed = 300 + static_cast<std::uint64_t>(k);
    const rel::RiskEstimate e = rel::estimate_subset(g, o, surrogate);
    r.covered += e.lower <= truth && truth <= e.upper;
    r.mean += e.probability / repetitions;
    sum2 += e.probability * e.probability;
    r.mean_cov += e.cov / repetitions;
    r.mean_runs += static_cast<double>(e.runs) / repetitions;
    for (std::size_t l = 1; l < e.levels.size(); ++l, ++levels) r.mean_pass += e.levels[l].screen_pass;
  }
  r.observed_cov = std::sqrt(sum2 / repetitions - r.mean * r.mean) / r.mean;
  r.mean_pass /= std::max(1, levels);
  return r;
}

// P = 1e-4 on the plane, 300 repetitions of N = 500: the mean agrees with
// Φ(−β) to 3.5 standard errors and the 95 % intervals hold it in 90–99 %, for
// a close and a wrong surrogate alike; the close one sends fewer candidates
// to a closed loop than the wrong one, and both fewer than plain chains.
TEST(DelayedAcceptance, SubsetEstimatesAreUnbiasedAndCoverWithARightOrAWrongSurrogate) {
  const double beta = 3.719016485455709;  // Φ(−β) = 1e-4 (scipy.stats.norm.isf(1e-4))
  const double truth = 1e-4;
  auto g = plane(beta);
  auto right = close_surrogate(beta), wrong = wrong_surrogate(beta);
  rel::SubsetOptions o;
  o.samples_per_level = 500;
  o.chains = rel::SubsetChains::DelayedAcceptance;
  const int repetitions = 300;
  const Repetitions r = repeat(g, &right, truth, o, repetitions);
  const Repetitions w = repeat(g, &wrong, truth, o, repetitions);
  for (const Repetitions* x : {&r, &w}) {
    SCOPED_TRACE(x == &r ? "close surrogate" : "wrong surrogate");
    EXPECT_NEAR(x->mean, truth, 3.5 * x->observed_cov * truth / std::sqrt(repetitions));
    EXPECT_GE(x->covered, static_cast<int>(0.90 * repetitions)) << x->covered;
    EXPECT_LE(x->covered, static_cast<int>(0.99 * repetitions)) << x->covered;
  }
  EXPECT_LT(r.mean_pass, w.mean_pass);
  EXPECT_LT(w.mean_pass, 1.0);
  o.chains = rel::SubsetChains::Plain;
  const Repetitions plain = repeat(g, nullptr, truth, o, repetitions);
  EXPECT_LT(r.mean_runs, 0.8 * plain.mean_runs) << r.mean_runs << " against " << plain.mean_runs;
}

TEST(DelayedAcceptance, SameEstimateWhateverTheBatchesAreEvaluatedOn) {
  // Two evaluations of the same options give the same bits (the screen's
  // uniforms come from the chains' own streams).
  const double beta = 3.0;
  auto g = plane(beta);
  auto s = wrong_surrogate(beta);
  rel::SubsetOptions o;
  o.samples_per_level = 200;
  o.seed = 9;
  o.chains = rel::SubsetChains::DelayedAcceptance;
  const rel::RiskEstimate a = rel::estimate_subset(g, o, &s), b = rel::estimate_subset(g, o, &s);
  EXPECT_EQ(a.probability, b.probability);
  EXPECT_EQ(a.runs, b.runs);
  ASSERT_GE(a.levels.size(), 2u);
  EXPECT_TRUE(std::isnan(a.levels[0].screen_pass));
  EXPECT_GT(a.levels[1].screen_spread, 0.0);
}

TEST(DelayedAcceptance, BadOptionsAreNamed) {
  rel::SubsetOptions o;
  o.p0 = 0.3;
  o.screen_spread_scale = 0.0;
  o.level_correlation = 2.0;
  std::vector<std::string> keys;
  for (const hps::SettingProblem& p : rel::validate(o)) keys.push_back(p.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"subset.p0", "subset.level_correlation", "subset.screen_spread_scale"}));
  auto g = plane(2.0);
  EXPECT_THROW(rel::estimate_subset(g, o), hps::InvalidSetting);
  rel::SubsetOptions da;
  da.chains = rel::SubsetChains::DelayedAcceptance;
  try {
    rel::estimate_subset(g, da);
    ADD_FAILURE() << "no surrogate accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs a surrogate"), std::string::npos) << e.what();
  }
  auto one_dimensional = rel::FunctionLimitState(1, [](const Eigen::Ref<const Eigen::VectorXd>& z) { return z(0); });
  EXPECT_THROW(rel::estimate_subset(g, da, &one_dimensional), std::invalid_argument);
  EXPECT_EQ(rel::parse_subset_chains("delayed-acceptance"), rel::SubsetChains::DelayedAcceptance);
  EXPECT_THROW(rel::parse_subset_chains("screened"), std::invalid_argument);
}

// Screened levels cost less than their worst case, so a level is started on
// a prediction; where that is short, the level's last candidates are not run:
// the budget holds for every max_runs, and some budgets end inside a level.
TEST(DelayedAcceptance, TheBudgetHoldsEvenWhereItEndsInsideALevel) {
  const double beta = 3.719016485455709;
  auto g = plane(beta);
  auto s = wrong_surrogate(beta);
  rel::SubsetOptions o;
  o.samples_per_level = 500;
  o.seed = 21;
  o.chains = rel::SubsetChains::DelayedAcceptance;
  int exact = 0;
  for (std::int64_t budget = 700; budget <= 2500; budget += 50) {
    o.max_runs = budget;
    const rel::RiskEstimate e = rel::estimate_subset(g, o, &s);
    EXPECT_LE(e.runs, budget);
    exact += e.runs == budget;
    EXPECT_EQ(e.complete, e.probability > 0.0) << budget;
  }
  EXPECT_GE(exact, 1);
}

}  // namespace
