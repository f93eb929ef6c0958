// The surrogate analysis `hps run` does after a gPC study (quantiles, bound
// risk, sizing): the Van der Pol file's 20 × 20 study (order 19, 210 terms,
// 111 instants) is run once, then analyze_surrogate on 100,000 surrogate
// samples is timed at 1 and 2 threads (wall-clock; CPU time in the CPU column).

#include <oneapi/tbb/task_arena.h>

#include <memory>
#include <string>

#include "bench/bench_support.hpp"
#include "hps/uq/run.hpp"
#include "hps/uq/surrogate_analysis.hpp"

namespace {

struct Study {
  hps::uq::Scenario scenario;
  hps::uq::Result result;
};

const Study& vdp_study() {
  static const Study study = [] {
    Study s{hps::bench::load(hps::bench::kScenarioFiles[1]), {}};
    hps::uq::RunOptions o = s.scenario.study;
    o.method = hps::uq::Method::Gpc;
    o.keep_samples = false;
    s.result = hps::uq::run(s.scenario, o);
    return s;
  }();
  return study;
}

void surrogate(benchmark::State& state, int threads) {
  const Study& s = vdp_study();
  hps::uq::SurrogateOptions options;  // 100,000 samples, the CLI's default
  tbb::task_arena arena(threads);
  for (auto _ : state) {
    arena.execute([&] { benchmark::DoNotOptimize(hps::uq::analyze_surrogate(s.scenario, s.result, options)); });
  }
  state.counters["samples"] = static_cast<double>(options.samples);
  state.counters["terms"] = s.result.expansion->basis().size();
  state.counters["instants"] = s.result.instant_count();
}

}  // namespace

int main(int argc, char** argv) {
  return hps::bench::run_main(argc, argv, [] {
    for (const int threads : {1, 2}) {
      auto* b = benchmark::RegisterBenchmark(("Surrogate/vdp/threads:" + std::to_string(threads)).c_str(),
                                             [threads](benchmark::State& state) { surrogate(state, threads); });
      hps::bench::report_medians(b, 5)->Iterations(1)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kSecond);
    }
  });
}
