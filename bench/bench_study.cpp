// Whole studies, uq::run, at 1 and 2 threads, per scenario, method and
// backend, with sample counts small enough that one run takes seconds:
//   CSTR: gPC on a 3 × 3 Gauss–Hermite grid (order 2), MC with 8 draws;
//   Van der Pol: gPC on the file's 20 × 20 Gauss–Legendre grid (order 19),
//   MC with 100 draws;
// and, on the SQP only (SLSQP would take minutes), the CSTR file's own gPC
// grid (6 × 6, order 5) and an MC of 400 draws: 8 or 9 CSTR samples cannot
// show a 2-thread speed-up above 1.8.
// Times are wall-clock (the process' CPU time is the CPU column). After the
// usual table, a second one gives the 2-thread speed-up from the medians.
//
// Then, for the SQP studies, the speed-up from interleaved pairs (--pairs=N,
// default 7; 0: none; the --benchmark_filter applies): each pair runs the
// study on 1 and then on 2 threads, so both see the machine of the same few
// seconds. Google Benchmark runs all repetitions of one thread count before
// the other, and on this VM one vCPU can run 25-30 % slower than the other
// for minutes at a time (another tenant; BENCHMARKS.md), which moves a plain
// ratio of medians by as much. Printed: the median of the pairs' wall-time
// ratios, and the median of their ratios at equal loop cost, each wall time
// divided by its own run's mean closed-loop time: what the scheduling and
// the serial parts leave of the ideal 2, whatever the speed of each core.
// The pairs' names end in "/sqp" (the table's in "/threads:N"), so
// --benchmark_filter='sqp$' runs the pairs only.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_support.hpp"
#include "hps/uq/run.hpp"

namespace {

using hps::uq::Method;

struct StudyCase {
  const char* scenario;  // a kScenarioFiles name
  Method method;
  int gpc_points = 0;  // per uncertain parameter
  int gpc_order = 0;
  int mc_samples = 0;
  const char* label = "";  // added to the name, to tell the sizes apart
  bool sqp_only = false;
};

const StudyCase kStudies[] = {
    {"cstr", Method::Gpc, 3, 2, 0},
    {"cstr", Method::MonteCarlo, 0, 0, 8},
    {"vdp", Method::Gpc, 20, 19, 0},
    {"vdp", Method::MonteCarlo, 0, 0, 100},
    {"cstr", Method::Gpc, 6, 5, 0, "-6x6", true},
    {"cstr", Method::MonteCarlo, 0, 0, 400, "-400", true},
};
const int kThreads[] = {1, 2};

// The file's study settings with this case's method, size and thread count.
hps::uq::RunOptions study_options(const hps::uq::Scenario& s, const StudyCase& c, int threads) {
  hps::uq::RunOptions o = s.study;
  o.method = c.method;
  if (c.method == Method::Gpc) {
    o.gpc.points = {c.gpc_points};
    o.gpc.order = c.gpc_order;
  } else {
    o.mc.samples = c.mc_samples;
  }
  o.threads = threads;
  o.keep_samples = false;
  return o;
}

void study(benchmark::State& state, const hps::uq::Scenario& s, const hps::uq::RunOptions& options) {
  hps::uq::RunSummary summary;
  double samples = 0, failed = 0, cpu = 0, wall = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hps::uq::run(s, options, &summary));
    samples += static_cast<double>(summary.samples);
    failed += static_cast<double>(summary.failed_samples);
    cpu += summary.cpu_seconds;
    wall += summary.wall_seconds;
  }
  using benchmark::Counter;
  state.counters["samples"] = static_cast<double>(summary.samples);
  state.counters["samples_per_s"] = Counter(samples, Counter::kIsRate);  // per wall second (UseRealTime)
  state.counters["failed"] = Counter(failed, Counter::kAvgIterations);
  // Busy cores: ~threads when the workers never wait (and the machine is quiet).
  state.counters["cpu_per_wall"] = wall > 0 ? cpu / wall : 0.0;
  state.counters["mean_iterations"] = summary.mean_sqp_iterations;  // per solve
  state.counters["max_iterations"] = summary.max_sqp_iterations;
  state.counters["solves"] = static_cast<double>(summary.solves);
}

// The console table as usual, and at the end one line per study with the
// median wall time at each thread count and the ratio. Benchmarks are named
// ".../threads:N"; the part before is the study.
class SpeedupReporter : public benchmark::ConsoleReporter {
 public:
  SpeedupReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& run : reports) {
      if (run.error_occurred || run.run_type != Run::RT_Aggregate || run.aggregate_name != "median") continue;
      const std::string& name = run.run_name.function_name;
      const auto at = name.rfind("/threads:");
      if (at == std::string::npos) continue;
      Row& row = rows_[name.substr(0, at)];
      const auto samples = run.counters.find("samples");
      if (samples != run.counters.end()) row.samples = samples->second.value;
      row.seconds[std::stoi(name.substr(at + 9))] = run.GetAdjustedRealTime();  // time unit: seconds
    }
  }

  void Finalize() override {
    std::FILE* out = stdout;
    std::fflush(out);
    std::fprintf(out, "\nSpeed-up of a whole study (medians of wall time; noisy on a shared machine)\n");
    std::fprintf(out, "%-26s %8s %10s %10s %12s %12s %9s\n", "study", "samples", "t(1) [s]", "t(2) [s]",
                 "samples/s(1)", "samples/s(2)", "speed-up");
    for (const auto& [name, row] : rows_) {
      const double t1 = row.time(1), t2 = row.time(2);
      std::fprintf(out, "%-26s %8.0f %10.3f %10.3f %12.2f %12.2f %9.2f\n", name.c_str(), row.samples, t1, t2,
                   row.samples / t1, row.samples / t2, t1 / t2);
    }
    std::fflush(out);
  }

 private:
  struct Row {
    double samples = 0;
    std::map<int, double> seconds;  // by thread count
    double time(int threads) const {
      const auto it = seconds.find(threads);
      return it == seconds.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
    }
  };
  std::map<std::string, Row> rows_;
};

