#include "hps/uq/analysis/surrogate_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <utility>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/chaos/basis_samples.hpp"
#include "hps/uq/study/memory_budget.hpp"
#include "hps/chaos/germ.hpp"
#include "hps/huge_page_buffer.hpp"
#include "hps/simd_clones.hpp"
#include "hps/uq/analysis/order_statistics.hpp"
#include "hps/uq/study/sample_plan.hpp"

namespace hps::uq {
namespace {

// Outputs per product: 8 · quantities coefficient columns, split over the
// samples. Each product rebuilds Φ from the univariate tables (dim
// multiplies per entry of Φ against 8 · quantities in the product), so
// smaller products cost more; larger ones take more memory.
constexpr int kInstantsPerBlock = 8;
// Samples per task while the basis is tabulated and the surrogate evaluated
// and scanned (a multiple of BasisSamples' 16-sample tiles; 32 outputs of
// them, 1 MB, stay in a core's cache between the product and the scan).
constexpr Eigen::Index kSamplesPerTask = 4096;

// One thread's scratch.
struct Worker {
  chaos::BasisSamples::Workspace product;
  OrderStatisticsWorkspace order;
  std::vector<double> q_out;
};

// What one pass over an output's surrogate values counts: the values at or
// below `low` and at or above `high`, and their range for the quantiles.
struct OutputScan {
  std::int64_t below = 0, above = 0;
  ValueRange range;
};

using Lanes = double __attribute__((vector_size(64)));           // 8 samples
using LaneMask = std::int64_t __attribute__((vector_size(64)));  // a comparison's lanes: −1 or 0
constexpr int kLanes = 8;

// Clips each value to [clip_low, clip_high] (in place), counts the bound
// touches, folds the values into the samples' running lowest and highest,
// and finds the range, in one pass. Every step is exact and lane-wise, with
// std::min / std::max's comparisons (a NaN never replaces a number), so the
// result is the same whatever vector unit runs it.
HPS_SIMD_CLONES
OutputScan scan_output(double* __restrict v, Eigen::Index n, double clip_low, double clip_high, double low, double high,
                       double* __restrict lowest, double* __restrict highest) {
  const Lanes clip_lo = Lanes{} + clip_low, clip_hi = Lanes{} + clip_high;
  Lanes least = Lanes{} + std::numeric_limits<double>::infinity(), most = -least;
  LaneMask below = {}, above = {}, not_finite = {};
  Eigen::Index s = 0;
  for (; s + kLanes <= n; s += kLanes) {
    Lanes x, lo, hi;
    __builtin_memcpy(&x, v + s, sizeof x);
    __builtin_memcpy(&lo, lowest + s, sizeof lo);
    __builtin_memcpy(&hi, highest + s, sizeof hi);
    x = x < clip_lo ? clip_lo : x;
    x = clip_hi < x ? clip_hi : x;
    lo = x < lo ? x : lo;
    hi = hi < x ? x : hi;
    below -= x <= low;  // a true comparison is −1
    above -= x >= high;
    not_finite |= ~(x - x == 0);  // NaN and ±∞ alike
    least = x < least ? x : least;
    most = most < x ? x : most;
    __builtin_memcpy(v + s, &x, sizeof x);
    __builtin_memcpy(lowest + s, &lo, sizeof lo);
    __builtin_memcpy(highest + s, &hi, sizeof hi);
  }
  OutputScan out;
  for (int l = 0; l < kLanes; ++l) {
    out.below += below[l];
    out.above += above[l];
    out.range.merge({least[l], most[l], not_finite[l] == 0});
  }
  for (; s < n; ++s) {
    const double x = std::min(std::max(v[s], clip_low), clip_high);
    v[s] = x;
    lowest[s] = std::min(lowest[s], x);
    highest[s] = std::max(highest[s], x);
    out.below += x <= low;
    out.above += x >= high;
    out.range.merge({x, x, std::isfinite(x)});
  }
  return out;
}

// One product of the basis with some coefficient columns (output q at
// instant k is column k · quantities + q), over the listed terms only, or
// over all terms when `terms` is empty.
struct Piece {
  std::vector<int> columns;
  std::vector<int> terms;
  Eigen::MatrixXd coefficients;  // the terms' rows of those columns
};

// The outputs at valid instants (every coefficient of the instant finite),
// in products of at most `instants` · quantities columns. A sparse
// expansion gives each quantity its own terms (engine/chaos/sparse_expansion.hpp):
// then each product is one quantity's instants over the terms they use,
// since the full basis would spend most of its work on zero coefficients;
// otherwise `instants` instants of every quantity over every term.
std::vector<Piece> split_into_pieces(const Eigen::MatrixXd& coefficients, int quantities, int instants) {
  const auto terms = static_cast<int>(coefficients.rows());
  const int nt = static_cast<int>(coefficients.cols()) / quantities;
  std::vector<int> valid;
  for (int k = 0; k < nt; ++k) {
    if (coefficients.middleCols(static_cast<Eigen::Index>(k) * quantities, quantities).allFinite()) valid.push_back(k);
  }
  const auto used_terms = [&](const std::vector<int>& columns) {
    std::vector<int> used;
    for (int t = 0; t < terms; ++t) {
      for (const int c : columns) {
        if (coefficients(t, c) != 0.0) {
          used.push_back(t);
          break;
        }
      }
    }
    return used;
  };
  const auto gather = [&](Piece& piece) {
    piece.coefficients.resize(piece.terms.empty() ? terms : static_cast<Eigen::Index>(piece.terms.size()),
                              static_cast<Eigen::Index>(piece.columns.size()));
    for (std::size_t j = 0; j < piece.columns.size(); ++j) {
      const auto column = static_cast<Eigen::Index>(j);
      if (piece.terms.empty()) {
        piece.coefficients.col(column) = coefficients.col(piece.columns[j]);
      } else {
        for (std::size_t t = 0; t < piece.terms.size(); ++t)
          piece.coefficients(static_cast<Eigen::Index>(t), column) = coefficients(piece.terms[t], piece.columns[j]);
      }
    }
  };
  std::vector<std::vector<int>> per_quantity(static_cast<std::size_t>(quantities));
  std::size_t sparse_work = 0;
  for (int q = 0; q < quantities; ++q) {
    std::vector<int>& columns = per_quantity[static_cast<std::size_t>(q)];
    for (const int k : valid) columns.push_back(k * quantities + q);
    sparse_work += used_terms(columns).size();
  }
  std::vector<Piece> pieces;
  // Each product rebuilds its terms' basis values, so one quantity's pieces
  // pay that once per `instants` · quantities outputs instead of once per
  // `instants` · quantities mixed ones: worth it when the quantities use
  // clearly fewer terms than the whole basis.
  if (4 * sparse_work < 3 * static_cast<std::size_t>(quantities) * static_cast<std::size_t>(terms)) {
    const std::size_t width = static_cast<std::size_t>(instants) * static_cast<std::size_t>(quantities);
    for (const std::vector<int>& columns : per_quantity) {
      for (std::size_t first = 0; first < columns.size(); first += width) {
        Piece piece;
        piece.columns.assign(columns.begin() + static_cast<std::ptrdiff_t>(first),
                             columns.begin() + static_cast<std::ptrdiff_t>(std::min(columns.size(), first + width)));
        piece.terms = used_terms(piece.columns);
        if (piece.terms.empty()) piece.terms.push_back(0);  // an output that is zero everywhere
        gather(piece);
        pieces.push_back(std::move(piece));
      }
    }
    return pieces;
  }
  for (std::size_t first = 0; first < valid.size(); first += static_cast<std::size_t>(instants)) {
    Piece piece;
    for (std::size_t i = first; i < std::min(valid.size(), first + static_cast<std::size_t>(instants)); ++i) {
      for (int q = 0; q < quantities; ++q) piece.columns.push_back(valid[i] * quantities + q);
    }
    gather(piece);
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

}  // namespace

SurrogateAnalysis analyze_surrogate(const Scenario& scenario, const Result& result, const SurrogateOptions& options) {
  if (!result.expansion) throw std::invalid_argument("analyze_surrogate: needs a gPC result");
  if (options.samples < 2) throw std::invalid_argument("analyze_surrogate: needs at least 2 samples");
  if (options.threads < 0) throw std::invalid_argument("analyze_surrogate: threads must be 0 (all cores) or more");
  if (!std::is_sorted(options.levels.begin(), options.levels.end()) ||
      std::any_of(options.levels.begin(), options.levels.end(), [](double p) { return !(p >= 0.0 && p <= 1.0); })) {
    throw std::invalid_argument("analyze_surrogate: levels must be increasing probabilities");
  }
  const chaos::Expansion& expansion = *result.expansion;
  const chaos::PolynomialBasis& basis = expansion.basis();
  const int nq = result.quantity_count(), nt = result.instant_count(), dim = basis.dim();
  const auto samples = static_cast<Eigen::Index>(options.samples);
  int basis_rows = 0;
  for (int d = 0; d < dim; ++d) basis_rows += basis.indices().max_degree(d) + 1;
  check_surrogate_memory("surrogate.samples", dim, basis_rows, nq, options.samples);
  const mpc::MpcProblem& p = scenario.problem;

  SurrogateAnalysis a;
  a.samples = options.samples;
  a.levels = options.levels;
  a.sizing_probability = options.sizing_probability;
  a.lower_bound.resize(nq);
  a.upper_bound.resize(nq);
  a.lower_bound << p.state_lower, p.input_lower;
  a.upper_bound << p.state_upper, p.input_upper;
  // A value at or beyond these touches its bound (SurrogateOptions::touch_tolerance).
  const Eigen::VectorXd tolerance = options.touch_tolerance * (a.upper_bound - a.lower_bound);
  const Eigen::VectorXd touches_low = a.lower_bound + tolerance, touches_high = a.upper_bound - tolerance;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  a.quantiles.assign(options.levels.size(), Eigen::MatrixXd::Constant(nq, nt, nan));
  a.p_touch_lower = Eigen::MatrixXd::Constant(nq, nt, nan);
  a.p_touch_upper = Eigen::MatrixXd::Constant(nq, nt, nan);
  a.peak_size = Eigen::VectorXd::Constant(nq, nan);
  a.p_touch_any = Eigen::VectorXd::Constant(nq, nan);

  // The germ samples come from one generator in sample order, so the sample
  // set is the same whatever the thread count; only the uniform draws are
  // serial (a germ's quantile function, in long double, is not cheap).
  // The large arrays in huge pages (hps/huge_page_buffer.hpp): touched
  // first, their 4 KiB pages would cost more than the products.
  const auto matrix = [](HugePageBuffer& buffer, Eigen::Index rows, Eigen::Index cols) {
    buffer = HugePageBuffer(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
    return Eigen::Map<Eigen::MatrixXd>(buffer.data(), rows, cols);
  };
  HugePageBuffer xi_buffer, values_buffer, lowest_buffer, highest_buffer;
  Eigen::Map<Eigen::MatrixXd> xi = matrix(xi_buffer, dim, samples);
  {
    std::mt19937_64 rng = seeded_generator(options.seed, 0x5A5A5A5A5A5A5A5AULL);
    for (Eigen::Index s = 0; s < samples; ++s) {
      for (int d = 0; d < dim; ++d) xi(d, s) = to_unit_interval(rng());
    }
  }

  chaos::BasisSamples table(basis, samples);
  // The surrogate at every sample for one block of instants, and each
  // sample's lowest and highest value of each quantity over the instants so
  // far, shared by the threads: fresh pages are slow to fault in on some
  // virtual machines (docs/performance-history.md, "The gPC finish in
  // parallel, and fresh pages"), so one of each, not one per thread.
  Eigen::Map<Eigen::MatrixXd> values =
      matrix(values_buffer, samples, static_cast<Eigen::Index>(kInstantsPerBlock) * nq);
  Eigen::Map<Eigen::MatrixXd> lowest = matrix(lowest_buffer, samples, nq), highest = matrix(highest_buffer, samples, nq);
  const Eigen::Index chunks = (samples + kSamplesPerTask - 1) / kSamplesPerTask;
  const auto chunk_rows = [&](Eigen::Index chunk) {
    const Eigen::Index begin = chunk * kSamplesPerTask;
    return std::pair{begin, std::min(kSamplesPerTask, samples - begin)};
  };
  tbb::enumerable_thread_specific<Worker> workers;
  const std::vector<Piece> pieces = split_into_pieces(expansion.coefficients(), nq, kInstantsPerBlock);
  const bool any_valid_instant = !pieces.empty();
  tbb::task_arena(options.threads > 0 ? options.threads : tbb::info::default_concurrency()).execute([&] {
    // The germs from the uniform draws, and the basis at each germ sample in
    // factored form (every sample is mapped and tabulated alone, so the split
    // does not matter).
    tbb::parallel_for(Eigen::Index{0}, chunks, [&](Eigen::Index chunk) {
      const auto [begin, size] = chunk_rows(chunk);
      auto germs = xi.middleCols(begin, size);
      for (Eigen::Index s = 0; s < size; ++s) {
        for (int d = 0; d < dim; ++d) germs(d, s) = chaos::germ_from_unit(basis.germs()[d], germs(d, s));
      }
      table.set_samples(begin, germs);
      lowest.middleRows(begin, size).setConstant(std::numeric_limits<double>::infinity());
      highest.middleRows(begin, size).setConstant(-std::numeric_limits<double>::infinity());
    });

    std::vector<OutputScan> parts;  // chunk-major: each chunk's scan of each output
    for (const Piece& piece : pieces) {
      const std::size_t width = piece.columns.size();
      auto block = values.leftCols(static_cast<Eigen::Index>(width));
      parts.assign(static_cast<std::size_t>(chunks) * width, OutputScan{});
      // Per chunk of samples, while its values are in cache: the product
      // (every sample's value is its own sum), then one pass over each output.
      tbb::parallel_for(Eigen::Index{0}, chunks, [&](Eigen::Index chunk) {
        const auto [begin, size] = chunk_rows(chunk);
        Worker& w = workers.local();
        if (piece.terms.empty()) {
          table.evaluate(begin, piece.coefficients, block.middleRows(begin, size), w.product);
        } else {
          table.evaluate_terms(begin, piece.terms, piece.coefficients, block.middleRows(begin, size), w.product);
        }
        for (std::size_t i = 0; i < width; ++i) {
          const int q = piece.columns[i] % nq;
          const bool clip = options.clip_inputs && q >= scenario.model->nx();
          const double inf = std::numeric_limits<double>::infinity();
          parts[static_cast<std::size_t>(chunk) * width + i] =
              scan_output(&block(begin, static_cast<Eigen::Index>(i)), size, clip ? a.lower_bound(q) : -inf,
                          clip ? a.upper_bound(q) : inf, touches_low(q), touches_high(q), &lowest(begin, q),
                          &highest(begin, q));
        }
      });
      // Each output alone: its chunks' counts and ranges (integer sums, minima
      // and maxima: exact in any order), then the quantiles.
      tbb::parallel_for(std::size_t{0}, width, [&](std::size_t i) {
        Worker& w = workers.local();
        const int k = piece.columns[i] / nq, q = piece.columns[i] % nq;
        OutputScan scan = parts[i];
        for (Eigen::Index chunk = 1; chunk < chunks; ++chunk) {
          const OutputScan& part = parts[static_cast<std::size_t>(chunk) * width + i];
          scan.below += part.below;
          scan.above += part.above;
          scan.range.merge(part.range);
        }
        a.p_touch_lower(q, k) = static_cast<double>(scan.below) / static_cast<double>(samples);
        a.p_touch_upper(q, k) = static_cast<double>(scan.above) / static_cast<double>(samples);
        // The column's order is not needed any more: the selection may reorder it.
        w.q_out.resize(options.levels.size());
        type7_quantiles(std::span<double>(&block(0, static_cast<Eigen::Index>(i)), static_cast<std::size_t>(samples)),
                        scan.range, options.levels, w.q_out, w.order);
        for (std::size_t l = 0; l < w.q_out.size(); ++l) a.quantiles[l](q, k) = w.q_out[l];
      });
    }
  });

  if (any_valid_instant) {
    OrderStatisticsWorkspace order;
    const std::vector<double> level{options.sizing_probability};
    std::vector<double> q_out(1);
    const std::span<double> peak(values.col(0).data(), static_cast<std::size_t>(samples));  // done with
    for (int q = 0; q < nq; ++q) {
      // max_t |q(t)| and "touched a bound at some instant" from the extremes
      // over the instants. The peak is +0 where every value is ±0 or none
      // is valid (std::max keeps its first of equal arguments).
      for (Eigen::Index s = 0; s < samples; ++s) peak[static_cast<std::size_t>(s)] = std::max({0.0, highest(s, q), -lowest(s, q)});
      const auto touched = (lowest.col(q).array() <= touches_low(q)) || (highest.col(q).array() >= touches_high(q));
      type7_quantiles(peak, level, q_out, order);
      a.peak_size(q) = q_out[0];
      a.p_touch_any(q) = static_cast<double>(touched.count()) / static_cast<double>(samples);
    }
  }
  return a;
}

}  // namespace hps::uq
