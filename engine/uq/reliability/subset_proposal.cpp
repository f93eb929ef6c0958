#include "hps/uq/reliability/subset_proposal.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hps/uq/reliability/standard_normal_space.hpp"
#include "hps/uq/study/sample_plan.hpp"

namespace hps::uq::reliability {

const char* subset_proposal_name(SubsetProposal proposal) {
  return proposal == SubsetProposal::ComponentwiseMetropolis ? "metropolis" : "adaptive-conditional";
}

SubsetProposal parse_subset_proposal(const std::string& name) {
  if (name == "metropolis") return SubsetProposal::ComponentwiseMetropolis;
  if (name == "adaptive-conditional") return SubsetProposal::AdaptiveConditional;
  throw std::invalid_argument("expected metropolis or adaptive-conditional, got \"" + name + "\"");
}

void ConditionalSampler::start_level(const Eigen::MatrixXd& seeds) {
  const Eigen::Index d = seeds.rows(), n = seeds.cols();
  seed_spread_ = Eigen::VectorXd::Ones(d);
  if (n > 1) {
    const Eigen::VectorXd mean = seeds.rowwise().mean();
    for (Eigen::Index k = 0; k < d; ++k) {
      const double s2 = (seeds.row(k).array() - mean(k)).square().sum() / static_cast<double>(n - 1);
      seed_spread_(k) = std::sqrt(s2);
    }
  }
  set_sigma();
}

void ConditionalSampler::set_sigma() {
  sigma_ = (scale_ * seed_spread_.array()).min(1.0).matrix();
  rho_ = (1.0 - sigma_.array().square()).max(0.0).sqrt().matrix();
}

Eigen::VectorXd ConditionalSampler::propose(const Eigen::Ref<const Eigen::VectorXd>& z, std::mt19937_64& rng) const {
  Eigen::VectorXd candidate(z.size());
  for (Eigen::Index k = 0; k < z.size(); ++k) candidate(k) = rho_(k) * z(k) + sigma_(k) * standard_normal_draw(rng);
  return candidate;
}

void ConditionalSampler::adapt(std::int64_t accepted, std::int64_t proposed) {
  if (proposed <= 0) return;
  ++updates_;
  const double share = static_cast<double>(accepted) / static_cast<double>(proposed);
  scale_ = std::exp(std::log(scale_) + (share - kTargetAcceptance) / std::sqrt(static_cast<double>(updates_)));
  set_sigma();
}

Eigen::VectorXd componentwise_metropolis(const Eigen::Ref<const Eigen::VectorXd>& z, double spread,
                                         std::mt19937_64& rng, bool* moved) {
  Eigen::VectorXd candidate = z;
  *moved = false;
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    const double from = z(k);
    const double to = from + spread * standard_normal_draw(rng);
    const double ratio = std::exp(-0.5 * (to * to - from * from));
    if (to_unit_interval(rng()) < ratio) {
      candidate(k) = to;
      *moved = true;
    }
  }
  return candidate;
}

}  // namespace hps::uq::reliability
