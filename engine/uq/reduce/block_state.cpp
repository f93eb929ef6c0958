#include "hps/uq/reduce/block_state.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

namespace hps::uq {

BlockState::BlockState(Method method_, int quantities, int instants)
    : method(method_),
      probe_difference(Eigen::VectorXd::Zero(quantities)),
      moments(method_ == Method::MonteCarlo ? quantities : 0, method_ == Method::MonteCarlo ? instants : 0) {}

void BlockState::add(const SampleResult& r, const Eigen::VectorXd& times, bool keep_samples) {
  ++samples;
  if (method == Method::MonteCarlo) {
    if (!r.failed) moments.add(r.values);
  } else if (r.failed) {
    const int instant = std::max(0, r.failed_step);
    first_invalid_instant = first_invalid_instant < 0 ? instant : std::min(first_invalid_instant, instant);
  }
  if (r.failed) {
    ++failed;
    const double time = r.failed_step >= 0 ? times(std::min<Eigen::Index>(r.failed_step, times.size() - 1)) : 0.0;
    failures.push_back({r.index, r.theta, r.failed_step, time, r.failure});
  }
  // gPC keeps every node with its values; finish() drops the values from the
  // Result unless they were asked for.
  if (method == Method::Gpc || keep_samples) {
    records.push_back({r.index, r.xi, r.theta, r.weight, r.values, r.terminal_p, r.terminal_level,
                       r.terminal_max_level, r.failed});
  }
  if (r.probe_difference.size() == probe_difference.size()) {
    probe_difference = probe_difference.cwiseMax(r.probe_difference);
    ++probes;
  }
  solves += r.solves;
  retries += r.retries;
  fallbacks += r.fallbacks;
  iterations += r.total_iterations;
  max_iterations = std::max(max_iterations, r.max_iterations);
  sample_seconds += r.seconds;
  if (r.terminal_p.size() > 0) {
    min_max_level = std::min(min_max_level, r.terminal_max_level);
    max_max_level = std::max(max_max_level, r.terminal_max_level);
    if (r.terminal_level > r.terminal_max_level) ++level_exceeds_max;
  }
}

void BlockState::merge(BlockState&& right) {
  samples += right.samples;
  failed += right.failed;
  solves += right.solves;
  retries += right.retries;
  fallbacks += right.fallbacks;
  iterations += right.iterations;
  max_iterations = std::max(max_iterations, right.max_iterations);
  sample_seconds += right.sample_seconds;
  min_max_level = std::min(min_max_level, right.min_max_level);
  max_max_level = std::max(max_max_level, right.max_max_level);
  level_exceeds_max += right.level_exceeds_max;
  probes += right.probes;
  if (probe_difference.size() == right.probe_difference.size()) {
    probe_difference = probe_difference.cwiseMax(right.probe_difference);
  }
  moments.merge(right.moments);
  if (right.first_invalid_instant >= 0) {
    first_invalid_instant = first_invalid_instant < 0 ? right.first_invalid_instant
                                                      : std::min(first_invalid_instant, right.first_invalid_instant);
  }
  failures.insert(failures.end(), std::make_move_iterator(right.failures.begin()),
                  std::make_move_iterator(right.failures.end()));
  records.insert(records.end(), std::make_move_iterator(right.records.begin()),
                 std::make_move_iterator(right.records.end()));
}

void BlockState::write_totals(RunSummary& s) const {
  s.failed_samples = failed;
  s.solves = solves;
  s.retries = retries;
  s.fallbacks = fallbacks;
  s.max_sqp_iterations = max_iterations;
  s.min_max_level = min_max_level;
  s.max_max_level = max_max_level;
  s.samples_level_exceeds_max = level_exceeds_max;
  s.mean_sqp_iterations = solves > 0 ? static_cast<double>(iterations) / static_cast<double>(solves) : 0.0;
  s.mean_sample_seconds = samples > 0 ? sample_seconds / static_cast<double>(samples) : 0.0;
}

}  // namespace hps::uq
