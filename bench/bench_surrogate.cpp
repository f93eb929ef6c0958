// The surrogate analysis `hps run` does after a gPC study (quantiles, bound
// risk, sizing) on 100,000 surrogate samples (the CLI's default), timed at 1
// and 2 threads (wall-clock; CPU time in the CPU column), after one study of
// each scenario file's own gPC grid:
//   CSTR: 6 × 6, order 5 (21 terms), 121 instants, 4 quantities: the
//   per-output work (selection, peaks, touches) dominates;
//   Van der Pol: 20 × 20, order 19 (210 terms), 111 instants, 3 quantities:
//   the surrogate's evaluation dominates.

#include <map>
#include <string>

#include "bench/bench_support.hpp"
#include "hps/uq/run.hpp"
#include "hps/uq/analysis/surrogate_analysis.hpp"

namespace {

struct Study {
  hps::uq::Scenario scenario;
  hps::uq::Result result;
};

const Study& file_study(const hps::bench::ScenarioFile& file) {
  static std::map<std::string, Study> studies;
  auto it = studies.find(file.name);
  if (it == studies.end()) {
    Study s{hps::bench::load(file), {}};
    hps::uq::RunOptions o = s.scenario.study;
    o.method = hps::uq::Method::Gpc;
    o.keep_samples = false;
    s.result = hps::uq::run(s.scenario, o);
    it = studies.emplace(file.name, std::move(s)).first;
  }
  return it->second;
}

void surrogate(benchmark::State& state, const hps::bench::ScenarioFile& file, int threads) {
  const Study& s = file_study(file);
  hps::uq::SurrogateOptions options;
  options.threads = threads;
  for (auto _ : state) benchmark::DoNotOptimize(hps::uq::analyze_surrogate(s.scenario, s.result, options));
  state.counters["samples"] = static_cast<double>(options.samples);
  state.counters["terms"] = s.result.expansion->basis().size();
  state.counters["outputs"] = s.result.instant_count() * s.result.quantity_count();
}

}  // namespace

int main(int argc, char** argv) {
  return hps::bench::run_main(argc, argv, [] {
    for (const auto& file : hps::bench::kScenarioFiles) {
      for (const int threads : {1, 2}) {
        auto* b = benchmark::RegisterBenchmark(
            (std::string("Surrogate/") + file.name + "/threads:" + std::to_string(threads)).c_str(),
            [&file, threads](benchmark::State& state) { surrogate(state, file, threads); });
        hps::bench::report_medians(b, 5)->Iterations(1)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kSecond);
      }
    }
  });
}
