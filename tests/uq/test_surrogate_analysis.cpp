#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hps/uq/run.hpp"
#include "hps/chaos/germ.hpp"
#include "hps/uq/study/sample_plan.hpp"
#include "hps/uq/analysis/surrogate_analysis.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::uq {
namespace {

// The surrogate's quantiles against an independent Monte Carlo of the real
// closed loops: each surrogate quantile must fall inside the distribution-free
// confidence interval of the MC sample quantile (order statistics
// N p ± 4 √(N p (1 − p))).
TEST(SurrogateAnalysis, QuantilesAgreeWithMonteCarloOrderStatistics) {
  const Scenario s = testing::shipped_scenario("vdp_paper.toml");
  RunOptions gpc = s.study;
  gpc.gpc.points = {12};
  gpc.gpc.order = 11;
  const Result g = run(s, gpc);
  RunOptions mc = s.study;
  mc.method = Method::MonteCarlo;
  mc.mc.samples = 600;
  mc.keep_samples = true;
  const Result m = run(s, mc);
  ASSERT_EQ(m.samples.size(), 600u);

  SurrogateOptions options;
  options.samples = 20000;
  options.levels = {0.05, 0.5, 0.95};
  const SurrogateAnalysis a = analyze_surrogate(s, g, options);
  ASSERT_EQ(a.quantiles.size(), 3u);
  const double n = 600;
  int checked = 0, inside = 0;
  for (int q = 0; q < g.quantity_count(); ++q) {
    for (int k = 1; k < g.instant_count(); k += 5) {
      std::vector<double> values;
      for (const auto& smp : m.samples) values.push_back(smp.values(q, k));
      std::sort(values.begin(), values.end());
      if (values.back() - values.front() < m.resolution(q)) continue;  // settled to solver noise
      for (std::size_t l = 0; l < options.levels.size(); ++l) {
        const double p = options.levels[l];
        const double half = 4.0 * std::sqrt(n * p * (1 - p));
        const auto lo = static_cast<std::size_t>(std::max(0.0, std::floor(n * p - half)));
        const auto hi = static_cast<std::size_t>(std::min(n - 1, std::ceil(n * p + half)));
        const double sq = a.quantiles[l](q, k);
        ++checked;
        if (sq >= values[lo] - 1e-9 && sq <= values[hi] + 1e-9) ++inside;
        EXPECT_GE(sq, values[lo] - 1e-9) << g.quantities[q] << " t=" << g.times(k) << " p=" << p;
        EXPECT_LE(sq, values[hi] + 1e-9) << g.quantities[q] << " t=" << g.times(k) << " p=" << p;
      }
    }
  }
  EXPECT_GT(checked, 30);
  std::printf("surrogate quantiles inside the MC intervals: %d of %d\n", inside, checked);
  // Sizing is the quantile of the trajectory's peak |u|: at least the largest
  // |median| over time, and within the input bounds (inputs are clipped).
  const int u = g.quantity_index("u");
  EXPECT_GT(a.peak_size(u), 0.0);
  EXPECT_LE(a.peak_size(u), 100.0);
  double peak_median = 0;
  for (int k = 0; k < g.instant_count(); ++k) peak_median = std::max(peak_median, std::abs(a.quantiles[1](u, k)));
  EXPECT_GE(a.peak_size(u), peak_median);
}

TEST(SurrogateAnalysis, BoundRiskCountsSaturation) {
  // The CSTR's u1 sits at its bound −1 at t = 0 for every θ: the probability
  // of touching the lower bound there is 1, and 0 for the upper one.
  const Scenario s = testing::shipped_scenario("cstr_paper.toml");
  RunOptions o = s.study;
  o.gpc.points = {3};
  o.gpc.order = 2;
  const Result g = run(s, o);
  SurrogateOptions options;
  options.samples = 5000;
  const SurrogateAnalysis a = analyze_surrogate(s, g, options);
  const int u1 = g.quantity_index("u1");
  EXPECT_EQ(a.p_touch_lower(u1, 0), 1.0);
  EXPECT_EQ(a.p_touch_upper(u1, 0), 0.0);
  EXPECT_EQ(a.p_touch_any(u1), 1.0);
  EXPECT_NEAR(a.peak_size(u1), 1.0, 1e-12);  // clipped to the box, and saturated
  // States never come near their bounds (|CA| ≤ 1 with x0 = 0.27).
  EXPECT_EQ(a.p_touch_any(g.quantity_index("CA")), 0.0);
}

// The analysis written the plain way — Φ row by row from
// PolynomialBasis::evaluate, each value summed term by term, a full sort per
// quantity and instant — gives the same bits as the batched, bucketed,
// threaded one, on 1 and on 2 threads.
TEST(SurrogateAnalysis, EqualsThePlainComputationOnAnyThreadCount) {
  const Scenario s = testing::shipped_scenario("cstr_paper.toml");
  RunOptions o = s.study;
  o.gpc.points = {3};
  o.gpc.order = 2;
  const Result g = run(s, o);
  SurrogateOptions options;
  options.samples = 3001;
  options.touch_tolerance = 0.25;  // wide: some samples touch, others not
  options.threads = 1;
  const SurrogateAnalysis one = analyze_surrogate(s, g, options);
  options.threads = 2;
  const SurrogateAnalysis two = analyze_surrogate(s, g, options);

  const chaos::PolynomialBasis& basis = g.expansion->basis();
  const Eigen::MatrixXd& c = g.expansion->coefficients();
  const int nq = g.quantity_count(), nt = g.instant_count(), nx = s.model->nx();
  const auto n = static_cast<std::size_t>(options.samples);
  std::mt19937_64 rng = seeded_generator(options.seed, 0x5A5A5A5A5A5A5A5AULL);
  Eigen::MatrixXd phi(options.samples, basis.size());
  Eigen::VectorXd xi(basis.dim()), row(basis.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < basis.dim(); ++d) xi(d) = chaos::germ_from_unit(basis.germs()[d], to_unit_interval(rng()));
    basis.evaluate(xi, row);
    phi.row(static_cast<Eigen::Index>(i)) = row.transpose();
  }
  std::vector<double> peak(n * nq, 0.0);
  std::vector<bool> touched(n * nq, false);
  for (int k = 0; k < nt; ++k) {
    for (int q = 0; q < nq; ++q) {
      const double tolerance = options.touch_tolerance * (one.upper_bound(q) - one.lower_bound(q));
      const double low = one.lower_bound(q) + tolerance, high = one.upper_bound(q) - tolerance;
      std::int64_t below = 0, above = 0;
      std::vector<double> v(n);
      for (std::size_t i = 0; i < n; ++i) {
        double sum = 0;
        for (int t = 0; t < basis.size(); ++t) {
          volatile double product = phi(static_cast<Eigen::Index>(i), t) * c(t, k * nq + q);
          sum += product;
        }
        if (q >= nx) sum = std::clamp(sum, one.lower_bound(q), one.upper_bound(q));
        v[i] = sum;
        peak[i * nq + q] = std::max(peak[i * nq + q], std::abs(sum));
        below += sum <= low;
        above += sum >= high;
        if (sum <= low || sum >= high) touched[i * nq + q] = true;
      }
      ASSERT_EQ(one.p_touch_lower(q, k), static_cast<double>(below) / static_cast<double>(n)) << g.quantities[q] << " k=" << k;
      ASSERT_EQ(one.p_touch_upper(q, k), static_cast<double>(above) / static_cast<double>(n)) << g.quantities[q] << " k=" << k;
      std::sort(v.begin(), v.end());
      for (std::size_t l = 0; l < options.levels.size(); ++l) {
        const double position = options.levels[l] * static_cast<double>(n - 1);
        const auto lo = static_cast<std::size_t>(std::floor(position));
        const std::size_t hi = std::min(lo + 1, n - 1);
        const double expected = v[lo] + (position - static_cast<double>(lo)) * (v[hi] - v[lo]);
        ASSERT_EQ(one.quantiles[l](q, k), expected) << g.quantities[q] << " k=" << k << " level " << options.levels[l];
        ASSERT_EQ(two.quantiles[l](q, k), expected);
      }
    }
  }
  EXPECT_EQ(one.p_touch_lower, two.p_touch_lower);
  EXPECT_EQ(one.p_touch_upper, two.p_touch_upper);
  EXPECT_EQ(one.p_touch_any, two.p_touch_any);
  bool some_touch = false;
  for (int q = 0; q < nq; ++q) {
    std::vector<double> p(n);
    std::int64_t touching = 0;
    for (std::size_t i = 0; i < n; ++i) {
      p[i] = peak[i * nq + q];
      touching += touched[i * nq + q];
    }
    EXPECT_EQ(one.p_touch_any(q), static_cast<double>(touching) / static_cast<double>(n)) << g.quantities[q];
    some_touch = some_touch || (touching > 0 && touching < static_cast<std::int64_t>(n));
    std::sort(p.begin(), p.end());
    const double position = options.sizing_probability * static_cast<double>(n - 1);
    const auto lo = static_cast<std::size_t>(std::floor(position));
    EXPECT_EQ(one.peak_size(q), p[lo] + (position - static_cast<double>(lo)) * (p[lo + 1] - p[lo])) << g.quantities[q];
    EXPECT_EQ(two.peak_size(q), one.peak_size(q));
  }
  EXPECT_TRUE(some_touch);  // a quantity that touches a bound in some samples only
}

}  // namespace
}  // namespace hps::uq
