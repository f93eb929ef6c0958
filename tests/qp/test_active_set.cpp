// The dual active-set solver against independent answers: active-set
// enumeration (tests/qp/reference_qp), closed forms, the interior-point
// solver on MPC-shaped QPs; warm starts from right and wrong working sets;
// infeasible and degenerate problems.

#include "hps/qp/qp.hpp"
#include "tests/qp/mpc_like_qp.hpp"
#include "tests/qp/reference_qp.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hps::qp {
namespace {

QpOptions active_set_options(WarmStart warm = WarmStart::None) {
  QpOptions options;
  options.validate_input = true;
  options.warm_start = warm;
  return options;
}

void expect_matches(const QpSolution& got, const testing::ReferenceSolution& ref, int trial) {
  // An exact method: agreement to rounding, degenerate or not, in z; the
  // multipliers are unique only away from degeneracy.
  EXPECT_LE((got.z - ref.solution.z).lpNorm<Eigen::Infinity>(), 1e-8) << "trial " << trial;
  if (ref.margin > 1e-3) {
    EXPECT_LE((got.y - ref.solution.y).lpNorm<Eigen::Infinity>(), 1e-7) << trial;
    EXPECT_LE((got.lambda - ref.solution.lambda).lpNorm<Eigen::Infinity>(), 1e-7) << trial;
    EXPECT_LE((got.bound_lower - ref.solution.bound_lower).lpNorm<Eigen::Infinity>(), 1e-7) << trial;
    EXPECT_LE((got.bound_upper - ref.solution.bound_upper).lpNorm<Eigen::Infinity>(), 1e-7) << trial;
  }
}

void expect_kkt(const QpProblem& problem, const QpSolution& solution, double tol, int trial) {
  const QpKktResiduals kkt = kkt_residuals(problem, solution);
  EXPECT_LE(kkt.stationarity, tol) << trial;
  EXPECT_LE(kkt.equality, tol) << trial;
  EXPECT_LE(kkt.inequality, tol) << trial;
  EXPECT_LE(kkt.bounds, tol) << trial;
  EXPECT_LE(kkt.dual_feasibility, tol) << trial;
  EXPECT_LE(kkt.complementarity, tol) << trial;
}

TEST(QpActiveSet, ColdMatchesActiveSetEnumeration) {
  std::mt19937_64 rng(20261216);
  std::uniform_int_distribution<int> size(1, 8);
  int with_active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = size(rng);
    const int me = std::uniform_int_distribution<int>(0, std::max(0, n - 2))(rng);
    const int mi = std::uniform_int_distribution<int>(0, 2)(rng);
    const QpProblem problem = testing::random_strictly_convex_qp(n, me, mi, rng);
    const testing::ReferenceSolution ref = testing::enumerate_active_sets(problem);
    ASSERT_TRUE(ref.found) << trial;
    ActiveSetSolver solver(problem.dimensions());
    QpSolution solution(problem.dimensions());
    const QpSummary summary = solver.solve(active_set_options(), problem, &solution);
    ASSERT_EQ(summary.status, QpStatus::Solved) << "trial " << trial << ": " << summary.full_report();
    expect_matches(solution, ref, trial);
    expect_kkt(problem, solution, 1e-9, trial);
    with_active += (solution.bound_lower.sum() + solution.bound_upper.sum() + solution.lambda.sum()) > 0 ? 1 : 0;
  }
  EXPECT_GT(with_active, 100) << "the instances must exercise the working set";
}

TEST(QpActiveSet, WarmFromTheSolutionTakesNoChangeAndFromWrongGuessesStillSolves) {
  std::mt19937_64 rng(77);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = std::uniform_int_distribution<int>(2, 8)(rng);
    const int me = std::uniform_int_distribution<int>(0, n - 2)(rng);
    const int mi = std::uniform_int_distribution<int>(0, 2)(rng);
    const QpProblem problem = testing::random_strictly_convex_qp(n, me, mi, rng);
    const testing::ReferenceSolution ref = testing::enumerate_active_sets(problem);
    ASSERT_TRUE(ref.found) << trial;
    ActiveSetSolver solver(problem.dimensions());

    // The exact solution as the guess: its working set is right.
    QpSolution solution = ref.solution;
    QpSummary summary = solver.solve(active_set_options(WarmStart::PrimalDual), problem, &solution);
    ASSERT_EQ(summary.status, QpStatus::Solved) << trial << ": " << summary.full_report();
    if (ref.margin > 1e-6) {
      EXPECT_EQ(summary.iterations, 0) << trial;
    }
    expect_matches(solution, ref, trial);

    // Wrong working sets: random multipliers (every bound and row guessed
    // active or not at random, some pulling the wrong way after the solve).
    std::uniform_real_distribution<double> coin(0.0, 1.0);
    for (int guess = 0; guess < 3; ++guess) {
      QpSolution wrong(problem.dimensions());
      for (int i = 0; i < n; ++i) {
        wrong.bound_lower(i) = coin(rng) < 0.4 ? 10.0 * coin(rng) : 0.0;
        wrong.bound_upper(i) = coin(rng) < 0.4 ? 10.0 * coin(rng) : 0.0;
      }
      for (int j = 0; j < mi; ++j) wrong.lambda(j) = coin(rng) < 0.5 ? 5.0 : 0.0;
      wrong.z = ref.solution.z + Eigen::VectorXd::Random(n);
      summary = solver.solve(active_set_options(WarmStart::PrimalDual), problem, &wrong);
      ASSERT_EQ(summary.status, QpStatus::Solved) << trial << "/" << guess << ": " << summary.full_report();
      expect_matches(wrong, ref, trial);
      expect_kkt(problem, wrong, 1e-9, trial);
    }
  }
}

