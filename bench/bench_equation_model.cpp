// The cost of reading the plant from equations (models/cstr_equations.toml)
// instead of compiling it (models/cstr.hpp), side by side: the nominal CSTR
// closed loop with the SQP, and the three model evaluations it is made of.
// After the runs it prints the ratio of the medians, equations / compiled.

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_support.hpp"

namespace {

using hps::uq::Scenario;

struct Variant {
  const char* name;
  const char* file;
};
constexpr Variant kVariants[] = {{"compiled", "cstr_paper.toml"}, {"equations", "cstr_equations.toml"}};

Scenario load_variant(const Variant& v) {
  Scenario s = hps::bench::load({v.name, v.file});
  s.mpc.solver = hps::mpc::SolverKind::Sqp;
  return s;
}

void closed_loop(benchmark::State& state, const Scenario& s) {
  hps::mpc::ClosedLoop loop(s.model, s.problem, s.mpc);
  hps::mpc::ClosedLoopResult r;
  for (auto _ : state) {
    r = loop.run(s.nominal_theta);
    benchmark::DoNotOptimize(r.states.data());
  }
  if (r.failed) state.SkipWithError(("the nominal closed loop failed: " + r.failure).c_str());
  state.counters["iterations"] = r.summary.total_iterations();
}

// One evaluation at a point near the target, as the transcription makes them.
struct Point {
  Eigen::VectorXd x, u, theta, mu;
  explicit Point(const Scenario& s)
      : x(s.model->info().target_state + Eigen::Vector2d(0.1, 3.0)),
        u(Eigen::Vector2d(0.2, -10.0)),
        theta(s.nominal_theta),
        mu(Eigen::Vector2d(0.7, -0.3)) {}
};

void dynamics(benchmark::State& state, const Scenario& s) {
  const Point p(s);
  Eigen::VectorXd f(2);
  for (auto _ : state) {
    s.model->dynamics(p.x, p.u, p.theta, f);
    benchmark::DoNotOptimize(f.data());
  }
}

void linearize(benchmark::State& state, const Scenario& s) {
  const Point p(s);
  Eigen::VectorXd f(2);
  Eigen::MatrixXd fx(2, 2), fu(2, 2);
  for (auto _ : state) {
    s.model->linearize(p.x, p.u, p.theta, f, fx, fu);
    benchmark::DoNotOptimize(fx.data());
  }
}

void weighted_hessian(benchmark::State& state, const Scenario& s) {
  const Point p(s);
  Eigen::MatrixXd h(4, 4);
  for (auto _ : state) {
    s.model->weighted_hessian(p.x, p.u, p.theta, p.mu, h);
    benchmark::DoNotOptimize(h.data());
  }
}

// Keeps the median real time of every benchmark for the ratio table.
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        medians_[r.run_name.function_name] = r.GetAdjustedRealTime();
        units_[r.run_name.function_name] = benchmark::GetTimeUnitString(r.time_unit);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void print_ratios(const std::vector<std::string>& measures) const {
    std::printf("\nequations / compiled (medians):\n");
    for (const std::string& m : measures) {
      const auto c = medians_.find("EquationModel/" + m + "/compiled"), e = medians_.find("EquationModel/" + m + "/equations");
      if (c == medians_.end() || e == medians_.end()) continue;
      std::printf("  %-18s compiled %10.3f %s, equations %10.3f %s, ratio %.2f\n", m.c_str(), c->second,
                  units_.at(c->first).c_str(), e->second, units_.at(e->first).c_str(), e->second / c->second);
    }
  }

 private:
  std::map<std::string, double> medians_;
  std::map<std::string, std::string> units_;
};

}  // namespace

int main(int argc, char** argv) {
  hps::bench::note_command_line(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const std::vector<std::string> measures = {"closed_loop_sqp", "dynamics", "linearize", "weighted_hessian"};
  for (const Variant& v : kVariants) {
    const Scenario s = load_variant(v);
    const std::string suffix = std::string("/") + v.name;
    hps::bench::report_medians(
        benchmark::RegisterBenchmark(("EquationModel/closed_loop_sqp" + suffix).c_str(),
                                     [s](benchmark::State& st) { closed_loop(st, s); }),
        5)
        ->Unit(benchmark::kMillisecond);
    hps::bench::report_medians(benchmark::RegisterBenchmark(("EquationModel/dynamics" + suffix).c_str(),
                                                            [s](benchmark::State& st) { dynamics(st, s); }),
                               5);
    hps::bench::report_medians(benchmark::RegisterBenchmark(("EquationModel/linearize" + suffix).c_str(),
                                                            [s](benchmark::State& st) { linearize(st, s); }),
                               5);
    hps::bench::report_medians(benchmark::RegisterBenchmark(("EquationModel/weighted_hessian" + suffix).c_str(),
                                                            [s](benchmark::State& st) { weighted_hessian(st, s); }),
                               5);
  }
  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios(measures);
  benchmark::Shutdown();
  return 0;
}
