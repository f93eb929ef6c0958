#include "hps/uq/reliability/importance_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "hps/uq/reliability/binomial_interval.hpp"
#include "hps/uq/reliability/pareto_tail.hpp"
#include "hps/uq/reliability/standard_normal_space.hpp"

namespace hps::uq::reliability {
namespace {

// The surrogate's streams: one per cross-entropy iteration (fewer than
// these), then the widening's and the final check's.
constexpr std::uint64_t kWideningStream = 999, kCheckStream = 1000;

// log φ(z) − log h(z) for the columns of z.
Eigen::VectorXd log_weights(const BiasingDensity& h, const Eigen::MatrixXd& z) {
  Eigen::VectorXd w(z.cols());
  for (Eigen::Index i = 0; i < z.cols(); ++i) w(i) = log_standard_normal_density(z.col(i)) - h.log_density(z.col(i));
  return w;
}

// The Gaussian of the columns of ze weighted by exp(lw) (the cross-entropy
// update), with a floor that keeps it proper when the points lie on a line.
BiasingDensity weighted_gaussian(const Eigen::MatrixXd& ze, const Eigen::VectorXd& lw) {
  const Eigen::Index d = ze.rows();
  const Eigen::VectorXd w = (lw.array() - lw.maxCoeff()).exp().matrix();
  const double total = w.sum();
  const Eigen::VectorXd mean = ze * w / total;
  const Eigen::MatrixXd centred = ze.colwise() - mean;
  Eigen::MatrixXd covariance = centred * w.asDiagonal() * centred.transpose() / total;
  covariance += 1e-6 * Eigen::MatrixXd::Identity(d, d);
  return BiasingDensity(mean, covariance);
}

Eigen::MatrixXd draw_points(const BiasingDensity& h, std::uint64_t seed, StreamFamily family, std::uint64_t level,
                            std::int64_t first, std::int64_t n) {
  Eigen::MatrixXd z(h.mean().size(), n);
  for (std::int64_t i = 0; i < n; ++i) {
    std::mt19937_64 rng = stream_generator(seed, family, level, static_cast<std::uint64_t>(first + i));
    z.col(i) = h.draw(rng);
  }
  return z;
}

}  // namespace

BiasingDensity::BiasingDensity(Eigen::VectorXd mean, Eigen::MatrixXd covariance)
    : mean_(std::move(mean)), covariance_(std::move(covariance)) {
  Eigen::LLT<Eigen::MatrixXd> llt(covariance_);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("biasing density: covariance not positive definite");
  lower_ = llt.matrixL();
  log_normalisation_ = -0.5 * static_cast<double>(mean_.size()) * std::log(2.0 * std::numbers::pi) -
                       lower_.diagonal().array().log().sum();
}

BiasingDensity BiasingDensity::standard(int dimension) {
  return BiasingDensity(Eigen::VectorXd::Zero(dimension), Eigen::MatrixXd::Identity(dimension, dimension));
}

double BiasingDensity::log_density(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  const Eigen::VectorXd y = lower_.triangularView<Eigen::Lower>().solve(z - mean_);
  return log_normalisation_ - 0.5 * y.squaredNorm();
}

Eigen::VectorXd BiasingDensity::draw(std::mt19937_64& rng) const {
  return mean_ + lower_ * standard_normal_point(rng, static_cast<int>(mean_.size()));
}

BiasingFit fit_biasing_density(LimitState& cheap, const BiasingOptions& o) {
  const int d = cheap.dimension();
  if (o.samples < 10 || !(o.elite_fraction > 0.0 && o.elite_fraction < 1.0) || !(o.widening >= 1.0) ||
      o.max_iterations < 1 || static_cast<std::uint64_t>(o.max_iterations) >= kWideningStream) {
    throw std::invalid_argument(
        "biasing fit: expected samples >= 10, 0 < elite_fraction < 1, widening >= 1 and 1 <= max_iterations < 999");
  }
  BiasingFit fit;
  fit.density = BiasingDensity::standard(d);
  const auto elites_wanted = std::max<std::int64_t>(d + 2, static_cast<std::int64_t>(std::ceil(o.elite_fraction * static_cast<double>(o.samples))));
  for (int it = 0; it < o.max_iterations && !fit.reached_event; ++it) {
    const Eigen::MatrixXd z = draw_points(fit.density, o.seed, StreamFamily::Surrogate, static_cast<std::uint64_t>(it), 0, o.samples);
    const Eigen::VectorXd g = cheap.evaluate(z).g;
    std::vector<Eigen::Index> order(static_cast<std::size_t>(o.samples));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return g(a) > g(b); });
    const double level = g(order[static_cast<std::size_t>(elites_wanted - 1)]);
    if (!std::isfinite(level)) break;
    fit.reached_event = level > 0.0;
    std::vector<Eigen::Index> elites;
    for (Eigen::Index i : order) {
      if (fit.reached_event ? g(i) > 0.0 : g(i) >= level) elites.push_back(i);
    }
    Eigen::MatrixXd ze(d, static_cast<Eigen::Index>(elites.size()));
    for (std::size_t k = 0; k < elites.size(); ++k) ze.col(static_cast<Eigen::Index>(k)) = z.col(elites[k]);
    fit.density = weighted_gaussian(ze, log_weights(fit.density, ze));
    fit.iterations = it + 1;
  }
  // The surrogate's event, enlarged to the level b < 0 at which the surrogate
  // gives it `widening` times its own probability: where the surrogate
  // places the limit surface too far out, the true event's points nearer the
  // origin would otherwise get weights φ/h that no sample of h shows until
  // one dominates the estimate.
  if (fit.reached_event && o.widening > 1.0) {
    const Eigen::MatrixXd z = draw_points(fit.density, o.seed, StreamFamily::Surrogate, kWideningStream, 0, o.samples);
    const Eigen::VectorXd g = cheap.evaluate(z).g;
    const Eigen::VectorXd lw = log_weights(fit.density, z);
    std::vector<Eigen::Index> order(static_cast<std::size_t>(o.samples));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return g(a) > g(b); });
    double inside = 0.0;
    for (Eigen::Index i = 0; i < g.size(); ++i) {
      if (g(i) > 0.0) inside += std::exp(lw(i));
    }
    std::vector<Eigen::Index> kept;
    double mass = 0.0;
    for (Eigen::Index i : order) {
      if (!std::isfinite(g(i)) || (g(i) <= 0.0 && mass >= o.widening * inside)) break;
      mass += std::exp(lw(i));
      kept.push_back(i);
    }
    if (static_cast<std::int64_t>(kept.size()) >= d + 2) {
      Eigen::MatrixXd ze(d, static_cast<Eigen::Index>(kept.size()));
      Eigen::VectorXd lwe(static_cast<Eigen::Index>(kept.size()));
      for (std::size_t k = 0; k < kept.size(); ++k) {
        ze.col(static_cast<Eigen::Index>(k)) = z.col(kept[k]);
        lwe(static_cast<Eigen::Index>(k)) = lw(kept[k]);
      }
      fit.density = weighted_gaussian(ze, lwe);
    }
  }
  // A density narrower than φ across the limit surface gives the points deep
  // inside the event weights φ/h that grow without bound; with no
  // eigenvalue below 1 the weights stay bounded where the event is convex.
  {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(fit.density.covariance());
    const Eigen::VectorXd floored = eigen.eigenvalues().cwiseMax(1.0);
    fit.density = BiasingDensity(fit.density.mean(),
                                 eigen.eigenvectors() * floored.asDiagonal() * eigen.eigenvectors().transpose());
  }
  // The cheap limit state's P and the spread of the weights, on fresh points.
  const Eigen::MatrixXd z = draw_points(fit.density, o.seed, StreamFamily::Surrogate, kCheckStream, 0, o.samples);
  const Eigen::VectorXd g = cheap.evaluate(z).g;
  const Eigen::VectorXd lw = log_weights(fit.density, z);
  double sum = 0.0, sum2 = 0.0;
  for (Eigen::Index i = 0; i < z.cols(); ++i) {
    if (!(g(i) > 0.0)) continue;
    const double w = std::exp(lw(i));
    sum += w;
    sum2 += w * w;
  }
  const double n = static_cast<double>(o.samples);
  fit.probability = sum / n;
  fit.unit_cov2 = fit.probability > 0.0 ? std::max(0.0, sum2 / n / (fit.probability * fit.probability) - 1.0)
                                        : std::numeric_limits<double>::infinity();
  return fit;
}

