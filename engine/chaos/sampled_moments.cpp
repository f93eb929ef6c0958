#include "hps/chaos/sampled_moments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <boost/random/sobol.hpp>

#include "hps/chaos/germ.hpp"

namespace hps::chaos {

HigherMoments sampled_higher_moments(const Expansion& expansion, int samples, const ParallelFor& parallel_for) {
  if (samples < 2 || samples > (1 << 24)) {
    throw std::invalid_argument("sampled_higher_moments: samples must be in [2, 2^24]");
  }
  const PolynomialBasis& basis = expansion.basis();
  const int dim = basis.dim();
  const Eigen::VectorXd mean = expansion.mean();
  constexpr int kChunk = 1024;
  const int chunks = (samples + kChunk - 1) / kChunk;
  // Per chunk: the sums of (y − μ)², (y − μ)³, (y − μ)⁴, one column each.
  std::vector<Eigen::ArrayXXd> sums(static_cast<std::size_t>(chunks));
  const auto chunk = [&](int c) {
    const int first = c * kChunk, count = std::min(kChunk, samples - first);
    boost::random::sobol sequence(static_cast<unsigned>(dim));
    sequence.discard(static_cast<std::uintmax_t>(first) * static_cast<std::uintmax_t>(dim));
    Eigen::MatrixXd xi(dim, count);
    for (int s = 0; s < count; ++s) {
      for (int i = 0; i < dim; ++i) {
        // Boost's sequence starts after the origin, at the centre; the top
        // 53 bits, offset by half a step, are never 0 or 1.
        const double u = (static_cast<double>(static_cast<std::uint64_t>(sequence()) >> 11) + 0.5) * 0x1p-53;
        xi(i, s) = germ_from_unit(basis.germs()[static_cast<std::size_t>(i)], u);
      }
    }
    const Eigen::ArrayXXd d = (expansion.evaluate_batch(xi).colwise() - mean).array();
    const Eigen::ArrayXXd d2 = d.square();
    Eigen::ArrayXXd& sum = sums[static_cast<std::size_t>(c)];
    sum.resize(expansion.outputs(), 3);
    sum.col(0) = d2.rowwise().sum();
    sum.col(1) = (d2 * d).rowwise().sum();
    sum.col(2) = d2.square().rowwise().sum();
  };
  if (parallel_for) {
    parallel_for(chunks, chunk);
  } else {
    for (int c = 0; c < chunks; ++c) chunk(c);
  }
  Eigen::ArrayXd m2 = Eigen::ArrayXd::Zero(expansion.outputs()), m3 = m2, m4 = m2;
  for (const Eigen::ArrayXXd& sum : sums) {
    m2 += sum.col(0);
    m3 += sum.col(1);
    m4 += sum.col(2);
  }
  m2 /= samples;
  m3 /= samples;
  m4 /= samples;
  HigherMoments out;
  out.skewness = (m3 / m2.pow(1.5)).matrix();
  out.kurtosis = (m4 / m2.square()).matrix();
  const auto zero = expansion.zero_variance();
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (int q = 0; q < expansion.outputs(); ++q) {
    if (zero[q]) out.skewness(q) = out.kurtosis(q) = nan;
  }
  out.quadrature_nodes = samples;
  out.sparse = false;
  return out;
}

}  // namespace hps::chaos
