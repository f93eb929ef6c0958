#include "hps/uq/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include <spdlog/spdlog.h>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/log.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/reduce/gpc_reducer.hpp"
#include "hps/uq/reduce/mc_reducer.hpp"
#include "hps/uq/methods/adaptive_gpc.hpp"
#include "hps/uq/methods/control_variate_mc.hpp"
#include "hps/uq/methods/stratified_control_variate.hpp"
#include "hps/uq/methods/sobol_mc.hpp"
#include "hps/uq/methods/kink_gpc.hpp"
#include "hps/uq/methods/kink_regression.hpp"
#include "hps/uq/methods/regression_gpc.hpp"
#include "hps/uq/study/noise_floor.hpp"
#include "hps/uq/study/run_sample.hpp"
#include "hps/uq/study/sample_plan.hpp"
#include "hps/uq/study/threads_used.hpp"
#include "hps/uq/study/validate_run_options.hpp"

namespace hps::uq {
namespace {

std::string theta_text(const Scenario& scenario, const Eigen::VectorXd& theta) {
  const mpc::ModelInfo& info = scenario.model->info();
  std::string text;
  for (Eigen::Index i = 0; i < theta.size() && i < info.ntheta(); ++i) {
    text += fmt::format("{}{}={:.10g}", i > 0 ? ", " : "", info.parameter_names[i], theta(i));
  }
  return text;
}

std::string block_range_text(std::int64_t first, std::int64_t end) {
  return end - first == 1 ? "block " + std::to_string(first)
                          : "blocks " + std::to_string(first) + ".." + std::to_string(end - 1);
}

// The state to start from: the checkpoint when resuming (checked to be of
// this study and this share), else nothing done.
StudyState start_state(const RunOptions& options, const SamplePlan& plan, int quantities, int instants) {
  StudyState fresh;
  fresh.identity = study_identity(options);
  fresh.options = options;
  fresh.quantities = quantities;
  fresh.instants = instants;
  fresh.total_samples = plan.size();
  fresh.block_count = block_count(plan.size(), options.block_samples);
  std::tie(fresh.first_block, fresh.end_block) =
      shard_blocks(fresh.block_count, options.shard.index, options.shard.count);
  fresh.tree = BlockTree(fresh.first_block);
  const std::string& path = options.checkpoint.path;
  if (!options.checkpoint.resume || path.empty() || !std::filesystem::exists(path)) return fresh;
  StudyState saved = read_state_file(path);
  if (const std::string diff = identity_difference(saved.identity, fresh.identity); !diff.empty()) {
    throw std::invalid_argument(path + ": the checkpoint is of another study; changed: " + diff);
  }
  if (saved.first_block != fresh.first_block || saved.end_block != fresh.end_block ||
      saved.block_count != fresh.block_count || saved.quantities != quantities || saved.instants != instants) {
    throw std::invalid_argument(path + ": the checkpoint covers " + block_range_text(saved.first_block, saved.end_block) +
                                " of " + std::to_string(saved.block_count) + ", this run " +
                                block_range_text(fresh.first_block, fresh.end_block) + " of " +
                                std::to_string(fresh.block_count) + " (another --shard?)");
  }
  return saved;
}

struct EarlierParts {
  int parts = 0;
  double wall_seconds = 0.0, cpu_seconds = 0.0;
};

constexpr const char* kPartsKey = "parts";
constexpr const char* kPartsWallKey = "parts_wall_seconds";
constexpr const char* kPartsCpuKey = "parts_cpu_seconds";

// The times of the parts a checkpoint records (none in a fresh state).
EarlierParts earlier_parts(const StudyState& state) {
  EarlierParts e;
  for (const auto& [key, value] : state.context) {
    const double number = std::strtod(value.c_str(), nullptr);
    if (!std::isfinite(number) || number < 0) continue;
    if (key == kPartsKey) e.parts = static_cast<int>(std::min(number, 1e9));
    if (key == kPartsWallKey) e.wall_seconds = number;
    if (key == kPartsCpuKey) e.cpu_seconds = number;
  }
  return e;
}

void record_parts(StudyState& state, const EarlierParts& parts) {
  StudyIdentity context;
  for (auto& entry : state.context) {
    if (entry.first != kPartsKey && entry.first != kPartsWallKey && entry.first != kPartsCpuKey) context.push_back(entry);
  }
  context.push_back({kPartsKey, std::to_string(parts.parts)});
  context.push_back({kPartsWallKey, fmt::format("{}", parts.wall_seconds)});
  context.push_back({kPartsCpuKey, fmt::format("{}", parts.cpu_seconds)});
  state.context = std::move(context);
}

std::int64_t samples_before(std::int64_t block, const StudyState& state) {
  return std::min(block * state.options.block_samples, state.total_samples);
}

// A sample on its way through the flow graph, numbered in the order the
// source gave it out (the sequencer's key): sample-index order within a
// block, blocks in the order this process got them.
struct Numbered {
  std::size_t ordinal = 0;
  SampleResult result;
};

// Runs the blocks of `state` not yet done, on the flow graph, into its tree;
// writes checkpoints on the way. With an exchange, runs the blocks it hands
// out and gives them back to it instead; then returns the whole study's state
// where the exchange finishes the study and nothing elsewhere.
std::optional<StudyState> run_blocks(const Scenario& scenario, const RunOptions& options, RunSummary& s,
                                     BlockExchange* exchange) {
  require_valid_study(scenario, options);
  const std::shared_ptr<spdlog::logger> log = engine_log();
  const int threads = thread_count(options);
  const int in_flight = options.max_in_flight > 0 ? options.max_in_flight : 4 * threads;
  const SamplePlan plan = options.method == Method::Gpc ? SamplePlan::gpc(scenario, options.gpc)
                                                         : SamplePlan::monte_carlo(scenario, options.mc);
  const int quantities = static_cast<int>(scenario.quantity_names().size());
  const int instants = scenario.problem.steps() + 1;
  Eigen::VectorXd times(instants);
  for (int k = 0; k < instants; ++k) times(k) = scenario.problem.time_of_step(k);

  StudyState state = start_state(options, plan, quantities, instants);
  if (exchange) exchange->start(state);
  const std::int64_t block_samples = options.block_samples;
  const std::int64_t shard_first = samples_before(state.first_block, state);
  const std::int64_t shard_end = samples_before(state.end_block, state);
  const std::int64_t resume_at = samples_before(state.tree.next_block(), state);
  std::int64_t failed_before = 0;
  for (const BlockNode& node : state.tree.nodes()) failed_before += node.state.failed;
  const std::int64_t total = shard_end - shard_first;

  s.method = options.method;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.samples = total;
  s.threads = threads_used(threads);
  const int probe_count = static_cast<int>(std::min<std::int64_t>(options.noise_probes, plan.size()));
  const mpc::MpcOptions reference_options = noise_reference_options(scenario.mpc);
  log->info("study: {}, {} samples{} on {} threads, solver {}, model {}{}", method_name(options.method), total,
            options.shard.count > 1 ? fmt::format(" (shard {} of {})", options.shard.index, options.shard.count) : "",
            threads, s.solver, scenario.model->info().name, scenario.source.empty() ? "" : " (" + scenario.source + ")");
  if (resume_at > shard_first) {
    log->info("resuming from {}: {} of {} samples done", options.checkpoint.path, resume_at - shard_first, total);
  }

  BlockState block(options.method, quantities, instants);
  std::int64_t failed_so_far = failed_before;
  auto last_checkpoint = std::chrono::steady_clock::now();
  // The parts of a resumed study before this one, as its checkpoint carries
  // them: the report counts the whole study's time, and this part's.
  const EarlierParts earlier = earlier_parts(state);
  const auto part_start = std::chrono::steady_clock::now();
  const double part_cpu_start = process_cpu_seconds();
  const auto checkpoint = [&](bool force) {
    if (options.checkpoint.path.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && std::chrono::duration<double>(now - last_checkpoint).count() < options.checkpoint.seconds) return;
    record_parts(state, {earlier.parts + 1, earlier.wall_seconds + std::chrono::duration<double>(now - part_start).count(),
                         earlier.cpu_seconds + process_cpu_seconds() - part_cpu_start});
    write_state_file(options.checkpoint.path, state);
    last_checkpoint = std::chrono::steady_clock::now();
    log->debug("checkpoint: {} of {} blocks in {}", state.tree.next_block() - state.first_block,
               state.end_block - state.first_block, options.checkpoint.path);
    if (options.observer) {
      options.observer->on_checkpoint(state.tree.next_block() - state.first_block, state.end_block - state.first_block);
    }
  };

  // The reducer: runs serially, in index order (behind the sequencer), one
  // block at a time.
  const auto reduce = [&](const SampleResult& r) {
    block.add(r, times, options.keep_samples);
    if (r.failed) {
      ++failed_so_far;
      const FailedSample& f = block.failures.back();
      log->warn("sample {} failed at t = {} ({}): {}", r.index, f.time, theta_text(scenario, r.theta), r.failure);
    }
    if (r.retries > 0 || r.fallbacks > 0) {
      log->info("sample {} ({}): {} step(s) retried cold, {} fell back to SLSQP; first: {}", r.index,
                theta_text(scenario, r.theta), r.retries, r.fallbacks, r.first_trouble);
    }
    log->debug("sample {}: {:.2f} ms, {} solves, {} iterations{}", r.index, 1e3 * r.seconds, r.solves,
               r.total_iterations, r.index < probe_count ? " (noise probe)" : "");
    const std::int64_t b = r.index / block_samples;
    if (r.index + 1 == std::min((b + 1) * block_samples, plan.size())) {
      if (exchange) {
        exchange->block_done(b, std::move(block));
      } else {
        state.tree.push({0, b, std::move(block)});
        checkpoint(options.checkpoint.seconds == 0.0);
      }
      block = BlockState(options.method, quantities, instants);
    }
  };

  const double cpu_start = process_cpu_seconds();
  const auto wall_start = std::chrono::steady_clock::now();
  const auto progress = [&](std::int64_t done) {
    if (exchange) done += exchange->samples_elsewhere();
    return RunProgress{done, total, failed_so_far,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()};
  };
  bool stopped = false;  // the observer asked to stop (written by the source only)
  tbb::task_arena arena(threads);
  arena.execute([&] {
    namespace flow = tbb::flow;
    tbb::enumerable_thread_specific<std::unique_ptr<mpc::ClosedLoop>> loops, reference_loops;
    flow::graph g;
    // Without an exchange, one range of samples; with one, block after block
    // as it hands them out.
    std::int64_t next = resume_at, range_end = exchange ? resume_at : shard_end;
    std::size_t ordinal = 0;
    using Job = std::pair<std::size_t, std::int64_t>;  // (ordinal, sample index)
    flow::input_node<Job> source(g, [&](tbb::flow_control& control) -> Job {
      if (!exchange && options.observer && options.observer->stop_requested()) {
        stopped = true;
        control.stop();
        return {};
      }
      if (next >= range_end && exchange) {
        const std::int64_t b = exchange->next_block();
        if (b >= 0) {
          next = b * block_samples;
          range_end = std::min((b + 1) * block_samples, plan.size());
        }
      }
      if (next >= range_end) {
        control.stop();
        return {};
      }
      return {ordinal++, next++};
    });
    flow::limiter_node<Job> limiter(g, static_cast<std::size_t>(in_flight));
    flow::function_node<Job, Numbered> worker(g, static_cast<std::size_t>(threads), [&](const Job& job) {
      const std::int64_t i = job.second;
      std::unique_ptr<mpc::ClosedLoop>& loop = loops.local();
      if (!loop) loop = std::make_unique<mpc::ClosedLoop>(scenario.model, scenario.problem, scenario.mpc);
      const Sample sample = plan.sample(i);
      SampleResult out = run_sample_safely(*loop, sample, quantities, instants);
      if (i < probe_count && !out.failed) {
        std::unique_ptr<mpc::ClosedLoop>& reference = reference_loops.local();
        if (!reference) reference = std::make_unique<mpc::ClosedLoop>(scenario.model, scenario.problem, reference_options);
        const SampleResult tight = run_sample_safely(*reference, sample, quantities, instants);
        if (!tight.failed) out.probe_difference = largest_difference(out.values, tight.values);
      }
      return Numbered{job.first, std::move(out)};
    });
    flow::sequencer_node<Numbered> in_order(g, [](const Numbered& n) { return n.ordinal; });
    std::int64_t done = resume_at - shard_first;
    flow::function_node<Numbered, flow::continue_msg> reducer(g, flow::serial, [&](const Numbered& n) {
      reduce(n.result);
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
  if (stopped) {
    checkpoint(true);
    const std::int64_t kept = samples_before(state.tree.next_block(), state) - shard_first;
    throw StudyStopped("study stopped by its observer; " + std::to_string(kept) + " of " + std::to_string(total) +
                       " samples kept" +
                       (options.checkpoint.path.empty() ? "" : " in the checkpoint " + options.checkpoint.path));
  }
  // The process that finishes the study waits here for the others' blocks:
  // its wall time is the study's.
  std::optional<BlockTree> whole = exchange ? exchange->finish() : std::nullopt;
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  s.cpu_seconds = process_cpu_seconds() - cpu_start;
  s.parts = earlier.parts + 1;
  s.all_parts_wall_seconds = earlier.wall_seconds + s.wall_seconds;
  s.all_parts_cpu_seconds = earlier.cpu_seconds + s.cpu_seconds;
  s.failed_samples = failed_so_far;
  if (exchange) {
    if (!whole) return std::nullopt;
    state.tree = std::move(*whole);
  }
  return state;
}

}  // namespace

Result run(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  if (options.shard.count != 1) {
    throw InvalidSetting("shard", "run() runs a whole study; run_shard runs a share of one");
  }
  std::string why;
  const RunOptions resolved = resolve_algorithm(options, scenario.dimension(), &why);
  RunSummary s;
  Result result;
  if (resolved.method == Method::MonteCarlo && resolved.mc.sobol) {
    result = run_sobol_mc(scenario, resolved, &s);
  } else if (resolved.method == Method::MonteCarlo && resolved.mc.stratified) {
    result = run_stratified_control_variate(scenario, resolved, &s);
  } else if (resolved.method == Method::MonteCarlo && resolved.mc.control_variate) {
    const RunOptions plain = control_variate_plain_study(resolved);
    StudyState state = *run_blocks(scenario, plain, s, nullptr);
    result = apply_control_variate(scenario, resolved, finish_study(scenario, plain, std::move(state), &s), s);
  } else if (runs_in_blocks(resolved)) {
    StudyState state = *run_blocks(scenario, resolved, s, nullptr);
    result = finish_study(scenario, resolved, std::move(state), &s);
  } else {
    switch (resolved.gpc.algorithm) {
      case GpcAlgorithm::KinkSplit:
        result = scenario.dimension() >= kKinkRegressionDimension ? run_kink_regression_gpc(scenario, resolved, &s)
                                                                  : run_kink_gpc(scenario, resolved, &s);
        break;
      case GpcAlgorithm::Regression: result = run_regression_gpc(scenario, resolved, &s); break;
      default: result = run_adaptive_gpc(scenario, resolved, &s); break;  // adaptive, or a grid of Leja points
    }
  }
  if (resolved.method == Method::Gpc) {
    s.algorithm = algorithm_name(resolved.gpc.algorithm);
    s.algorithm_reason = why;
  } else if (resolved.mc.stratified) {
    s.algorithm = "stratified control variate";
    s.algorithm_reason = why;
  }
  if (summary) *summary = s;
  return result;
}

StudyState run_shard(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  RunSummary s;
  StudyState state = *run_blocks(scenario, options, s, nullptr);
  if (summary) *summary = s;
  return state;
}

std::optional<Result> run_distributed(const Scenario& scenario, const RunOptions& options, BlockExchange& exchange,
                                      RunSummary* summary) {
  if (options.shard.count != 1) {
    throw InvalidSetting("shard", "a distributed run spreads the whole study over its processes (no shards)");
  }
  if (!options.checkpoint.path.empty()) {
    throw InvalidSetting("checkpoint", "a distributed run writes no checkpoints and resumes none");
  }
  if (!spreads_over_processes(options)) {
    throw InvalidSetting("gpc", one_process_study(options) + " runs in one process");
  }
  RunSummary s;
  std::optional<StudyState> state = run_blocks(scenario, options, s, &exchange);
  std::optional<Result> result;
  if (state) result = finish_study(scenario, options, std::move(*state), &s);
  if (summary) *summary = s;
  return result;
}

StudyState merge_shards(std::vector<StudyState> shards, const std::vector<std::string>& names) {
  if (shards.empty()) throw std::invalid_argument("no shards to merge");
  const auto name = [&](std::size_t i) { return i < names.size() ? names[i] : "shard " + std::to_string(i); };
  for (std::size_t i = 0; i < shards.size(); ++i) {
    if (const std::string diff = identity_difference(shards[0].identity, shards[i].identity); !diff.empty()) {
      throw std::invalid_argument(name(i) + " is of another study than " + name(0) + "; differs: " + diff);
    }
    if (shards[i].block_count != shards[0].block_count || shards[i].quantities != shards[0].quantities ||
        shards[i].instants != shards[0].instants) {
      throw std::invalid_argument(name(i) + " is of another study than " + name(0) + " (its dimensions differ)");
    }
    if (!shards[i].complete()) {
      throw std::invalid_argument(name(i) + " is unfinished: " +
                                  block_range_text(shards[i].first_block, shards[i].tree.next_block()) + " of " +
                                  block_range_text(shards[i].first_block, shards[i].end_block) +
                                  " done (resume it with --resume)");
    }
  }
  std::vector<std::size_t> order(shards.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return shards[a].first_block < shards[b].first_block; });
  const std::int64_t blocks = shards[0].block_count;
  std::int64_t covered = 0;
  std::size_t last = order[0];
  for (const std::size_t i : order) {
    const StudyState& sh = shards[i];
    if (sh.first_block == sh.end_block) continue;  // more shards than blocks: an empty share
    if (sh.first_block > covered) {
      throw std::invalid_argument("missing shard: none of the shards given holds " +
                                  block_range_text(covered, sh.first_block) + " (of " + std::to_string(blocks) +
                                  " blocks)");
    }
    if (sh.first_block < covered) {
      throw std::invalid_argument("duplicated shard: " + name(last) + " and " + name(i) + " both hold " +
                                  block_range_text(sh.first_block, std::min(covered, sh.end_block)));
    }
    covered = sh.end_block;
    last = i;
  }
  if (covered < blocks) {
    throw std::invalid_argument("missing shard: none of the shards given holds " + block_range_text(covered, blocks) +
                                " (of " + std::to_string(blocks) + " blocks)");
  }
  StudyState whole;
  whole.identity = shards[0].identity;
  whole.options = shards[0].options;
  whole.quantities = shards[0].quantities;
  whole.instants = shards[0].instants;
  whole.total_samples = shards[0].total_samples;
  whole.block_count = blocks;
  whole.first_block = 0;
  whole.end_block = blocks;
  for (const std::size_t i : order) {
    for (BlockNode& node : std::move(shards[i].tree).take_nodes()) whole.tree.push(std::move(node));
  }
  return whole;
}

Result finish_study(const Scenario& scenario, const RunOptions& options, StudyState&& state, RunSummary* summary) {
  if (const std::string diff = identity_difference(state.identity, study_identity(options)); !diff.empty()) {
    throw std::invalid_argument("finish_study: the state is of another study; changed: " + diff);
  }
  if (state.first_block != 0 || state.end_block != state.block_count || !state.complete()) {
    throw std::invalid_argument("finish_study: the state does not hold every block of the study");
  }
  const std::shared_ptr<spdlog::logger> log = engine_log();
  const int instants = scenario.problem.steps() + 1;
  const std::int64_t total = state.total_samples;
  Result result;
  result.method = options.method;
  result.quantities = scenario.quantity_names();
  for (const auto& u : scenario.uncertain) result.parameters.push_back(u.name);
  result.times.resize(instants);
  for (int k = 0; k < instants; ++k) result.times(k) = scenario.problem.time_of_step(k);

  BlockState root = std::move(state.tree).fold();
  RunSummary s = summary ? *summary : RunSummary{};
  s.method = options.method;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.samples = total;
  root.write_totals(s);
  result.failures = std::move(root.failures);
  const Eigen::VectorXd probe_difference = root.probe_difference;
  const int probes = root.probes;
  if (options.method == Method::Gpc) {
    const SamplePlan plan = SamplePlan::gpc(scenario, options.gpc);
    finish_gpc(*plan.basis(), *plan.resolved_basis(), std::move(root), options.keep_samples, thread_count(options),
               result);
  } else {
    finish_mc(std::move(root), result);
  }
  const NoiseFloor floor = noise_floor(scenario, probe_difference, probes);
  apply_noise_floor(floor, result, s);
  log->info("solver noise floor: {}", floor.source);
  s.moments_valid = result.first_invalid_instant < 0 && (options.method == Method::Gpc || result.used_samples > 1);
  log->info("study finished: {} samples, {} failed, {:.2f} s wall, {:.2f} s CPU, {} retries, {} fallbacks", total,
            s.failed_samples, s.wall_seconds, s.cpu_seconds, s.retries, s.fallbacks);
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
