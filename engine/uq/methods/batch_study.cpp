#include "hps/uq/methods/batch_study.hpp"

#include <algorithm>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/log.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/uq/reduce/block_state.hpp"
#include "hps/uq/study/noise_floor.hpp"
#include "hps/uq/study/run_sample.hpp"

namespace hps::uq {

struct BatchStudy::Workers {
  explicit Workers(int threads) : arena(threads) {}
  tbb::task_arena arena;
  tbb::enumerable_thread_specific<std::unique_ptr<mpc::ClosedLoop>> loops;
};

BatchStudy::BatchStudy(const Scenario& scenario, const RunOptions& options, int threads)
    : scenario_(scenario),
      options_(options),
      quantities_(static_cast<int>(scenario.quantity_names().size())),
      instants_(scenario.problem.steps() + 1),
      workers_(std::make_unique<Workers>(threads)),
      wall_start_(std::chrono::steady_clock::now()),
      cpu_start_(process_cpu_seconds()) {}

BatchStudy::~BatchStudy() = default;

double BatchStudy::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
}

Eigen::MatrixXd BatchStudy::run(const Eigen::MatrixXd& x, const Eigen::VectorXd& weights, std::int64_t progress_total) {
  const auto first = static_cast<std::int64_t>(runs_.size());
  std::vector<SampleResult> batch(static_cast<std::size_t>(x.cols()));
  workers_->arena.execute([&] {
    tbb::parallel_for(Eigen::Index{0}, x.cols(), [&](Eigen::Index b) {
      std::unique_ptr<mpc::ClosedLoop>& loop = workers_->loops.local();
      if (!loop) loop = std::make_unique<mpc::ClosedLoop>(scenario_.model, scenario_.problem, scenario_.mpc);
      Sample sample;
      sample.index = first + b;
      sample.xi = x.col(b);
      sample.theta = scenario_.theta_from_germ(sample.xi);
      sample.weight = weights(b);
      batch[static_cast<std::size_t>(b)] = run_sample_safely(*loop, sample, quantities_, instants_);
    });
  });
  Eigen::MatrixXd y(quantities_ * instants_, x.cols());
  for (Eigen::Index b = 0; b < x.cols(); ++b) {
    const Eigen::MatrixXd& v = batch[static_cast<std::size_t>(b)].values;
    y.col(b) = Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
    failed_runs_ += batch[static_cast<std::size_t>(b)].failed;
    runs_.push_back(std::move(batch[static_cast<std::size_t>(b)]));
    if (options_.observer) {
      options_.observer->on_sample({static_cast<std::int64_t>(runs_.size()), progress_total, failed_runs_, elapsed()});
    }
  }
  return y;
}

void BatchStudy::probe_noise(RunSummary& s) {
  const int count = static_cast<int>(std::min<std::int64_t>(options_.noise_probes, static_cast<std::int64_t>(runs_.size())));
  probes_.assign(static_cast<std::size_t>(count), Eigen::VectorXd());
  const mpc::MpcOptions reference_options = noise_reference_options(scenario_.mpc);
  workers_->arena.execute([&] {
    tbb::enumerable_thread_specific<std::unique_ptr<mpc::ClosedLoop>> reference_loops;
    tbb::parallel_for(0, count, [&](int i) {
      const SampleResult& r = runs_[static_cast<std::size_t>(i)];
      if (r.failed) return;
      std::unique_ptr<mpc::ClosedLoop>& reference = reference_loops.local();
      if (!reference) reference = std::make_unique<mpc::ClosedLoop>(scenario_.model, scenario_.problem, reference_options);
      Sample sample;
      sample.index = r.index;
      sample.xi = r.xi;
      sample.theta = r.theta;
      const SampleResult tight = run_sample_safely(*reference, sample, quantities_, instants_);
      if (!tight.failed) probes_[static_cast<std::size_t>(i)] = largest_difference(r.values, tight.values);
    });
  });
  s.wall_seconds = elapsed();
  s.cpu_seconds = process_cpu_seconds() - cpu_start_;
}

Result BatchStudy::result_frame() const {
  Result result;
  result.method = Method::Gpc;
  result.quantities = scenario_.quantity_names();
  for (const auto& u : scenario_.uncertain) result.parameters.push_back(u.name);
  result.times.resize(instants_);
  for (int k = 0; k < instants_; ++k) result.times(k) = scenario_.problem.time_of_step(k);
  return result;
}

Eigen::MatrixXd BatchStudy::reshape(const Eigen::VectorXd& v) const {
  return Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(v.data(), quantities_, instants_));
}

void BatchStudy::set_from_expansion(Result& result, const chaos::Expansion& expansion) const {
  set_from_expansion(result, expansion, expansion.higher_moments());
}

void BatchStudy::set_from_expansion(Result& result, const chaos::Expansion& expansion,
                                    const chaos::HigherMoments& higher) const {
  result.skewness = reshape(higher.skewness);
  result.kurtosis = reshape(higher.kurtosis);
  const Eigen::MatrixXd first = expansion.first_order_sobol(), total = expansion.total_sobol();
  for (Eigen::Index d = 0; d < first.rows(); ++d) {
    result.first_order_sobol.push_back(reshape(first.row(d).transpose()));
    result.total_sobol.push_back(reshape(total.row(d).transpose()));
  }
  result.expansion = expansion;
}

void BatchStudy::reduce(Result& result, RunSummary& s) {
  const auto log = engine_log();
  BlockState totals(Method::Gpc, quantities_, instants_);
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    SampleResult& r = runs_[i];
    if (i < probes_.size()) r.probe_difference = std::move(probes_[i]);
    totals.add(r, result.times, options_.keep_samples);
    if (r.failed) log->warn("sample {} failed at t = {}: {}", r.index, totals.failures.back().time, r.failure);
  }
  totals.write_totals(s);
  result.failures = totals.failures;
  result.first_invalid_instant = totals.first_invalid_instant;
  for (SampleRecord& record : totals.records) {
    if (!options_.keep_samples) record.values = Eigen::MatrixXd();
    result.samples.push_back(std::move(record));
  }
  s.samples = totals.samples;
  if (options_.observer) options_.observer->on_finish({s.samples, s.samples, s.failed_samples, elapsed()});
  apply_noise_floor(noise_floor(scenario_, totals.probe_difference, totals.probes), result, s);
  s.moments_valid = result.mean.allFinite();
}

}  // namespace hps::uq
