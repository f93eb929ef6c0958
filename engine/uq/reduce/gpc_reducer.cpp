#include "hps/uq/reduce/gpc_reducer.hpp"

#include <limits>
#include <optional>
#include <utility>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_invoke.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/chaos/fourth_power_quadrature.hpp"
#include "hps/chaos/sampled_moments.hpp"
#include "hps/chaos/moment_error.hpp"
#include "hps/chaos/projection.hpp"

namespace hps::uq {
namespace {

// Outputs (quantity × instant) per task: enough for the products to run at
// speed, few enough that two threads share a small study's outputs evenly.
constexpr Eigen::Index kOutputsPerTask = 32;

}  // namespace

void finish_gpc(const chaos::PolynomialBasis& basis, const chaos::PolynomialBasis& resolved, BlockState&& root,
                bool keep_samples, int threads, Result& result) {
  const int quantities = result.quantity_count(), instants = result.instant_count();
  const auto nodes = static_cast<Eigen::Index>(root.records.size());
  chaos::Grid grid;
  grid.nodes.resize(resolved.dim(), nodes);
  grid.weights.resize(nodes);
  Eigen::MatrixXd values(quantities * instants, nodes);
  for (Eigen::Index j = 0; j < nodes; ++j) {
    const SampleRecord& node = root.records[static_cast<std::size_t>(j)];
    grid.nodes.col(j) = node.xi;
    grid.weights(j) = node.weight;
    values.col(j) = Eigen::Map<const Eigen::VectorXd>(node.values.data(), node.values.size());
  }
  // Each output's coefficients, higher moments and error estimate depend on
  // its own row of values alone (chaos's products sum every entry in a fixed
  // order), so blocks of outputs run in parallel with the same bits on any
  // number of threads.
  const Eigen::Index outputs = values.rows();
  Eigen::MatrixXd coefficients(basis.size(), outputs);
  Eigen::VectorXd skewness(outputs), kurtosis(outputs), mean_error(outputs), variance_error(outputs);
  std::optional<chaos::DiscreteSpectrum> spectrum, resolved_spectrum;
  std::optional<chaos::FourthPowerQuadrature> fourth_power;
  tbb::task_arena(threads).execute([&] {
    tbb::parallel_invoke([&] { spectrum.emplace(basis, grid); }, [&] { resolved_spectrum.emplace(resolved, grid); },
                         [&] {
                           if (chaos::FourthPowerQuadrature::fits(basis)) fourth_power.emplace(basis);
                         });
    tbb::parallel_for(
        tbb::blocked_range<Eigen::Index>(0, outputs, kOutputsPerTask),
        [&](const tbb::blocked_range<Eigen::Index>& r) {
          const Eigen::Index first = r.begin(), count = r.size();
          const auto block = values.middleRows(first, count);
          const chaos::Expansion part(basis, spectrum->of(block));
          const chaos::HigherMoments higher =
              fourth_power ? fourth_power->moments(part) : chaos::sampled_higher_moments(part, chaos::kSampledMomentPoints);
          const chaos::MomentErrors errors = chaos::estimate_moment_errors(*resolved_spectrum, block, part);
          coefficients.middleCols(first, count) = part.coefficients();
          skewness.segment(first, count) = higher.skewness;
          kurtosis.segment(first, count) = higher.kurtosis;
          mean_error.segment(first, count) = errors.mean;
          variance_error.segment(first, count) = errors.variance;
        },
        tbb::simple_partitioner());
  });
  const chaos::Expansion expansion(basis, std::move(coefficients));
  const int first_invalid = root.first_invalid_instant;
  const auto reshape = [&](const Eigen::VectorXd& v) {
    Eigen::MatrixXd m = Eigen::Map<const Eigen::MatrixXd>(v.data(), quantities, instants);
    if (first_invalid >= 0) {
      m.rightCols(instants - first_invalid).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    return m;
  };
  result.mean = reshape(expansion.mean());
  result.variance = reshape(expansion.variance());
  result.skewness = reshape(skewness);
  result.kurtosis = reshape(kurtosis);
  const Eigen::MatrixXd first = expansion.first_order_sobol(), total = expansion.total_sobol();
  result.first_order_sobol.clear();
  result.total_sobol.clear();
  for (Eigen::Index d = 0; d < first.rows(); ++d) {
    result.first_order_sobol.push_back(reshape(first.row(d).transpose()));
    result.total_sobol.push_back(reshape(total.row(d).transpose()));
  }
  result.mean_error = reshape(mean_error);
  result.variance_error = reshape(variance_error);
  result.first_invalid_instant = first_invalid;
  result.used_samples = nodes;
  result.expansion = expansion;
  if (!keep_samples) {
    for (SampleRecord& node : root.records) node.values = Eigen::MatrixXd();
  }
  result.samples = std::move(root.records);
}

}  // namespace hps::uq
