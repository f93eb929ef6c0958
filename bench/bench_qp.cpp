// Latency of one QP subproblem solve at the MPC's sizes (CSTR: n = 38,
// m_e = 20, m_i = 1, 4×4 blocks; Van der Pol: n = 10, m_e = 8), cold and
// warm-started from the solution of a nearby problem (the SQP's situation).

#include "engine/mpc/qp/qp.hpp"
#include "tests/mpc/qp/mpc_like_qp.hpp"

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

namespace {

using namespace hps::mpc::qp;

// A family of nearby problems: the same MPC step at slightly different
// linearizations, like successive SQP iterations.
std::vector<QpProblem> family(const testing::MpcCase& mpc, int count, double perturbation) {
  std::mt19937_64 rng(42);
  std::vector<QpProblem> out;
  for (int i = 0; i < count; ++i) out.push_back(testing::mpc_qp(mpc, rng, perturbation));
  return out;
}

void run(benchmark::State& state, const testing::MpcCase& mpc, bool block, WarmStart warm) {
  const std::vector<QpProblem> problems = family(mpc, 16, 0.05);
  QpProblem base = testing::mpc_qp(mpc, *std::make_unique<std::mt19937_64>(7), 0.05);
  InteriorPointSolver solver(base.dimensions());
  QpOptions options;
  options.use_block_structure = block;
  QpSolution base_solution(base.dimensions()), solution(base.dimensions());
  solver.solve(options, base, &base_solution);
  options.warm_start = warm;
  long iterations = 0, solves = 0, failures = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    solution = base_solution;  // warm start from the neighbouring problem's solution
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

BENCHMARK(BM_CstrBlockCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CstrBlockWarm)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CstrBlockWarmPrimal)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CstrDenseCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_VdpBlockCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_VdpBlockWarm)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_VdpDenseCold)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
