// The gPC finish (engine/uq/reduce/gpc_reducer.hpp): from the node values of a
// whole study to the coefficients, skewness, kurtosis and error estimate of
// every output. The Van der Pol file's 20 × 20 study (400 nodes, order 19:
// 210 terms, a 400-term resolved set, a 39 × 39 fourth-power rule; 3
// quantities × 111 instants) and the CSTR file's 6 × 6 study are run once,
// then the finish is timed at 1 and 2 threads (wall-clock).

#include <memory>
#include <string>

#include "bench/bench_support.hpp"
#include "hps/uq/reduce/gpc_reducer.hpp"
#include "hps/uq/run.hpp"
#include "hps/uq/study/sample_plan.hpp"

namespace {

struct Study {
  hps::uq::Scenario scenario;
  hps::uq::RunOptions options;
  hps::uq::Result result;  // with every node's trajectories
};

const Study& study(int file) {
  static std::unique_ptr<Study> studies[2];
  if (!studies[file]) {
    auto s = std::make_unique<Study>();
    s->scenario = hps::bench::load(hps::bench::kScenarioFiles[file]);
    s->options = s->scenario.study;
    s->options.method = hps::uq::Method::Gpc;
    s->options.keep_samples = true;
    s->result = hps::uq::run(s->scenario, s->options);
    studies[file] = std::move(s);
  }
  return *studies[file];
}

void finish(benchmark::State& state, int file, int threads) {
  const Study& s = study(file);
  const hps::uq::SamplePlan plan = hps::uq::SamplePlan::gpc(s.scenario, s.options.gpc);
  for (auto _ : state) {
    state.PauseTiming();
    hps::uq::BlockState root(hps::uq::Method::Gpc, s.result.quantity_count(), s.result.instant_count());
    root.records = s.result.samples;
    hps::uq::Result out;
    out.quantities = s.result.quantities;
    out.times = s.result.times;
    state.ResumeTiming();
    hps::uq::finish_gpc(*plan.basis(), *plan.resolved_basis(), std::move(root), false, threads, out);
    benchmark::DoNotOptimize(out.mean_error.data());
  }
  state.counters["nodes"] = static_cast<double>(s.result.samples.size());
  state.counters["outputs"] = s.result.quantity_count() * s.result.instant_count();
  state.counters["terms"] = plan.basis()->size();
}

}  // namespace

int main(int argc, char** argv) {
  return hps::bench::run_main(argc, argv, [] {
    for (const int file : {0, 1}) {
      for (const int threads : {1, 2}) {
        const std::string name = std::string("GpcFinish/") + hps::bench::kScenarioFiles[file].name +
                                 "/threads:" + std::to_string(threads);
        auto* b = benchmark::RegisterBenchmark(name.c_str(),
                                               [file, threads](benchmark::State& st) { finish(st, file, threads); });
        hps::bench::report_medians(b, 9)->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);
      }
    }
  });
}
