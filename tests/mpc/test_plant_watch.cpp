#include <gtest/gtest.h>

#include <cmath>

#include "hps/mpc/autodiff_model.hpp"
#include "hps/mpc/plant.hpp"
#include "tests/support/test_models.hpp"

// The plant's watch between sample instants on the free damped oscillator
// ṗ = v, v̇ = −θp − 0.5v (test_models.hpp), from p = 1, v = 0: its troughs are
// at t_j = (2j − 1)π/ω_d with p = −exp(−t_j/4), ω_d = √(θ − 1/16), closed forms
// the extremum must match; and the watch must not change the integration.

namespace hps::mpc {
namespace {

constexpr double kStiffness = 100.0;  // ω ≈ 10 rad/s: two troughs inside one interval of 1 s

double damped_frequency() { return std::sqrt(kStiffness - 1.0 / 16.0); }
double trough_time(int j) { return (2 * j - 1) * M_PI / damped_frequency(); }
double trough_value(int j) { return -std::exp(-trough_time(j) / 4.0); }

struct Interval {
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 0.0);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd theta = Eigen::VectorXd::Constant(1, kStiffness);
};

PlantWatch lowest_p(double from, double to, bool interpolate) {
  PlantWatch w;
  w.state = 0;
  w.maximum = false;
  w.from = from;
  w.to = to;
  w.interpolate = interpolate;
  return w;
}

TEST(PlantWatch, DenseOutputFindsTheTroughBetweenAcceptedSteps) {
  Plant plant(make_model(testing::LinearOscillator{}), 1e-12);
  Interval a;
  const WatchedExtremum e = plant.advance_watching(a.x, a.u, a.theta, 1.0, 0.0, 1.0, lowest_p(0.0, 1.0, true));
  EXPECT_NEAR(e.value, trough_value(1), 1e-10);
  EXPECT_NEAR(e.time, trough_time(1), 1e-6);
}

TEST(PlantWatch, OnlyTheWindowCountsAndItsEdgesAreInterpolated) {
  Plant plant(make_model(testing::LinearOscillator{}), 1e-12);
  Interval a;
  // The first trough is outside [0.5, 1]: the second one is the lowest there.
  const WatchedExtremum second = plant.advance_watching(a.x, a.u, a.theta, 1.0, 0.0, 1.0, lowest_p(0.5, 1.0, true));
  EXPECT_NEAR(second.value, trough_value(2), 1e-10);
  EXPECT_NEAR(second.time, trough_time(2), 1e-6);
  // Ending before the first trough, where p still falls: the lowest is at the
  // window's end, p(0.25) = e^{−t/4}(cos ω_d t + sin(ω_d t)/(4ω_d)).
  Interval b;
  const WatchedExtremum edge = plant.advance_watching(b.x, b.u, b.theta, 1.0, 0.0, 1.0, lowest_p(0.0, 0.25, true));
  const double wd = damped_frequency(), t = 0.25;
  EXPECT_NEAR(edge.value, std::exp(-t / 4) * (std::cos(wd * t) + std::sin(wd * t) / (4 * wd)), 1e-10);
  EXPECT_EQ(edge.time, 0.25);
  // Loop times: the same interval starting at t = 10 s.
  Interval c;
  const WatchedExtremum later = plant.advance_watching(c.x, c.u, c.theta, 1.0, 10.0, 11.0, lowest_p(10.5, 11.0, true));
  EXPECT_NEAR(later.value, trough_value(2), 1e-10);
  EXPECT_NEAR(later.time, 10.0 + trough_time(2), 1e-6);
  // Nothing of the interval in the window.
  Interval d;
  const WatchedExtremum none = plant.advance_watching(d.x, d.u, d.theta, 1.0, 0.0, 1.0, lowest_p(2.0, 3.0, true));
  EXPECT_TRUE(std::isnan(none.value) && std::isnan(none.time));
}

TEST(PlantWatch, AcceptedStepsAloneLieBetweenTheEndsAndTheTrueTrough) {
  Plant plant(make_model(testing::LinearOscillator{}), 1e-12);
  Interval a;
  const WatchedExtremum steps = plant.advance_watching(a.x, a.u, a.theta, 1.0, 0.0, 1.0, lowest_p(0.0, 1.0, false));
  EXPECT_GE(steps.value, trough_value(1));
  EXPECT_LT(steps.value, std::min(1.0, a.x(0)));
  // The accepted steps of a tight tolerance are dense enough to be close.
  EXPECT_NEAR(steps.value, trough_value(1), 1e-3);
}

TEST(PlantWatch, WatchingDoesNotChangeTheStateReached) {
  Plant plant(make_model(testing::LinearOscillator{}), 1e-12);
  Interval plain, watched, stepped;
  plant.advance(plain.x, plain.u, plain.theta, 1.0);
  plant.advance_watching(watched.x, watched.u, watched.theta, 1.0, 0.0, 1.0, lowest_p(0.0, 1.0, true));
  plant.advance_watching(stepped.x, stepped.u, stepped.theta, 1.0, 0.0, 1.0, lowest_p(0.0, 1.0, false));
  EXPECT_EQ(plain.x, watched.x);
  EXPECT_EQ(plain.x, stepped.x);
}

}  // namespace
}  // namespace hps::mpc
