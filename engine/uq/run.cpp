#include "hps/uq/run.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/log.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/uq/gpc_reducer.hpp"
#include "hps/uq/mc_reducer.hpp"
#include "hps/uq/adaptive_gpc.hpp"
#include "hps/uq/noise_floor.hpp"
#include "hps/uq/run_sample.hpp"
#include "hps/uq/sample_plan.hpp"
#include "hps/uq/validate_run_options.hpp"

namespace hps::uq {
namespace {

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

std::string theta_text(const Scenario& scenario, const Eigen::VectorXd& theta) {
  const mpc::ModelInfo& info = scenario.model->info();
  std::string text;
  for (Eigen::Index i = 0; i < theta.size() && i < info.ntheta(); ++i) {
    text += fmt::format("{}{}={:.10g}", i > 0 ? ", " : "", info.parameter_names[i], theta(i));
  }
  return text;
}

}  // namespace

Result run(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  scenario.validate();
  validate_run_options(options, scenario.dimension());
  if (options.method == Method::Gpc && (options.gpc.tolerance > 0 || options.gpc.rule == RuleKind::Leja)) {
    return run_adaptive_gpc(scenario, options, summary);
  }
  const std::shared_ptr<spdlog::logger> log = engine_log();
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  const int in_flight = options.max_in_flight > 0 ? options.max_in_flight : 4 * threads;
  const SamplePlan plan = options.method == Method::Gpc ? SamplePlan::gpc(scenario, options.gpc)
                                                         : SamplePlan::monte_carlo(scenario, options.mc);
  const std::int64_t total = plan.size();
  const int quantities = static_cast<int>(scenario.quantity_names().size());
  const int instants = scenario.problem.steps() + 1;

  Result result;
  result.method = options.method;
  result.quantities = scenario.quantity_names();
  for (const auto& u : scenario.uncertain) result.parameters.push_back(u.name);
  result.times.resize(instants);
  for (int k = 0; k < instants; ++k) result.times(k) = scenario.problem.time_of_step(k);

  std::optional<McReducer> mc;
  std::optional<GpcReducer> gpc;
  if (options.method == Method::Gpc) {
    gpc.emplace(*plan.basis(), *plan.resolved_basis(), quantities, instants, options.keep_samples);
  } else {
    mc.emplace(quantities, instants, options.keep_samples);
  }
  RunSummary s;
  s.method = options.method;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.samples = total;
  s.threads = threads;
  s.min_max_level = std::numeric_limits<double>::infinity();
  s.max_max_level = -std::numeric_limits<double>::infinity();
  std::int64_t iterations = 0;
  double sample_seconds = 0.0;
  Eigen::VectorXd probe_difference = Eigen::VectorXd::Zero(quantities);
  int probes = 0;
  const int probe_count = static_cast<int>(std::min<std::int64_t>(options.noise_probes, total));
  const mpc::MpcOptions reference_options = noise_reference_options(scenario.mpc);
  log->info("study: {}, {} samples on {} threads, solver {}, model {}{}", method_name(options.method), total,
            threads, s.solver, scenario.model->info().name, scenario.source.empty() ? "" : " (" + scenario.source + ")");

  // The reducer: runs serially, in index order (behind the sequencer).
  const auto reduce = [&](const SampleResult& r) {
    if (gpc) gpc->consume(r, result);
    if (mc) mc->consume(r, result);
    if (r.failed) {
      ++s.failed_samples;
      const double time = r.failed_step >= 0 ? result.times(std::min<Eigen::Index>(r.failed_step, instants - 1)) : 0.0;
      result.failures.push_back({r.index, r.theta, r.failed_step, time, r.failure});
      log->warn("sample {} failed at t = {} ({}): {}", r.index, time, theta_text(scenario, r.theta), r.failure);
    }
    if (r.retries > 0 || r.fallbacks > 0) {
      log->info("sample {} ({}): {} step(s) retried cold, {} fell back to SLSQP; first: {}", r.index,
                theta_text(scenario, r.theta), r.retries, r.fallbacks, r.first_trouble);
    }
    if (r.probe_difference.size() == quantities) {
      probe_difference = probe_difference.cwiseMax(r.probe_difference);
      ++probes;
    }
    log->debug("sample {}: {:.2f} ms, {} solves, {} iterations{}", r.index, 1e3 * r.seconds, r.solves,
               r.total_iterations, r.index < probe_count ? " (noise probe)" : "");
    s.solves += r.solves;
    s.retries += r.retries;
    s.fallbacks += r.fallbacks;
    iterations += r.total_iterations;
    s.max_sqp_iterations = std::max(s.max_sqp_iterations, r.max_iterations);
    sample_seconds += r.seconds;
    if (r.terminal_p.size() > 0) {
      s.min_max_level = std::min(s.min_max_level, r.terminal_max_level);
      s.max_max_level = std::max(s.max_max_level, r.terminal_max_level);
      if (r.terminal_level > r.terminal_max_level) ++s.samples_level_exceeds_max;
    }
  };

  const double cpu_start = process_cpu_seconds();
  const auto wall_start = std::chrono::steady_clock::now();
  const auto progress = [&](std::int64_t done) {
    return RunProgress{done, total, s.failed_samples,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()};
  };
  tbb::task_arena arena(threads);
  arena.execute([&] {
    namespace flow = tbb::flow;
    tbb::enumerable_thread_specific<std::unique_ptr<mpc::ClosedLoop>> loops, reference_loops;
    flow::graph g;
    std::int64_t next = 0;
    flow::input_node<std::int64_t> source(g, [&](tbb::flow_control& control) -> std::int64_t {
      if (next >= total) {
        control.stop();
        return 0;
      }
      return next++;
    });
    flow::limiter_node<std::int64_t> limiter(g, static_cast<std::size_t>(in_flight));
    flow::function_node<std::int64_t, SampleResult> worker(g, static_cast<std::size_t>(threads), [&](std::int64_t i) {
      std::unique_ptr<mpc::ClosedLoop>& loop = loops.local();
      if (!loop) loop = std::make_unique<mpc::ClosedLoop>(scenario.model, scenario.problem, scenario.mpc);
      const Sample sample = plan.sample(i);
      try {
        SampleResult out = run_sample(*loop, sample);
        if (i < probe_count && !out.failed) {
          std::unique_ptr<mpc::ClosedLoop>& reference = reference_loops.local();
          if (!reference) reference = std::make_unique<mpc::ClosedLoop>(scenario.model, scenario.problem, reference_options);
          const SampleResult tight = run_sample(*reference, sample);
          if (!tight.failed) out.probe_difference = largest_difference(out.values, tight.values);
        }
        return out;
      } catch (const std::exception& e) {  // e.g. out of memory: still only this sample's failure
        SampleResult failed;
        failed.index = i;
        failed.xi = sample.xi;
        failed.theta = sample.theta;
        failed.weight = sample.weight;
        failed.values = Eigen::MatrixXd::Constant(quantities, instants, std::numeric_limits<double>::quiet_NaN());
        failed.failed = true;
        failed.failed_step = 0;
        failed.failure = e.what();
        return failed;
      }
    });
    flow::sequencer_node<SampleResult> in_order(g, [](const SampleResult& r) { return static_cast<std::size_t>(r.index); });
    std::int64_t done = 0;
    flow::function_node<SampleResult, flow::continue_msg> reducer(g, flow::serial, [&](const SampleResult& r) {
      reduce(r);
      ++done;
      if (options.observer) options.observer->on_sample(progress(done));
      return flow::continue_msg();
    });
    flow::make_edge(source, limiter);
    flow::make_edge(limiter, worker);
    flow::make_edge(worker, in_order);
    flow::make_edge(in_order, reducer);
    flow::make_edge(reducer, limiter.decrementer());
    source.activate();
    g.wait_for_all();
    if (options.observer) options.observer->on_finish(progress(done));
  });
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  s.cpu_seconds = process_cpu_seconds() - cpu_start;

  if (gpc) gpc->finish(result);
  if (mc) mc->finish(result);
  const NoiseFloor floor = noise_floor(scenario, probe_difference, probes);
  result.resolution = floor.resolution;
  s.unresolved_instants = result.mask_unresolved();
  result.include_resolution_in_errors();
  s.noise_floor_source = floor.source;
  s.quantities = result.quantities;
  s.noise_floor.assign(floor.resolution.data(), floor.resolution.data() + floor.resolution.size());
  s.instants = instants;
  log->info("solver noise floor: {}", floor.source);
  s.mean_sqp_iterations = s.solves > 0 ? static_cast<double>(iterations) / static_cast<double>(s.solves) : 0.0;
  s.mean_sample_seconds = total > 0 ? sample_seconds / static_cast<double>(total) : 0.0;
  s.moments_valid = result.first_invalid_instant < 0 && (options.method == Method::Gpc || result.used_samples > 1);
  log->info("study finished: {} samples, {} failed, {:.2f} s wall, {:.2f} s CPU, {} retries, {} fallbacks", total,
            s.failed_samples, s.wall_seconds, s.cpu_seconds, s.retries, s.fallbacks);
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
