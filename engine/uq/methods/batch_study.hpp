#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hps/chaos/expansion.hpp"
#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/sample_result.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// The closed loops of a gPC study that picks its points as it goes (the
// adaptive Leja grid, the split at kinks), in one process: batches of germ
// points run in parallel, kept in the order run, then reduced as one block of
// a blocked study is. The studies themselves only choose the points and the
// moments.
class BatchStudy {
 public:
  BatchStudy(const Scenario& scenario, const RunOptions& options, int threads);
  ~BatchStudy();
  BatchStudy(const BatchStudy&) = delete;
  BatchStudy& operator=(const BatchStudy&) = delete;

  int quantities() const { return quantities_; }
  int instants() const { return instants_; }

  // Runs the closed loops at the columns of x (germ points) with the given
  // quadrature weights; appends them to runs() in column order and returns
  // their values, one column each (quantity q at instant k in row
  // q + quantities·k). `progress_total` is what the observer is told the
  // study's size is.
  Eigen::MatrixXd run(const Eigen::MatrixXd& x, const Eigen::VectorXd& weights, std::int64_t progress_total);
  std::vector<SampleResult>& runs() { return runs_; }

  // Runs the first noise_probes closed loops again by the tight reference
  // solver (the solver-noise floor), and sets the summary's timings.
  void probe_noise(RunSummary& s);

  // A Result with its method, names and times, and a quantities × instants
  // matrix from one column of values.
  Result result_frame() const;
  Eigen::MatrixXd reshape(const Eigen::VectorXd& v) const;
  // Skewness, kurtosis and Sobol indices from the expansion, which is kept;
  // the higher moments by its exact fourth-power rule unless given.
  void set_from_expansion(Result& result, const chaos::Expansion& expansion) const;
  void set_from_expansion(Result& result, const chaos::Expansion& expansion, const chaos::HigherMoments& higher) const;

  // Reduces runs() (each with its weight set) into the result and summary:
  // failures, sample records, totals, the noise floor.
  void reduce(Result& result, RunSummary& s);

 private:
  struct Workers;
  double elapsed() const;

  const Scenario& scenario_;
  const RunOptions& options_;
  int quantities_;
  int instants_;
  std::unique_ptr<Workers> workers_;
  std::vector<SampleResult> runs_;
  std::int64_t failed_runs_ = 0;
  std::vector<Eigen::VectorXd> probes_;
  std::chrono::steady_clock::time_point wall_start_;
  double cpu_start_;
};

}  // namespace hps::uq
