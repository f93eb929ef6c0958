// Multi-index sets: sizes against closed forms and hand counts, order, and
// membership.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "hps/chaos/multi_index_set.hpp"

namespace hps::chaos {
namespace {

std::vector<std::vector<int>> rows(const MultiIndexSet& s) {
  std::vector<std::vector<int>> out;
  for (int k = 0; k < s.size(); ++k) {
    std::vector<int> alpha;
    for (int i = 0; i < s.dim(); ++i) alpha.push_back(s(k, i));
    out.push_back(alpha);
  }
  return out;
}

double binomial(int n, int k) {
  return std::round(
      std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0)));
}

void expect_graded_and_unique(const MultiIndexSet& s) {
  const auto r = rows(s);
  EXPECT_EQ(std::set<std::vector<int>>(r.begin(), r.end()).size(), r.size());
  for (int i = 0; i < s.dim(); ++i) EXPECT_EQ(s(0, i), 0);
  for (int k = 1; k < s.size(); ++k) EXPECT_LE(s.total_degree_of(k - 1), s.total_degree_of(k));
}

TEST(MultiIndexSet, TotalDegreeSizeIsBinomial) {
  // L = (n + m)! / (n! m!) for dimension n and order m.
  for (int n = 1; n <= 10; ++n) {
    for (int m = 0; m <= 6; ++m) {
      const MultiIndexSet s = MultiIndexSet::total_degree(n, m);
      EXPECT_EQ(s.size(), binomial(n + m, n)) << "n=" << n << " m=" << m;
      EXPECT_EQ(s.dim(), n);
      EXPECT_EQ(s.max_total_degree(), m);
      expect_graded_and_unique(s);
      for (int k = 0; k < s.size(); ++k) EXPECT_LE(s.total_degree_of(k), m);
    }
  }
  // The CSTR scenario's expansion: 2 inputs, total degree 5 → 21 terms.
  EXPECT_EQ(MultiIndexSet::total_degree(2, 5).size(), 21);
  EXPECT_EQ(MultiIndexSet::total_degree(10, 5).size(), 3003);
}

TEST(MultiIndexSet, GradedReverseLexicographicOrder) {
  const std::vector<std::vector<int>> expected{{0, 0}, {1, 0}, {0, 1}, {2, 0}, {1, 1}, {0, 2}};
  EXPECT_EQ(rows(MultiIndexSet::total_degree(2, 2)), expected);
  const std::vector<std::vector<int>> three{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_EQ(rows(MultiIndexSet::total_degree(3, 1)), three);
}

TEST(MultiIndexSet, TensorSetIsTheFullBox) {
  const MultiIndexSet s = MultiIndexSet::tensor({2, 1});
  const std::vector<std::vector<int>> expected{{0, 0}, {1, 0}, {0, 1}, {2, 0}, {1, 1}, {2, 1}};
  EXPECT_EQ(rows(s), expected);
  EXPECT_EQ(s.max_degree(0), 2);
  EXPECT_EQ(s.max_degree(1), 1);
  const MultiIndexSet big = MultiIndexSet::tensor({5, 5});  // the CSTR's 6 × 6 basis
  EXPECT_EQ(big.size(), 36);
  expect_graded_and_unique(big);
  EXPECT_EQ(MultiIndexSet::tensor({3, 0, 2, 1}).size(), 4 * 1 * 3 * 2);
}

TEST(MultiIndexSet, HyperbolicSetsMatchHandCounts) {
  // d = 2, p = 4, q = 1/2: √α1 + √α2 ≤ 2 → the axes (1 + 4 + 4) and (1, 1),
  // which lies exactly on the boundary.
  const MultiIndexSet a = MultiIndexSet::hyperbolic(2, 4, 0.5);
  EXPECT_EQ(a.size(), 10);
  const auto r = rows(a);
  EXPECT_NE(std::find(r.begin(), r.end(), std::vector<int>{1, 1}), r.end());
  // d = 2, p = 3, q = 1/2: √3 < 2, so no mixed term: 1 + 3 + 3.
  EXPECT_EQ(MultiIndexSet::hyperbolic(2, 3, 0.5).size(), 7);
  // d = 2, p = 6, q = 1/2: √6 ≈ 2.449 admits (1,1), (1,2), (2,1) but not
  // (1,3) (2.732) or (2,2) (2.828): 13 + 3.
  EXPECT_EQ(MultiIndexSet::hyperbolic(2, 6, 0.5).size(), 16);
  // d = 3, p = 4, q = 1/2: axes 1 + 3·4, pairs (1,1) three times, (1,1,1) out.
  EXPECT_EQ(MultiIndexSet::hyperbolic(3, 4, 0.5).size(), 16);
  // q = 1 is the total-degree set.
  EXPECT_EQ(rows(MultiIndexSet::hyperbolic(3, 4, 1.0)), rows(MultiIndexSet::total_degree(3, 4)));
  expect_graded_and_unique(MultiIndexSet::hyperbolic(4, 6, 0.4));
}

TEST(MultiIndexSet, BadArgumentsThrow) {
  auto names = [](auto&& f, const std::string& what) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(what) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(names([] { MultiIndexSet::total_degree(0, 2); }, "dim"));
  EXPECT_TRUE(names([] { MultiIndexSet::total_degree(2, -1); }, "degree"));
  EXPECT_TRUE(names([] { MultiIndexSet::tensor({}); }, "max_degree_per_dim"));
  EXPECT_TRUE(names([] { MultiIndexSet::tensor({2, -1}); }, "max_degree_per_dim"));
  EXPECT_TRUE(names([] { MultiIndexSet::hyperbolic(2, 3, 0.0); }, "q"));
  EXPECT_TRUE(names([] { MultiIndexSet::hyperbolic(2, 3, 1.5); }, "q"));
  EXPECT_TRUE(names([] { MultiIndexSet::total_degree(2, 2).max_degree(2); }, "i"));
}

}  // namespace
}  // namespace hps::chaos
