#include "hps/chaos/pick_freeze_sobol.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace hps::chaos {
namespace {

struct Indices {
  Eigen::VectorXd first, total;
};

// The estimators on rows `rows` of one output (a, b, ab: length N each).
Indices estimate(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::vector<Eigen::VectorXd>& ab,
                 const std::vector<Eigen::Index>& rows) {
  const auto d = static_cast<Eigen::Index>(ab.size());
  const double n = static_cast<double>(rows.size());
  double mean = 0.0;
  for (const Eigen::Index j : rows) mean += a(j) + b(j);
  mean /= 2.0 * n;
  double variance = 0.0;
  for (const Eigen::Index j : rows) variance += (a(j) - mean) * (a(j) - mean) + (b(j) - mean) * (b(j) - mean);
  variance /= 2.0 * n;
  Indices out{Eigen::VectorXd::Constant(d, std::numeric_limits<double>::quiet_NaN()),
              Eigen::VectorXd::Constant(d, std::numeric_limits<double>::quiet_NaN())};
  // The same rule as chaos::Expansion: a spread below 1e-10 of the root mean
  // square is rounding.
  if (!(variance > 1e-20 * (variance + mean * mean))) return out;
  for (Eigen::Index i = 0; i < d; ++i) {
    const Eigen::VectorXd& abi = ab[static_cast<std::size_t>(i)];
    double first = 0.0, total = 0.0;
    for (const Eigen::Index j : rows) {
      first += (b(j) - mean) * (abi(j) - a(j));
      total += (a(j) - abi(j)) * (a(j) - abi(j));
    }
    out.first(i) = first / n / variance;
    out.total(i) = total / (2.0 * n) / variance;
  }
  return out;
}

double percentile(std::vector<double>& v, double p) {
  // The type-7 quantile (linear between order statistics), as numpy's default.
  std::sort(v.begin(), v.end());
  const double h = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

PickFreezeSobol pick_freeze_sobol(const Eigen::MatrixXd& f_a, const Eigen::MatrixXd& f_b,
                                  const std::vector<Eigen::MatrixXd>& f_ab, const PickFreezeOptions& options) {
  const Eigen::Index outputs = f_a.rows(), n = f_a.cols();
  const auto d = static_cast<Eigen::Index>(f_ab.size());
  if (f_b.rows() != outputs || f_b.cols() != n) throw std::invalid_argument("pick_freeze_sobol: A and B differ in size");
  for (const Eigen::MatrixXd& m : f_ab) {
    if (m.rows() != outputs || m.cols() != n) throw std::invalid_argument("pick_freeze_sobol: an A_B^i differs from A in size");
  }
  if (n < 2) throw std::invalid_argument("pick_freeze_sobol: need at least 2 rows, got " + std::to_string(n));
  if (d < 1) throw std::invalid_argument("pick_freeze_sobol: need at least one input");
  if (options.bootstrap_resamples < 10) {
    throw std::invalid_argument("pick_freeze_sobol: bootstrap_resamples must be at least 10, got " +
                                std::to_string(options.bootstrap_resamples));
  }
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw std::invalid_argument("pick_freeze_sobol: confidence must be in (0, 1)");
  }

  std::vector<Eigen::Index> all(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) all[static_cast<std::size_t>(j)] = j;
  const auto resamples = static_cast<std::size_t>(options.bootstrap_resamples);
  std::vector<std::vector<Eigen::Index>> drawn(resamples, std::vector<Eigen::Index>(static_cast<std::size_t>(n)));
  std::mt19937_64 stream(options.seed);
  for (auto& rows : drawn) {
    for (auto& j : rows) j = static_cast<Eigen::Index>(stream() % static_cast<std::uint64_t>(n));
  }

  PickFreezeSobol out;
  out.first.resize(outputs, d);
  out.total.resize(outputs, d);
  out.first_low.resize(outputs, d);
  out.first_high.resize(outputs, d);
  out.total_low.resize(outputs, d);
  out.total_high.resize(outputs, d);
  const double tail = (1.0 - options.confidence) / 2.0;
  const auto one_output = [&](int o) {
    const Eigen::VectorXd a = f_a.row(o).transpose(), b = f_b.row(o).transpose();
    std::vector<Eigen::VectorXd> ab;
    ab.reserve(static_cast<std::size_t>(d));
    for (const Eigen::MatrixXd& m : f_ab) ab.push_back(m.row(o).transpose());
    const Indices point = estimate(a, b, ab, all);
    out.first.row(o) = point.first.transpose();
    out.total.row(o) = point.total.transpose();
    std::vector<std::vector<double>> first(static_cast<std::size_t>(d)), total(static_cast<std::size_t>(d));
    for (const auto& rows : drawn) {
      const Indices again = estimate(a, b, ab, rows);
      for (Eigen::Index i = 0; i < d; ++i) {
        if (std::isnan(again.first(i))) continue;
        first[static_cast<std::size_t>(i)].push_back(again.first(i));
        total[static_cast<std::size_t>(i)].push_back(again.total(i));
      }
    }
    for (Eigen::Index i = 0; i < d; ++i) {
      auto& f = first[static_cast<std::size_t>(i)];
      auto& t = total[static_cast<std::size_t>(i)];
      if (std::isnan(point.first(i)) || f.size() < 2) {
        out.first_low(o, i) = out.first_high(o, i) = out.total_low(o, i) = out.total_high(o, i) =
            std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      out.first_low(o, i) = percentile(f, tail);
      out.first_high(o, i) = percentile(f, 1.0 - tail);
      out.total_low(o, i) = percentile(t, tail);
      out.total_high(o, i) = percentile(t, 1.0 - tail);
    }
  };
  if (options.parallel_for) {
    options.parallel_for(static_cast<int>(outputs), one_output);
  } else {
    for (Eigen::Index o = 0; o < outputs; ++o) one_output(static_cast<int>(o));
  }
  return out;
}

}  // namespace hps::chaos
