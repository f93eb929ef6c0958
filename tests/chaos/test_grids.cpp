// Tensor and Smolyak grids: node counts against a published table and an
// independent count, and exactness for total-degree polynomials.

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <stdexcept>
#include <vector>

#include "hps/chaos/grid.hpp"
#include "hps/chaos/multi_index_set.hpp"
#include "hps/chaos/quadrature.hpp"
#include "hps/chaos/smolyak_grid.hpp"

namespace hps::chaos {
namespace {

using Node = std::vector<double>;

// E[Π_i ξ_i^{α_i}] for independent germs, each factor from a 1-D Gauss rule
// with enough points to be exact (gauss_rule itself is tested on its own).
class Moments {
 public:
  Moments(const std::vector<Germ>& germs, int max_degree) {
    for (const Germ& g : germs) {
      const QuadratureRule rule = gauss_rule(g, max_degree / 2 + 1);
      std::vector<double> m;
      for (int k = 0; k <= max_degree; ++k)
        m.push_back(rule.weights.dot(rule.nodes.array().pow(k).matrix()));
      table_.push_back(m);
    }
  }
  double operator()(const MultiIndexSet& alpha, int k) const {
    double m = 1;
    for (int i = 0; i < alpha.dim(); ++i)
      m *= table_[static_cast<std::size_t>(i)][static_cast<std::size_t>(alpha(k, i))];
    return m;
  }