// The scenario files of bench_support, by name.
std::map<std::string, hps::uq::Scenario> load_scenarios() {
  std::map<std::string, hps::uq::Scenario> loaded;
  for (const auto& file : hps::bench::kScenarioFiles) loaded.emplace(file.name, hps::bench::load(file));
  return loaded;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? std::numeric_limits<double>::quiet_NaN() : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// Interleaved 1- and 2-thread runs of the SQP studies (see the top of the file).
void interleaved_pairs(int pairs, const std::string& filter) {
  if (pairs <= 0) return;
  // As Google Benchmark reads it: a leading '-' selects what does not match.
  const bool negated = !filter.empty() && filter[0] == '-';
  std::regex selected;
  try {
    selected.assign(filter.empty() ? std::string(".") : filter.substr(negated ? 1 : 0));
  } catch (const std::regex_error& e) {
    std::fprintf(stderr, "bench_study: --benchmark_filter '%s' is not a regular expression (%s): no pairs run\n",
                 filter.c_str(), e.what());
    return;
  }
  const std::map<std::string, hps::uq::Scenario> loaded = load_scenarios();
  std::printf("\n2-thread speed-up from %d interleaved pairs (1 thread, then 2; medians over the pairs)\n", pairs);
  std::printf("%-26s %8s %10s %10s %14s %14s %11s %15s\n", "study", "samples", "t(1) [s]", "t(2) [s]", "loop(1) [ms]",
              "loop(2) [ms]", "wall ratio", "at equal loops");
  for (const StudyCase& c : kStudies) {
    const std::string name = std::string("Study/") + c.scenario + "/" + hps::uq::method_name(c.method) + c.label + "/sqp";
    if (std::regex_search(name, selected) == negated) continue;
    const hps::uq::Scenario s = hps::bench::with_backend(loaded.at(c.scenario), hps::mpc::SolverKind::Sqp);
    std::vector<double> wall[2], loop[2], ratio, normalized;
    double samples = 0;
    for (int p = 0; p < pairs; ++p) {
      for (int t = 0; t < 2; ++t) {
        hps::uq::RunSummary summary;
        const auto start = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(hps::uq::run(s, study_options(s, c, t + 1), &summary));
        wall[t].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        loop[t].push_back(summary.mean_sample_seconds);
        samples = static_cast<double>(summary.samples);
      }
      ratio.push_back(wall[0].back() / wall[1].back());
      normalized.push_back((wall[0].back() / loop[0].back()) / (wall[1].back() / loop[1].back()));
    }
    std::printf("%-26s %8.0f %10.3f %10.3f %14.3f %14.3f %11.2f %15.2f\n", name.c_str(), samples, median(wall[0]),
                median(wall[1]), 1e3 * median(loop[0]), 1e3 * median(loop[1]), median(ratio), median(normalized));
    std::fflush(stdout);
  }
}

// Takes --pairs=N out of the arguments (Google Benchmark refuses flags it
// does not know); the default when absent is 7.
int take_pairs_flag(int& argc, char** argv) {
  int pairs = 7;
  int kept = 0;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::strncmp(argv[i], "--pairs=", 8) == 0) {
      char* end = nullptr;
      const long value = std::strtol(argv[i] + 8, &end, 10);
      if (end == argv[i] + 8 || *end != '\0' || value < 0 || value > 1000) {
        std::fprintf(stderr, "bench_study: --pairs expects a whole number from 0 to 1000, not '%s'\n", argv[i] + 8);
        std::exit(1);
      }
      pairs = static_cast<int>(value);
      continue;
    }
    argv[kept++] = argv[i];
  }
  argc = kept;
  return pairs;
}

// The --benchmark_filter's value, if any.
std::string filter_flag(int argc, char** argv) {
  std::string filter;
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--benchmark_filter=", 19) == 0) filter = argv[i] + 19;
  return filter;
}

void register_benchmarks() {
  const std::map<std::string, hps::uq::Scenario> loaded = load_scenarios();
  for (const StudyCase& c : kStudies) {
    for (const hps::mpc::SolverKind backend : hps::bench::kBackends) {
      if (c.sqp_only && backend != hps::mpc::SolverKind::Sqp) continue;
      const hps::uq::Scenario s = hps::bench::with_backend(loaded.at(c.scenario), backend);
      for (const int threads : kThreads) {
        const std::string name = std::string("Study/") + c.scenario + "/" + hps::uq::method_name(c.method) + c.label +
                                 "/" + hps::mpc::solver_name(backend) + "/threads:" + std::to_string(threads);
        auto* b = benchmark::RegisterBenchmark(
            name.c_str(), [s, options = study_options(s, c, threads)](benchmark::State& state) { study(state, s, options); });
        hps::bench::report_medians(b, 3)->Iterations(1)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kSecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int pairs = take_pairs_flag(argc, argv);
  const std::string filter = filter_flag(argc, argv);
  hps::bench::note_command_line(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_benchmarks();
  SpeedupReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  interleaved_pairs(pairs, filter);
  return 0;
}
