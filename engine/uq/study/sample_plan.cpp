#include "hps/uq/study/sample_plan.hpp"

#include <numeric>
#include <random>
#include <stdexcept>

#include <boost/random/sobol.hpp>

#include "hps/chaos/moment_error.hpp"
#include "hps/chaos/multi_index_set.hpp"
#include "hps/chaos/smolyak_grid.hpp"

namespace hps::uq {
namespace {

chaos::MultiIndexSet basis_indices(const GpcOptions& o, int dim) {
  switch (o.basis) {
    case BasisKind::Tensor: return chaos::MultiIndexSet::tensor(std::vector<int>(dim, o.order));
    case BasisKind::Hyperbolic: return chaos::MultiIndexSet::hyperbolic(dim, o.order, o.q);
    default: return chaos::MultiIndexSet::total_degree(dim, o.order);
  }
}

}  // namespace

double to_unit_interval(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

std::mt19937_64 seeded_generator(std::uint64_t seed, std::uint64_t stream) {
  return std::mt19937_64(splitmix64(splitmix64(seed) ^ splitmix64(stream + 0x632BE59BD9B4E019ULL)));
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

SamplePlan SamplePlan::gpc(const Scenario& scenario, const GpcOptions& options) {
  SamplePlan plan(scenario, Method::Gpc);
  const int dim = scenario.dimension();
  const std::vector<chaos::Germ> germs = scenario.germs();
  if (options.grid == GridKind::Tensor) {
    std::vector<int> points(dim);
    for (int i = 0; i < dim; ++i) points[i] = options.points.size() == 1 ? options.points[0] : options.points[i];
    plan.grid_ = chaos::tensor_grid(germs, points);
    plan.resolved_basis_.emplace(germs, chaos::resolved_by_tensor_grid(points));
  } else {
    plan.grid_ = chaos::smolyak_grid(germs, options.level);
    plan.resolved_basis_.emplace(germs, chaos::resolved_by_smolyak_grid(dim, options.level));
  }
  plan.basis_.emplace(germs, basis_indices(options, dim));
  plan.size_ = plan.grid_.size();
  return plan;
}

SamplePlan SamplePlan::monte_carlo(const Scenario& scenario, const McOptions& options) {
  SamplePlan plan(scenario, Method::MonteCarlo);
  plan.mc_ = options;
  plan.size_ = options.samples;
  if (options.sampling == Sampling::LatinHypercube) {
    for (int d = 0; d < scenario.dimension(); ++d) {
      std::vector<std::int64_t> strata(static_cast<std::size_t>(options.samples));
      std::iota(strata.begin(), strata.end(), std::int64_t{0});
      // Fisher–Yates with our own index draws (std::shuffle's is unspecified).
      std::mt19937_64 rng = seeded_generator(options.seed, 0xFFFFFFFF00000000ULL + static_cast<std::uint64_t>(d));
      for (std::size_t i = strata.size(); i > 1; --i) {
        const std::size_t j = static_cast<std::size_t>(to_unit_interval(rng()) * static_cast<double>(i));
        std::swap(strata[i - 1], strata[std::min(j, i - 1)]);
      }
      plan.strata_.push_back(std::move(strata));
    }
  }
  return plan;
}

Eigen::VectorXd SamplePlan::unit_point(std::int64_t index) const {
  const int dim = scenario_->dimension();
  Eigen::VectorXd u(dim);
  switch (mc_.sampling) {
    case Sampling::Sobol: {
      // Boost's sequence starts after the origin (which would map to
      // infinite quantiles): point 0 is (1/2, ..., 1/2).
      boost::random::sobol engine(static_cast<unsigned>(dim));
      engine.discard(static_cast<std::uintmax_t>(index) * static_cast<std::uintmax_t>(dim));
      for (int d = 0; d < dim; ++d) u(d) = to_unit_interval(engine());
      break;
    }
    case Sampling::LatinHypercube: {
      std::mt19937_64 rng = seeded_generator(mc_.seed, static_cast<std::uint64_t>(index));
      for (int d = 0; d < dim; ++d) {
        u(d) = (static_cast<double>(strata_[d][static_cast<std::size_t>(index)]) + to_unit_interval(rng())) /
               static_cast<double>(size_);
      }
      break;
    }
    default: {
      std::mt19937_64 rng = seeded_generator(mc_.seed, static_cast<std::uint64_t>(index));
      for (int d = 0; d < dim; ++d) u(d) = to_unit_interval(rng());
    }
  }
  return u;
}

Sample SamplePlan::sample(std::int64_t index) const {
  if (index < 0 || index >= size_) throw std::out_of_range("SamplePlan::sample: index out of range");
  Sample s;
  s.index = index;
  if (method_ == Method::Gpc) {
    s.xi = grid_.nodes.col(index);
    s.weight = grid_.weights(index);
    s.theta = scenario_->theta_from_germ(s.xi);
  } else {
    s.xi = unit_point(index);
    s.weight = 1.0 / static_cast<double>(size_);
    s.theta = scenario_->theta_from_unit(s.xi);
  }
  return s;
}

}  // namespace hps::uq
