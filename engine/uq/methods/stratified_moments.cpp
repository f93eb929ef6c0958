#include "hps/uq/methods/stratified_moments.hpp"

#include <stdexcept>

namespace hps::uq {

MixtureMoments mixture_moments(const std::vector<double>& masses, const std::vector<Eigen::VectorXd>& means,
                               const std::vector<Eigen::VectorXd>& variances) {
  if (masses.size() != means.size() || masses.size() != variances.size() || means.empty()) {
    throw std::invalid_argument("mixture_moments: expected one mean and one variance per slab");
  }
  const Eigen::Index outputs = means.front().size();
  for (std::size_t k = 0; k < means.size(); ++k) {
    if (means[k].size() != outputs || variances[k].size() != outputs) {
      throw std::invalid_argument("mixture_moments: expected every slab's moments of one output count");
    }
  }
  MixtureMoments m;
  m.mean = Eigen::VectorXd::Zero(outputs);
  for (std::size_t k = 0; k < masses.size(); ++k) m.mean += masses[k] * means[k];
  m.variance = Eigen::VectorXd::Zero(outputs);
  for (std::size_t k = 0; k < masses.size(); ++k) {
    const Eigen::ArrayXd offset = (means[k] - m.mean).array();
    m.variance += (masses[k] * (variances[k].array().max(0.0) + offset.square())).matrix();
  }
  return m;
}

StratifiedMoments stratified_moments(const std::vector<double>& masses,
                                     const std::vector<chaos::ControlVariateEstimate>& per_slab) {
  if (masses.size() != per_slab.size() || per_slab.empty()) {
    throw std::invalid_argument("stratified_moments: expected one estimate per slab");
  }
  const Eigen::Index outputs = per_slab.front().mean.size();
  for (const chaos::ControlVariateEstimate& c : per_slab) {
    if (c.mean.size() != outputs || c.variance.size() != outputs || c.mean_standard_error.size() != outputs ||
        c.variance_standard_error.size() != outputs || c.mean_variance_covariance.size() != outputs) {
      throw std::invalid_argument("stratified_moments: expected every slab's estimate of one output count");
    }
  }
  std::vector<Eigen::VectorXd> means, variances;
  for (const chaos::ControlVariateEstimate& c : per_slab) {
    means.push_back(c.mean);
    variances.push_back(c.variance);
  }
  const MixtureMoments mixture = mixture_moments(masses, means, variances);
  StratifiedMoments s;
  s.mean = mixture.mean;
  s.variance = mixture.variance;
  Eigen::ArrayXd mean_se2 = Eigen::ArrayXd::Zero(outputs), variance_se2 = mean_se2;
  for (std::size_t k = 0; k < masses.size(); ++k) {
    const chaos::ControlVariateEstimate& c = per_slab[k];
    const double w = masses[k];
    const Eigen::ArrayXd offset = (c.mean - s.mean).array();
    mean_se2 += w * w * c.mean_standard_error.array().square();
    variance_se2 += w * w *
                    (c.variance_standard_error.array().square() +
                     4.0 * offset.square() * c.mean_standard_error.array().square() +
                     4.0 * offset * c.mean_variance_covariance.array());
  }
  s.mean_standard_error = mean_se2.sqrt().matrix();
  s.variance_standard_error = variance_se2.max(0.0).sqrt().matrix();
  return s;
}

}  // namespace hps::uq
