#pragma once

#include <cstdint>

#include <Eigen/Dense>

namespace hps::uq {

// Monte Carlo statistics of many cells at once (quantity × instant), updated
// one sample at a time with the one-pass Welford / Terriberry recurrences,
// and two of them merged with the pairwise update of Chan, Golub & LeVeque
// (1979) extended to the third and fourth central moments by Pébay (2008):
// memory is a few numbers per cell, whatever the sample count.
class StreamingMoments {
 public:
  StreamingMoments(Eigen::Index rows, Eigen::Index cols);

  // Adds one sample (rows × cols). Callers skip failed samples.
  void add(const Eigen::MatrixXd& x);
  // Makes this the statistics of this sample set followed by `right`'s.
  // Floating point is not associative: the result depends on how a set is
  // split, so callers merge in a fixed tree (engine/uq/reduce/block_tree.hpp).
  void merge(const StreamingMoments& right);

  // The raw state (central sums M2..M4), for checkpoints and shard files.
  struct Raw {
    std::int64_t n = 0;
    Eigen::MatrixXd mean, m2, m3, m4, min, max;
  };
  Raw raw() const { return {n_, mean_, m2_, m3_, m4_, min_, max_}; }
  static StreamingMoments from_raw(Raw raw);

  std::int64_t count() const { return n_; }
  const Eigen::MatrixXd& mean() const { return mean_; }
  Eigen::MatrixXd variance() const;          // population (1/n): the moment
  Eigen::MatrixXd skewness() const;          // NaN where the variance is zero to rounding
  Eigen::MatrixXd kurtosis() const;          // non-excess; NaN likewise
  Eigen::MatrixXd mean_standard_error() const;      // √(s²/n), s² the 1/(n-1) variance
  Eigen::MatrixXd variance_standard_error() const;  // √((μ₄ − σ⁴(n−3)/(n−1))/n)
  const Eigen::MatrixXd& minimum() const { return min_; }
  const Eigen::MatrixXd& maximum() const { return max_; }

  // The standard deviation counts as zero to rounding at or below this
  // fraction of the root mean square (the same rule as chaos::Expansion).
  static constexpr double zero_variance_tolerance = 1e-10;

 private:
  Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> zero_variance() const;

  std::int64_t n_ = 0;
  Eigen::MatrixXd mean_, m2_, m3_, m4_, min_, max_;
};

}  // namespace hps::uq