TEST(QpActiveSet, ClosedFormProjectionOntoABox) {
  // min ½‖z − c‖² on [0, 1]³: z = clamp(c), ν = the clamped distance.
  QpProblem p(QpDimensions{3, 0, 0, {1, 1, 1}});
  p.H.setIdentity();
  const Eigen::Vector3d c(-0.5, 0.25, 3.0);
  p.g = -c;
  p.lower.setZero();
  p.upper.setOnes();
  ActiveSetSolver solver(p.dimensions());
  QpSolution s(p.dimensions());
  const QpSummary summary = solver.solve(active_set_options(), p, &s);
  ASSERT_TRUE(summary.solved()) << summary.full_report();
  EXPECT_EQ(summary.iterations, 2);  // two bounds join, nothing leaves
  EXPECT_NEAR(s.z(0), 0.0, 1e-15);
  EXPECT_NEAR(s.z(1), 0.25, 1e-15);
  EXPECT_NEAR(s.z(2), 1.0, 1e-15);
  EXPECT_NEAR(s.bound_lower(0), 0.5, 1e-15);
  EXPECT_NEAR(s.bound_upper(2), 2.0, 1e-15);
}

TEST(QpActiveSet, InfeasibleProblemsAreReportedWithACertificate) {
  // z1 + z2 = 3 with 0 ≤ z ≤ 1; and C row z1 ≤ −1 with z1 ≥ 0.
  QpProblem a(QpDimensions{2, 1, 0, {1, 1}});
  a.H.setIdentity();
  a.A << 1, 1;
  a.b << 3;
  a.lower.setZero();
  a.upper.setOnes();
  QpProblem b(QpDimensions{2, 0, 1, {}});
  b.H.setIdentity();
  b.C << 1, 0;
  b.d << -1;
  b.lower << 0, -infinity();
  QpProblem c(QpDimensions{1, 0, 0, {1}});
  c.H.setIdentity();
  c.lower << 1;
  c.upper << 0;
  for (const QpProblem* p : {&a, &b, &c}) {
    ActiveSetSolver solver(p->dimensions());
    QpSolution s(p->dimensions());
    const QpSummary summary = solver.solve(active_set_options(), *p, &s);
    ASSERT_EQ(summary.status, QpStatus::Infeasible) << summary.full_report();
    // Farkas: Aᵀy + Cᵀλ − ν_l + ν_u = 0, multipliers ≥ 0, bᵀy + dᵀλ − lᵀν_l + uᵀν_u < 0.
    Eigen::VectorXd combination = -s.bound_lower + s.bound_upper;
    double rhs = 0.0;
    if (p->num_equalities() > 0) combination += p->A.transpose() * s.y, rhs += p->b.dot(s.y);
    if (p->num_inequalities() > 0) combination += p->C.transpose() * s.lambda, rhs += p->d.dot(s.lambda);
    for (int i = 0; i < p->num_variables(); ++i) {
      if (s.bound_lower(i) > 0) rhs -= p->lower(i) * s.bound_lower(i);
      if (s.bound_upper(i) > 0) rhs += p->upper(i) * s.bound_upper(i);
    }
    EXPECT_LE(combination.lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_LT(rhs, -0.1);
    if (s.lambda.size() > 0) {
      EXPECT_GE(s.lambda.minCoeff(), 0.0);
    }
    EXPECT_GE(s.bound_lower.minCoeff(), 0.0);
    EXPECT_GE(s.bound_upper.minCoeff(), 0.0);
    EXPECT_NEAR(std::max({s.y.size() ? s.y.lpNorm<Eigen::Infinity>() : 0.0, s.lambda.size() ? s.lambda.lpNorm<Eigen::Infinity>() : 0.0,
                          s.bound_lower.lpNorm<Eigen::Infinity>(), s.bound_upper.lpNorm<Eigen::Infinity>()}),
                1.0, 1e-12);
  }
}

TEST(QpActiveSet, DegenerateProblems) {
  // A weakly active bound (multiplier 0 at the bound) and a C row that
  // duplicates it: solved exactly, the point is unique.
  QpProblem weak(QpDimensions{2, 0, 1, {2}});
  weak.H.setIdentity();
  weak.g << -1, 2;         // unconstrained minimizer (1, −2)
  weak.C << 0, -1;         // −z2 ≤ 2, i.e. z2 ≥ −2: active at the minimizer, multiplier 0
  weak.d << 2;
  weak.upper << 1, infinity();  // z1 ≤ 1: active, multiplier 0
  weak.lower << -infinity(), -2;  // the same as the row
  for (const WarmStart warm : {WarmStart::None, WarmStart::PrimalDual}) {
    ActiveSetSolver solver(weak.dimensions());
    QpSolution s(weak.dimensions());
    s.lambda << 1.0;  // the guess: row and bound both active (dependent)
    s.bound_lower << 0, 1;
    s.bound_upper << 1, 0;
    const QpSummary summary = solver.solve(active_set_options(warm), weak, &s);
    ASSERT_EQ(summary.status, QpStatus::Solved) << summary.full_report();
    EXPECT_NEAR(s.z(0), 1.0, 1e-14);
    EXPECT_NEAR(s.z(1), -2.0, 1e-14);
    expect_kkt(weak, s, 1e-13, 0);
  }
  // Dependent equalities are the interior-point solver's job: reported.
  QpProblem dependent(QpDimensions{2, 2, 0, {2}});
  dependent.H.setIdentity();
  dependent.A << 1, 1, 2, 2;
  dependent.b << 1, 2;
  ActiveSetSolver solver(dependent.dimensions());
  QpSolution s(dependent.dimensions());
  const QpSummary summary = solver.solve(active_set_options(), dependent, &s);
  EXPECT_EQ(summary.status, QpStatus::NumericalError);
  EXPECT_NE(std::string(summary.message).find("dependent equalities"), std::string::npos) << summary.message;
  // H not positive definite: reported, not solved.
  QpProblem indefinite(QpDimensions{2, 0, 0, {2}});
  indefinite.H << 1, 0, 0, -1;
  ActiveSetSolver solver2(indefinite.dimensions());
  QpSolution s2(indefinite.dimensions());
  EXPECT_EQ(solver2.solve(active_set_options(), indefinite, &s2).status, QpStatus::NumericalError);
}

TEST(QpActiveSet, AgreesWithTheInteriorPointSolverOnMpcQps) {
  std::mt19937_64 rng(5);
  for (const auto& mpc : {testing::cstr_case(), testing::vdp_case()}) {
    for (int trial = 0; trial < 20; ++trial) {
      const QpProblem problem = testing::mpc_qp(mpc, rng, 0.05 * (trial % 4));
      InteriorPointSolver ipm(problem.dimensions());
      ActiveSetSolver as(problem.dimensions());
      QpSolution reference(problem.dimensions()), cold(problem.dimensions());
      ASSERT_TRUE(ipm.solve(active_set_options(), problem, &reference).solved());
      const QpSummary summary = as.solve(active_set_options(), problem, &cold);
      ASSERT_TRUE(summary.solved()) << summary.full_report();
      EXPECT_LE((cold.z - reference.z).lpNorm<Eigen::Infinity>(), 1e-7) << trial;
      expect_kkt(problem, cold, 1e-9, trial);
      // Warm from the interior point's answer (its tiny inactive
      // multipliers must not count as active).
      QpSolution warm = reference;
      const QpSummary warm_summary = as.solve(active_set_options(WarmStart::PrimalDual), problem, &warm);
      ASSERT_TRUE(warm_summary.solved()) << warm_summary.full_report();
      EXPECT_LE(warm_summary.iterations, 1) << trial;
      EXPECT_LE((warm.z - cold.z).lpNorm<Eigen::Infinity>(), 1e-9) << trial;
    }
  }
}

TEST(QpActiveSet, IterationCapAndSizeErrorsAreReported) {
  QpProblem p(QpDimensions{3, 0, 0, {3}});
  p.H.setIdentity();
  p.g << 5, 5, 5;
  p.lower.setZero();
  QpOptions options = active_set_options();
  options.max_iterations = 1;
  ActiveSetSolver solver(p.dimensions());
  QpSolution s(p.dimensions());
  EXPECT_EQ(solver.solve(options, p, &s).status, QpStatus::MaxIterations);
  QpSolution wrong_size(QpDimensions{2, 0, 0, {}});
  EXPECT_EQ(solver.solve(active_set_options(), p, &wrong_size).status, QpStatus::InvalidInput);
}

}  // namespace
}  // namespace hps::qp
