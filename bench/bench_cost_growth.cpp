// How the cost of one closed loop grows, so a user can predict it for their
// own plant (the SQP backend, θ at the means, the ClosedLoop built outside the
// timed region):
//   Nodes/N:      the Van der Pol file's loop (111 solves) with N LGL nodes,
//                 N = 4, 6, 10, 16, 24, 32, 40, 48;
//   States/nx:    bench/oscillator_chain.hpp with m = 1, 2, 3, 5, 7, 10, 15,
//                 20 oscillators (nx = 2 m, nu = m) at N = 4, 31 solves.
// After the usual table, one per sweep: the median CPU time per closed loop
// and per SQP iteration at each size (the iterations per solve change with
// N), and the exponent b of a least-squares fit t ≈ c · size^b on log–log
// axes.

// The exact Hessian runs a model's dynamics in SecondOrderScalar<nx + nu>:
// at nx = 30 and 40 a fixed-size vector of those exceeds Eigen's default
// limit of 128 KB for one object on the stack (nx = 40: 605 KB). This
// binary runs its loops on the main thread (8 MB of stack), so it lifts the
// limit for the chain models it instantiates here.
#define EIGEN_STACK_ALLOCATION_LIMIT (4 << 20)

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_support.hpp"
#include "bench/oscillator_chain.hpp"
#include "hps/io/scenario_file.hpp"
#include "hps/mpc/autodiff_model.hpp"

namespace {

// The scenario text of an m-oscillator chain at N nodes: the Van der Pol
// file's settings (weights, horizon, sample time, terminal level) repeated
// per oscillator, an LQR terminal gain, x0 = 1 for every state, T = 3 s.
std::string chain_scenario(int m, int nodes) {
  auto repeat = [](int count, const std::string& value) {
    std::string s = "[";
    for (int i = 0; i < count; ++i) s += (i ? ", " : "") + value;
    return s + "]";
  };
  return "[model]\nname = \"oscillator_chain_" + std::to_string(m) +
         "\"\n"
         "[parameters.A]\ndistribution = \"uniform\"\nlower = -0.01\nupper = 0.01\n"
         "[parameters.B]\ndistribution = \"uniform\"\nlower = 0.0\nupper = 0.2\n"
         "[mpc]\nnodes = " +
         std::to_string(nodes) +
         "\nhorizon = 0.6\nsample_time = 0.1\nfinal_time = 3.0\n"
         "Q = " + repeat(2 * m, "1000.0") + "\nR = " + repeat(m, "1e-4") + "\nx0 = " + repeat(2 * m, "1.0") +
         "\nstate_scale = " + repeat(2 * m, "1.0") + "\ninput_scale = " + repeat(m, "100.0") +
         "\n[mpc.terminal]\ngain = \"lqr\"\nlevel = 10.0\n[solver]\nname = \"sqp\"\n";
}

template <int... M>
hps::mpc::ModelRegistry chain_models(std::integer_sequence<int, M...>) {
  hps::mpc::ModelRegistry r;
  (r.add("oscillator_chain_" + std::to_string(M), [] { return hps::mpc::make_model(hps::bench::OscillatorChain<M>{}); }),
   ...);
  return r;
}
const std::vector<int> kChains = {1, 2, 3, 5, 7, 10, 15, 20};
const std::vector<int> kNodes = {4, 6, 10, 16, 24, 32, 40, 48};

void closed_loop(benchmark::State& state, const hps::uq::Scenario& s) {
  hps::mpc::ClosedLoop loop(s.model, s.problem, s.mpc);
  hps::mpc::ClosedLoopResult r;
  double solves = 0, iterations = 0;
  for (auto _ : state) {
    r = loop.run(s.nominal_theta);
    solves += r.summary.solves();
    iterations += r.summary.total_iterations();
  }
  if (r.failed) state.SkipWithError(("the nominal closed loop failed: " + r.failure).c_str());
  state.counters["solves"] = benchmark::Counter(solves, benchmark::Counter::kAvgIterations);
  state.counters["mean_iterations"] = solves > 0 ? iterations / solves : 0.0;
}

// Least-squares slope of log t against log size.
double exponent(const std::vector<std::pair<double, double>>& points) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [size, t] : points) {
    const double x = std::log(size), y = std::log(t);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = static_cast<double>(points.size());
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

class GrowthReporter : public benchmark::ConsoleReporter {
 public:
  GrowthReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& run : reports) {
      if (run.error_occurred || run.run_type != Run::RT_Aggregate || run.aggregate_name != "median") continue;
      const std::string& name = run.run_name.function_name;  // "Growth/<sweep>:<size>"
      const auto colon = name.rfind(':');
      const auto counter = [&](const char* key) {
        const auto it = run.counters.find(key);
        return it == run.counters.end() ? 0.0 : it->second.value;
      };
      // CPU time of the (single-threaded) loop: on a shared machine the wall
      // clock also counts the other processes' turns.
      const double ms = run.GetAdjustedCPUTime(), iterations = counter("solves") * counter("mean_iterations");
      sweeps_[name.substr(0, colon)].push_back(
          {std::stod(name.substr(colon + 1)), ms, counter("mean_iterations"), iterations > 0 ? ms / iterations : 0.0});
    }
  }

  void Finalize() override {
    std::printf("\nCost growth (medians of CPU time; exponent b of a fit t ~ size^b)\n");
    for (const auto& [sweep, rows] : sweeps_) {
      std::printf("%s\n  %6s %12s %14s %16s\n", sweep.c_str(), "size", "ms per loop", "SQP it./solve",
                  "us per SQP it.");
      std::vector<std::pair<double, double>> per_loop, per_iteration;
      for (const Row& r : rows) {
        std::printf("  %6.0f %12.3f %14.2f %16.2f\n", r.size, r.ms, r.iterations_per_solve, 1e3 * r.ms_per_iteration);
        per_loop.push_back({r.size, r.ms});
        per_iteration.push_back({r.size, r.ms_per_iteration});
      }
      if (rows.size() > 1) {
        std::printf("  exponent b: per loop %.2f, per SQP iteration %.2f\n", exponent(per_loop), exponent(per_iteration));
      }
    }
    std::fflush(stdout);
  }

 private:
  struct Row {
    double size, ms, iterations_per_solve, ms_per_iteration;
  };
  std::map<std::string, std::vector<Row>> sweeps_;
};

void register_benchmarks() {
  const hps::uq::Scenario vdp = hps::bench::load(hps::bench::kScenarioFiles[1]);
  for (const int n : kNodes) {
    hps::uq::Scenario s = vdp;
    s.problem.nodes = n;
    auto* b = benchmark::RegisterBenchmark(("Growth/vdp_nodes:" + std::to_string(n)).c_str(),
                                           [s](benchmark::State& state) { closed_loop(state, s); });
    hps::bench::report_medians(b, 5)->Unit(benchmark::kMillisecond);
  }
  static const hps::mpc::ModelRegistry chains = chain_models(std::integer_sequence<int, 1, 2, 3, 5, 7, 10, 15, 20>{});
  for (const int m : kChains) {
    const hps::uq::Scenario s = hps::io::parse_scenario(chain_scenario(m, 4), "chain", chains);
    auto* b = benchmark::RegisterBenchmark(("Growth/chain_states:" + std::to_string(2 * m)).c_str(),
                                           [s](benchmark::State& state) { closed_loop(state, s); });
    hps::bench::report_medians(b, 5)->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  hps::bench::note_command_line(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_benchmarks();
  GrowthReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
