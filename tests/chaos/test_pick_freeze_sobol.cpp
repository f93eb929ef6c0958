// Sobol indices by the pick-freeze Monte Carlo estimators against the
// Ishigami function's closed forms: the point estimates at a large N, the
// bootstrap intervals' coverage over repetitions, and independence from how
// the outputs are spread over threads.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "hps/chaos/pick_freeze_sobol.hpp"

namespace {

using hps::chaos::PickFreezeOptions;
using hps::chaos::pick_freeze_sobol;

constexpr double kA = 7.0, kB = 0.1;
constexpr double kPi = std::numbers::pi;

double ishigami(const Eigen::Vector3d& x) {
  return std::sin(x(0)) + kA * std::pow(std::sin(x(1)), 2) + kB * std::pow(x(2), 4) * std::sin(x(0));
}

// The closed forms (Ishigami & Homma 1990; Sobol' & Levitan 1999).
struct IshigamiIndices {
  Eigen::Vector3d first, total;
};
IshigamiIndices ishigami_indices() {
  const double pi4 = std::pow(kPi, 4), pi8 = std::pow(kPi, 8);
  const double v1 = 0.5 * std::pow(1.0 + kB * pi4 / 5.0, 2), v2 = kA * kA / 8.0;
  const double v13 = kB * kB * pi8 * (1.0 / 18.0 - 1.0 / 50.0);
  const double v = v1 + v2 + v13;
  return {Eigen::Vector3d(v1 / v, v2 / v, 0.0), Eigen::Vector3d((v1 + v13) / v, v2 / v, v13 / v)};
}

struct Design {
  Eigen::MatrixXd a, b;
  std::vector<Eigen::MatrixXd> ab;
};

// Two outputs: the Ishigami function and 3 + 2× it (same indices).
Design ishigami_design(int n, std::uint64_t seed) {
  std::mt19937_64 stream(seed);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  Eigen::MatrixXd xa(3, n), xb(3, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 3; ++i) xa(i, j) = u(stream);
    for (int i = 0; i < 3; ++i) xb(i, j) = u(stream);
  }
  const auto values = [&](const Eigen::MatrixXd& x) {
    Eigen::MatrixXd f(2, n);
    for (int j = 0; j < n; ++j) {
      f(0, j) = ishigami(x.col(j));
      f(1, j) = 3.0 + 2.0 * f(0, j);
    }
    return f;
  };
  Design d{values(xa), values(xb), {}};
  for (int i = 0; i < 3; ++i) {
    Eigen::MatrixXd x = xa;
    x.row(i) = xb.row(i);
    d.ab.push_back(values(x));
  }
  return d;
}

TEST(PickFreezeSobol, IshigamiIndicesAtLargeSample) {
  const Design d = ishigami_design(40000, 11);
  PickFreezeOptions o;
  o.bootstrap_resamples = 50;
  const auto s = pick_freeze_sobol(d.a, d.b, d.ab, o);
  const IshigamiIndices exact = ishigami_indices();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.first(0, i), exact.first(i), 0.02) << "S" << i + 1;
    EXPECT_NEAR(s.total(0, i), exact.total(i), 0.02) << "ST" << i + 1;
    EXPECT_LT(s.first_low(0, i), s.first(0, i));
    EXPECT_GT(s.first_high(0, i), s.first(0, i));
    // An affine map of the output leaves every index as it is.
    EXPECT_NEAR(s.first(1, i), s.first(0, i), 1e-9);
    EXPECT_NEAR(s.total(1, i), s.total(0, i), 1e-9);
  }
}

TEST(PickFreezeSobol, BootstrapIntervalsCoverTheClosedFormsOverRepetitions) {
  const IshigamiIndices exact = ishigami_indices();
  constexpr int repetitions = 100;
  int covered_total = 0, trials = 0;
  std::vector<int> covered_first(3, 0), covered_tot(3, 0);
  for (int r = 0; r < repetitions; ++r) {
    const Design d = ishigami_design(1000, 1000 + static_cast<std::uint64_t>(r));
    PickFreezeOptions o;
    o.seed = 7 + static_cast<std::uint64_t>(r);
    const auto s = pick_freeze_sobol(d.a, d.b, d.ab, o);
    for (int i = 0; i < 3; ++i) {
      const bool f = s.first_low(0, i) <= exact.first(i) && exact.first(i) <= s.first_high(0, i);
      const bool t = s.total_low(0, i) <= exact.total(i) && exact.total(i) <= s.total_high(0, i);
      covered_first[i] += f;
      covered_tot[i] += t;
      covered_total += f + t;
      trials += 2;
    }
  }
  // Binomial(100, 0.95) falls below 85 with probability < 1e-4.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(covered_first[i], 85) << "S" << i + 1;
    EXPECT_GE(covered_tot[i], 85) << "ST" << i + 1;
  }
  // Intervals too wide would cover nearly always: at most 99 % of 600.
  EXPECT_LE(covered_total, trials * 99 / 100);
}

TEST(PickFreezeSobol, SameBitsWhateverTheThreads) {
  const Design d = ishigami_design(500, 3);
  const auto serial = pick_freeze_sobol(d.a, d.b, d.ab);
  PickFreezeOptions o;
  o.parallel_for = [](int n, const std::function<void(int)>& body) {
    std::vector<std::thread> threads;
    for (int k = 0; k < n; ++k) threads.emplace_back(body, k);
    for (auto& t : threads) t.join();
  };
  const auto parallel = pick_freeze_sobol(d.a, d.b, d.ab, o);
  EXPECT_EQ(serial.first, parallel.first);
  EXPECT_EQ(serial.total_low, parallel.total_low);
  EXPECT_EQ(serial.total_high, parallel.total_high);
}

TEST(PickFreezeSobol, ConstantOutputHasNoIndicesAndBadInputIsRefused) {
  Design d = ishigami_design(100, 5);
  d.a.row(1).setConstant(2.0);
  d.b.row(1).setConstant(2.0);
  for (auto& m : d.ab) m.row(1).setConstant(2.0);
  const auto s = pick_freeze_sobol(d.a, d.b, d.ab);
  EXPECT_TRUE(s.first.row(1).array().isNaN().all());
  EXPECT_TRUE(s.total_high.row(1).array().isNaN().all());
  EXPECT_THROW(pick_freeze_sobol(d.a, d.b.leftCols(50), d.ab), std::invalid_argument);
  PickFreezeOptions o;
  o.confidence = 1.0;
  EXPECT_THROW(pick_freeze_sobol(d.a, d.b, d.ab, o), std::invalid_argument);
}

}  // namespace