 private:
  std::vector<std::vector<double>> table_;
};

// Max over all monomials of total degree ≤ degree of the integration error,
// each relative to Σ_j |w_j f(x_j)| (the size rounding works on).
double worst_monomial_error(const Grid& grid, const std::vector<Germ>& germs, int degree) {
  const MultiIndexSet alpha = MultiIndexSet::total_degree(grid.dim(), degree);
  const Moments exact(germs, degree);
  double worst = 0;
  for (int k = 0; k < alpha.size(); ++k) {
    double sum = 0, size = 0;
    for (int j = 0; j < grid.size(); ++j) {
      double f = 1;
      for (int i = 0; i < grid.dim(); ++i) f *= std::pow(grid.nodes(i, j), alpha(k, i));
      sum += grid.weights[j] * f;
      size += std::abs(grid.weights[j] * f);
    }
    worst = std::max(worst, std::abs(sum - exact(alpha, k)) / std::max(1.0, size));
  }
  return worst;
}

TEST(TensorGrid, ProductOfRulesFirstDimensionFastest) {
  const std::vector<Germ> germs{Germ::hermite(), Germ::laguerre(1)};
  const Grid grid = tensor_grid(germs, {3, 2});
  const QuadratureRule h = gauss_rule(Germ::hermite(), 3), l = gauss_rule(Germ::laguerre(1), 2);
  ASSERT_EQ(grid.dim(), 2);
  ASSERT_EQ(grid.size(), 6);
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(grid.nodes(0, j), h.nodes[j % 3]);
    EXPECT_EQ(grid.nodes(1, j), l.nodes[j / 3]);
    EXPECT_EQ(grid.weights[j], h.weights[j % 3] * l.weights[j / 3]);
  }
  EXPECT_NEAR(grid.weights.sum(), 1.0, 1e-15);
  // Exact for ξ1^a ξ2^b with a ≤ 5, b ≤ 3 (per-dimension degrees 2n - 1).
  const Moments exact(germs, 8);
  const MultiIndexSet box = MultiIndexSet::tensor({5, 3});
  for (int k = 0; k < box.size(); ++k) {
    double sum = 0;
    for (int j = 0; j < grid.size(); ++j)
      sum += grid.weights[j] * std::pow(grid.nodes(0, j), box(k, 0)) *
             std::pow(grid.nodes(1, j), box(k, 1));
    EXPECT_NEAR(sum, exact(box, k), 1e-13 * std::max(1.0, std::abs(exact(box, k))));
  }
}

// Burkardt, sparse_grid_gl (people.sc.fsu.edu/~jburkardt/cpp_src/sparse_grid_gl):
// points of Gauss–Legendre sparse grids with 1-D orders 1, 3, 7, 15, ...
// (our SmolyakGrowth::Exponential), by dimension (rows) and level (columns).
const std::vector<std::vector<int>> kBurkardtGaussLegendre{
    {1, 3, 9, 23, 53, 115, 241},          {1, 5, 21, 73, 225, 637, 1693},
    {1, 7, 37, 159, 597, 2031, 6405},     {1, 9, 57, 289, 1265, 4969, 17945},
    {1, 11, 81, 471, 2341, 10363, 41913}, {1, 13, 109, 713, 3953, 19397, 86517},
    {1, 15, 141, 1023, 6245, 33559},      {1, 17, 177, 1409, 9377, 54673},
    {1, 19, 217, 1879, 13525, 84931},     {1, 21, 261, 2441, 18881, 126925},
};

// Every node of every tensor grid Q_{ℓ_1} ⊗ … ⊗ Q_{ℓ_d} with 0-based levels
// in [low, high] for |ℓ| (plain enumeration, independent of smolyak_grid).
std::set<Node> tensor_grid_nodes(int d, int low, int high) {
  std::vector<QuadratureRule> rules;
  for (int l = 0; l <= high; ++l) rules.push_back(gauss_rule(Germ::legendre(), (2 << l) - 1));
  std::set<Node> nodes;
  const MultiIndexSet levels = MultiIndexSet::total_degree(d, high);
  for (int r = 0; r < levels.size(); ++r) {
    if (levels.total_degree_of(r) < low) continue;
    std::vector<QuadratureRule> factors;
    for (int i = 0; i < d; ++i) factors.push_back(rules[static_cast<std::size_t>(levels(r, i))]);
    const Grid g = tensor_grid(factors);
    for (int j = 0; j < g.size(); ++j)
      nodes.insert(Node(g.nodes.col(j).data(), g.nodes.col(j).data() + d));
  }
  return nodes;
}

TEST(SmolyakGrid, ExponentialGrowthMatchesPublishedCounts) {
  // Burkardt's table counts the nodes of every tensor grid in the Smolyak
  // sum Σ_{|ℓ| ≤ k} ⊗ Δ_ℓ, also those whose weights cancel to exactly 0;
  // the combination technique never generates those (the grids with |ℓ| ≤
  // k - d have coefficient 0). Where such grids add no new node — every
  // entry with d ≥ 3 and level ≤ 5 — the counts agree directly; for the
  // others the published count is our count plus exactly those nodes.
  for (int d = 1; d <= 10; ++d) {
    const auto& row = kBurkardtGaussLegendre[static_cast<std::size_t>(d - 1)];
    const int max_level = std::min<int>(static_cast<int>(row.size()) - 1, d <= 3 ? 6 : 5);
    for (int level = 0; level <= max_level; ++level) {
      const std::vector<Germ> germs(static_cast<std::size_t>(d), Germ::legendre());
      const Grid grid = smolyak_grid(germs, level, {SmolyakGrowth::Exponential});
      const int published = row[static_cast<std::size_t>(level)];
      if (d >= 3 && level <= 5) {
        EXPECT_EQ(grid.size(), published) << "d=" << d << " level=" << level;
      }
      if (d > 4 && level == 5) continue;  // (the union below is slow there; covered above)
      std::set<Node> all = tensor_grid_nodes(d, 0, level);
      EXPECT_EQ(static_cast<int>(all.size()), published) << "d=" << d << " level=" << level;
      // Our nodes are exactly the union of the grids with non-zero coefficient.
      const std::set<Node> used = tensor_grid_nodes(d, std::max(0, level - d + 1), level);
      std::set<Node> ours;
      for (int j = 0; j < grid.size(); ++j)
        ours.insert(Node(grid.nodes.col(j).data(), grid.nodes.col(j).data() + d));
      EXPECT_EQ(ours, used) << "d=" << d << " level=" << level;
    }
  }
}

// Nodes of the linear-growth Gauss sparse grid (Q_ℓ has ℓ points) over
// symmetric germs, counted combinatorially without building any grid: a
// node is a choice of non-zero coordinates S, the rule m_i each came from
// (m has m - (m mod 2) non-zero nodes; only the origin is shared, by the odd
// rules), and it exists iff the other d - |S| levels can be odd and bring
// |ℓ| into [k + 1, k + d].
long linear_growth_count(int d, int k) {
  const int high = k + d, low = k + 1;
  // f[j][s]: Σ over (m_1..m_j), Σ m = s, of Π (non-zero nodes of m_i).
  std::vector<std::vector<long>> f(static_cast<std::size_t>(d + 1),
                                   std::vector<long>(static_cast<std::size_t>(high + 1), 0));
  f[0][0] = 1;
  for (int j = 1; j <= d; ++j)
    for (int s = 0; s <= high; ++s)
      for (int m = 1; m <= s; ++m)
        f[static_cast<std::size_t>(j)][static_cast<std::size_t>(s)] +=
            f[static_cast<std::size_t>(j - 1)][static_cast<std::size_t>(s - m)] * (m - m % 2);
  long count = 0, choose = 1;  // choose = C(d, j)
  for (int j = 0; j <= d; ++j) {
    const int r = d - j;  // coordinates at the origin, each from an odd rule
    for (int s = 0; s <= high; ++s) {
      // r odd levels sum to any t ≥ r with t ≡ r (mod 2); none sum to 0.
      bool exists = false;
      const int t_max = r == 0 ? 0 : high - s;
      for (int t = std::max(r, low - s); t <= t_max; ++t) exists |= (t - r) % 2 == 0;
      if (exists) count += choose * f[static_cast<std::size_t>(j)][static_cast<std::size_t>(s)];
    }
    choose = choose * (d - j) / (j + 1);
  }
  return count;
}

TEST(SmolyakGrid, LinearGrowthMatchesIndependentCount) {
  // By hand, d = 2: level 1 is {0} × Q_2 ∪ Q_2 × {0} → 5 nodes; level 2 adds
  // Q_1⊗Q_3, Q_3⊗Q_1 and Q_2⊗Q_2 → 13.
  EXPECT_EQ(linear_growth_count(2, 0), 1);
  EXPECT_EQ(linear_growth_count(2, 1), 5);
  EXPECT_EQ(linear_growth_count(2, 2), 13);
  for (int d = 2; d <= 10; ++d) {
    for (int level = 0; level <= (d <= 5 ? 7 : 5); ++level) {
      const Grid legendre =
          smolyak_grid(std::vector<Germ>(static_cast<std::size_t>(d), Germ::legendre()), level);
      const Grid hermite =
          smolyak_grid(std::vector<Germ>(static_cast<std::size_t>(d), Germ::hermite()), level);
      EXPECT_EQ(legendre.size(), linear_growth_count(d, level)) << "d=" << d << " level=" << level;
      EXPECT_EQ(hermite.size(), legendre.size()) << "d=" << d << " level=" << level;
    }
  }
  // The values quoted in smolyak_grid.hpp.
  const std::vector<std::pair<int, std::vector<int>>> quoted{{2, {1, 5, 13, 29, 53, 89, 137}},
                                                             {3, {1, 7, 25, 69, 165, 351, 681}},
                                                             {10, {1, 21, 221, 1581, 8761, 40405}}};
  for (const auto& [d, counts] : quoted)
    for (std::size_t level = 0; level < counts.size(); ++level)
      EXPECT_EQ(linear_growth_count(d, static_cast<int>(level)), counts[level]) << d;
}

TEST(SmolyakGrid, ExactForTotalDegree2kPlus1AndNotBeyond) {
  struct Case {
    std::vector<Germ> germs;
    int max_level;
  };
  const std::vector<Case> cases{
      {{Germ::hermite(), Germ::laguerre(1)}, 6},
      {{Germ::hermite(), Germ::legendre(), Germ::laguerre(0.5), Germ::jacobi(0.5, 1.5)}, 4},
      {std::vector<Germ>(6, Germ::legendre()), 3},
      {{Germ::hermite(), Germ::legendre(), Germ::hermite(), Germ::legendre(), Germ::hermite(),
        Germ::legendre(), Germ::hermite(), Germ::legendre(), Germ::hermite(), Germ::legendre()},
       2},
  };
  for (const Case& c : cases) {
    const int d = static_cast<int>(c.germs.size());
    for (int level = 0; level <= c.max_level; ++level) {
      for (SmolyakGrowth growth : {SmolyakGrowth::Linear, SmolyakGrowth::Exponential}) {
        const Grid grid = smolyak_grid(c.germs, level, {growth});
        EXPECT_NEAR(grid.weights.sum(), 1.0, 1e-13);
        EXPECT_LT(worst_monomial_error(grid, c.germs, 2 * level + 1), 1e-13)
            << "d=" << d << " level=" << level;
      }
      // With linear growth the first germ's highest rule has level + 1
      // points, so ξ_1^{2 level + 2} is where exactness ends.
      const Grid grid = smolyak_grid(c.germs, level);
      double sum = 0;
      for (int j = 0; j < grid.size(); ++j)
        sum += grid.weights[j] * std::pow(grid.nodes(0, j), 2 * level + 2);
      const QuadratureRule exact = gauss_rule(c.germs[0], level + 2);
      const double moment = exact.weights.dot(exact.nodes.array().pow(2 * level + 2).matrix());
      EXPECT_GT(std::abs(sum - moment), 1e-6 * std::abs(moment)) << "d=" << d << " level=" << level;
    }
  }
}

TEST(SmolyakGrid, StructureAndDeterminism) {
  const std::vector<Germ> germs{Germ::hermite(), Germ::laguerre(2), Germ::legendre()};
  // Level 0: the single node at the 1-point Gauss nodes, i.e. the germs' means.
  const Grid zero = smolyak_grid(germs, 0);
  ASSERT_EQ(zero.size(), 1);
  EXPECT_NEAR(zero.nodes(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(zero.nodes(1, 0), 3.0, 1e-14);
  EXPECT_NEAR(zero.nodes(2, 0), 0.0, 1e-15);
  EXPECT_EQ(zero.weights[0], 1.0);
  // One dimension: the (level + 1)-point Gauss rule.
  const Grid one = smolyak_grid({Germ::hermite()}, 4);
  const QuadratureRule five = gauss_rule(Germ::hermite(), 5);
  EXPECT_EQ(one.nodes.row(0).transpose(), five.nodes);
  EXPECT_LT((one.weights - five.weights).cwiseAbs().maxCoeff(), 1e-16);
  // Bit-for-bit repeatable, lexicographically ordered, no node twice.
  const Grid a = smolyak_grid(germs, 4), b = smolyak_grid(germs, 4);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.weights, b.weights);
  for (int j = 1; j < a.size(); ++j) {
    const Node prev(a.nodes.col(j - 1).data(), a.nodes.col(j - 1).data() + 3);
    const Node next(a.nodes.col(j).data(), a.nodes.col(j).data() + 3);
    EXPECT_LT(prev, next);
  }
  // The level-1 grid in 2-D: origin weight -1, four axis nodes of weight 1/2.
  const Grid small = smolyak_grid({Germ::legendre(), Germ::legendre()}, 1);
  ASSERT_EQ(small.size(), 5);
  EXPECT_NEAR(small.weights.minCoeff(), -1.0, 1e-15);
  EXPECT_NEAR(small.weights.maxCoeff(), 0.5, 1e-15);
}

TEST(Grids, BadArgumentsThrow) {
  EXPECT_THROW(tensor_grid(std::vector<QuadratureRule>{}), std::invalid_argument);
  EXPECT_THROW(tensor_grid({Germ::hermite()}, {3, 3}), std::invalid_argument);
  EXPECT_THROW(tensor_grid({Germ::hermite()}, {0}), std::invalid_argument);
  EXPECT_THROW(smolyak_grid({}, 2), std::invalid_argument);
  EXPECT_THROW(smolyak_grid({Germ::hermite()}, -1), std::invalid_argument);
  EXPECT_THROW(smolyak_grid({Germ::laguerre(-2)}, 1), std::invalid_argument);
  try {
    smolyak_grid({Germ::hermite(), Germ::legendre()}, -3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("level"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hps::chaos
