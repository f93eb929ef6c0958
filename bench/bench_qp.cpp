// Latency of one QP subproblem solve at the MPC's sizes (CSTR: n = 38,
// m_e = 20, m_i = 1, 4×4 blocks; Van der Pol: n = 10, m_e = 8), cold and
// warm-started from the solution of a nearby problem (the SQP's situation);
// and the Schur complement of its KKT systems alone.

#include "hps/qp/qp.hpp"
#include "hps/qp/schur_complement.hpp"
#include "tests/qp/mpc_like_qp.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace hps::qp;

// The SQP's situation: a QP, then nearby ones (the next linearizations:
// gradient, defects and curvature changed by ~1 %), each warm-started
// from the first one's solution.
std::vector<QpProblem> nearby(const QpProblem& base, int count, double change) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<QpProblem> out;
  for (int k = 0; k < count; ++k) {
    QpProblem p = base;
    for (int i = 0; i < p.g.size(); ++i) p.g[i] += change * normal(rng) * std::sqrt(p.H(i, i));
    for (int i = 0; i < p.b.size(); ++i) p.b[i] *= 1.0 + change * normal(rng);
    p.H.diagonal() *= 1.0 + change;
    out.push_back(std::move(p));
  }
  return out;
}

template <class Solver = InteriorPointSolver>
void run(benchmark::State& state, const testing::MpcCase& mpc, bool block, WarmStart warm) {
  std::mt19937_64 rng(7);
  const QpProblem base = testing::mpc_qp(mpc, rng, 0.05);
  const std::vector<QpProblem> problems = nearby(base, 16, 0.01);
  Solver solver(base.dimensions());
  QpOptions options;
  options.use_block_structure = block;
  QpSolution base_solution(base.dimensions()), solution(base.dimensions());
  solver.solve(options, base, &base_solution);
  options.warm_start = warm;
  long iterations = 0, solves = 0, failures = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    solution = base_solution;
    state.ResumeTiming();
    const QpSummary summary = solver.solve(options, problems[i], &solution);
    benchmark::DoNotOptimize(solution.z.data());
    iterations += summary.iterations;
    failures += summary.solved() ? 0 : 1;
    ++solves;
    i = (i + 1) % problems.size();
  }
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(solves);
  state.counters["failures"] = static_cast<double>(failures);
}

void BM_CstrBlockCold(benchmark::State& s) { run(s, testing::cstr_case(), true, WarmStart::None); }
void BM_CstrBlockWarm(benchmark::State& s) { run(s, testing::cstr_case(), true, WarmStart::PrimalDual); }
void BM_CstrBlockWarmPrimal(benchmark::State& s) { run(s, testing::cstr_case(), true, WarmStart::Primal); }
void BM_CstrDenseCold(benchmark::State& s) { run(s, testing::cstr_case(), false, WarmStart::None); }
void BM_VdpBlockCold(benchmark::State& s) { run(s, testing::vdp_case(), true, WarmStart::None); }
void BM_VdpBlockWarm(benchmark::State& s) { run(s, testing::vdp_case(), true, WarmStart::PrimalDual); }
void BM_VdpDenseCold(benchmark::State& s) { run(s, testing::vdp_case(), false, WarmStart::None); }
// The dual active-set method (ActiveSetSolver; iterations = working-set changes).
void BM_CstrActiveSetCold(benchmark::State& s) { run<ActiveSetSolver>(s, testing::cstr_case(), true, WarmStart::None); }
void BM_CstrActiveSetWarm(benchmark::State& s) {
  run<ActiveSetSolver>(s, testing::cstr_case(), true, WarmStart::PrimalDual);
}
void BM_VdpActiveSetCold(benchmark::State& s) { run<ActiveSetSolver>(s, testing::vdp_case(), true, WarmStart::None); }
void BM_VdpActiveSetWarm(benchmark::State& s) {
  run<ActiveSetSolver>(s, testing::vdp_case(), true, WarmStart::PrimalDual);
}

BENCHMARK(BM_CstrBlockCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CstrBlockWarm)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CstrBlockWarmPrimal)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CstrDenseCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_VdpBlockCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_VdpBlockWarm)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_VdpDenseCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CstrActiveSetCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CstrActiveSetWarm)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_VdpActiveSetCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_VdpActiveSetWarm)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The Schur complement alone at the CSTR's size (W 21 × 38, random): S = W Wᵀ,
// and S's Cholesky factor, whichever clone (AVX-512, AVX2, SSE2) this CPU runs.
void schur_complement(benchmark::State& state, bool factor) {
  detail::SchurComplement schur(21, 38);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (Eigen::Index j = 0; j < schur.w().cols(); ++j)
    for (Eigen::Index i = 0; i < schur.w().rows(); ++i) schur.w()(i, j) = normal(rng);
  for (auto _ : state) {
    schur.form();
    if (factor) {
      schur.diagonal_shift().setOnes();
      benchmark::DoNotOptimize(schur.factor());
    }
    benchmark::ClobberMemory();
  }
}
void BM_SchurForm21x38(benchmark::State& s) { schur_complement(s, false); }
void BM_SchurFormAndFactor21x38(benchmark::State& s) { schur_complement(s, true); }
BENCHMARK(BM_SchurForm21x38)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_SchurFormAndFactor21x38)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