RiskEstimate estimate_importance(LimitState& g, const BiasingDensity& h, const ImportanceOptions& o) {
  if (o.runs < 2) throw std::invalid_argument("importance sampling needs at least two runs");
  RiskEstimate e;
  e.method = RiskMethod::Importance;
  e.confidence = o.confidence;
  e.interval_kind = "lognormal";
  double sum = 0.0, sum2 = 0.0;
  std::vector<double> hit_weights;
  for (std::int64_t first = 0; first < o.runs; first += o.batch) {
    const std::int64_t n = std::min(o.batch, o.runs - first);
    const Eigen::MatrixXd z = draw_points(h, o.seed, StreamFamily::Importance, 0, first, n);
    const LimitStateValues v = g.evaluate(z);
    e.failed_runs += v.failed_runs;
    const Eigen::VectorXd lw = log_weights(h, z);
    for (std::int64_t i = 0; i < n; ++i) {
      if (!(v.g(i) > 0.0)) continue;
      const double w = std::exp(lw(i));
      sum += w;
      sum2 += w * w;
      hit_weights.push_back(w);
      ++e.hits;
      if (static_cast<std::int64_t>(e.hit_samples.size()) < o.max_recorded_hits) {
        e.hit_samples.push_back({z.col(i), g.parameters(z.col(i)), v.time(i), v.g(i)});
      }
    }
  }
  const double n = static_cast<double>(o.runs);
  e.runs = o.runs;
  e.probability = sum / n;
  const double variance = std::max(0.0, sum2 / n - e.probability * e.probability) / (n - 1.0);
  e.cov = e.probability > 0.0 ? std::sqrt(variance) / e.probability : std::numeric_limits<double>::infinity();
  const ProbabilityInterval interval = lognormal_interval(e.probability, e.cov, o.confidence);
  e.lower = interval.lower;
  e.upper = interval.upper;
  e.pareto_k = pareto_tail_shape(std::move(hit_weights));
  return e;
}

}  // namespace hps::uq::reliability
