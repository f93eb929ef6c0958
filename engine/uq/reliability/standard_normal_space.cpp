#include "hps/uq/reliability/standard_normal_space.hpp"

#include <cmath>
#include <numbers>

#include <boost/math/distributions/normal.hpp>

#include "hps/uq/study/sample_plan.hpp"

namespace hps::uq::reliability {

double germ_from_standard_normal(const chaos::Germ& germ, double z) {
  if (germ.family == chaos::GermFamily::Hermite) return z;
  return chaos::germ_from_unit(germ, boost::math::cdf(boost::math::normal_distribution<double>(), z));
}

Eigen::VectorXd germs_from_standard_normal(const std::vector<chaos::Germ>& germs,
                                           const Eigen::Ref<const Eigen::VectorXd>& z) {
  Eigen::VectorXd xi(z.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) xi(i) = germ_from_standard_normal(germs[static_cast<std::size_t>(i)], z(i));
  return xi;
}

double log_standard_normal_density(const Eigen::Ref<const Eigen::VectorXd>& z) {
  return -0.5 * z.squaredNorm() - 0.5 * static_cast<double>(z.size()) * std::log(2.0 * std::numbers::pi);
}

}  // namespace hps::uq::reliability

namespace hps::uq::reliability {

std::mt19937_64 stream_generator(std::uint64_t seed, StreamFamily family, std::uint64_t level, std::uint64_t index) {
  const std::uint64_t stream = (static_cast<std::uint64_t>(family) << 56) ^ (level << 40) ^ index;
  return seeded_generator(splitmix64(seed) ^ 0x7A5C1E3D9B2F4861ULL, stream);
}

double standard_normal_draw(std::mt19937_64& rng) {
  return boost::math::quantile(boost::math::normal_distribution<double>(), to_unit_interval(rng()));
}

Eigen::VectorXd standard_normal_point(std::mt19937_64& rng, int dimension) {
  Eigen::VectorXd z(dimension);
  for (int i = 0; i < dimension; ++i) z(i) = standard_normal_draw(rng);
  return z;
}

}  // namespace hps::uq::reliability
