#include "hps/chaos/sampled_moments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

#include <boost/random/sobol.hpp>

#include "hps/chaos/basis_samples.hpp"
#include "hps/chaos/germ.hpp"

namespace hps::chaos {
namespace {

// The outputs that use the same terms (the rows where their coefficient is
// not zero), with those terms' coefficients: a sparse expansion's
// quantities each use a few terms of the union basis, so the product runs
// over those only. An output's values depend on its own terms alone, never
// on which outputs share the pass.
struct TermGroup {
  std::vector<int> terms, outputs;
  Eigen::MatrixXd coefficients;  // terms × outputs
};

std::vector<TermGroup> group_by_terms(const Eigen::MatrixXd& c) {
  std::map<std::vector<int>, std::size_t> index;
  std::vector<TermGroup> groups;
  for (Eigen::Index o = 0; o < c.cols(); ++o) {
    std::vector<int> terms;
    for (Eigen::Index k = 0; k < c.rows(); ++k) {
      if (c(k, o) != 0.0) terms.push_back(static_cast<int>(k));
    }
    if (terms.empty()) terms.push_back(0);  // an output that is zero everywhere
    const auto [it, added] = index.try_emplace(terms, groups.size());
    if (added) groups.push_back({std::move(terms), {}, {}});
    groups[it->second].outputs.push_back(static_cast<int>(o));
  }
  for (TermGroup& g : groups) {
    g.coefficients.resize(static_cast<Eigen::Index>(g.terms.size()), static_cast<Eigen::Index>(g.outputs.size()));
    for (std::size_t j = 0; j < g.outputs.size(); ++j) {
      for (std::size_t t = 0; t < g.terms.size(); ++t)
        g.coefficients(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(j)) = c(g.terms[t], g.outputs[j]);
    }
  }
  return groups;
}

}  // namespace

HigherMoments sampled_higher_moments(const Expansion& expansion, int samples, const ParallelFor& parallel_for) {
  if (samples < 2 || samples > (1 << 24)) {
    throw std::invalid_argument("sampled_higher_moments: samples must be in [2, 2^24]");
  }
  const PolynomialBasis& basis = expansion.basis();
  const int dim = basis.dim();
  const Eigen::VectorXd mean = expansion.mean();
  constexpr int kChunk = 1024;
  const int chunks = (samples + kChunk - 1) / kChunk;
  const std::vector<TermGroup> groups = group_by_terms(expansion.coefficients());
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
    BasisSamples table(basis, count);
    table.set_samples(0, xi);
    BasisSamples::Workspace workspace;
    Eigen::MatrixXd values;
    Eigen::ArrayXXd& sum = sums[static_cast<std::size_t>(c)];
    sum.resize(expansion.outputs(), 3);
    for (const TermGroup& g : groups) {
      values.resize(count, static_cast<Eigen::Index>(g.outputs.size()));
      table.evaluate_terms(0, g.terms, g.coefficients, values, workspace);
      for (std::size_t j = 0; j < g.outputs.size(); ++j) {
        const int o = g.outputs[j];
        double s2 = 0.0, s3 = 0.0, s4 = 0.0;  // in sample order
        for (int s = 0; s < count; ++s) {
          const double d = values(s, static_cast<Eigen::Index>(j)) - mean(o);
          const double d2 = d * d;
          s2 += d2;
          s3 += d2 * d;
          s4 += d2 * d2;
        }
        sum(o, 0) = s2;
        sum(o, 1) = s3;
        sum(o, 2) = s4;
      }
    }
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
