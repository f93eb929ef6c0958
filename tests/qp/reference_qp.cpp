#include "tests/qp/reference_qp.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hps::qp::testing {

ReferenceSolution enumerate_active_sets(const QpProblem& p, double tol) {
  const int n = p.num_variables(), me = p.num_equalities(), mi = p.num_inequalities();
  ReferenceSolution best;
  best.solution.resize(p.dimensions());
  // Bound state per variable: 0 free, 1 at lower, 2 at upper.
  std::vector<int> state(static_cast<std::size_t>(n), 0);
  auto next_state = [&]() {
    for (int i = 0; i < n; ++i) {
      int& s = state[static_cast<std::size_t>(i)];
      do {
        ++s;
      } while (s <= 2 && ((s == 1 && !std::isfinite(p.lower[i])) ||
                          (s == 2 && !std::isfinite(p.upper[i]))));
      if (s <= 2) return true;
      s = 0;
    }
    return false;
  };
  do {
    for (int mask = 0; mask < (1 << mi); ++mask) {
      std::vector<int> rows_c, fixed;
      for (int j = 0; j < mi; ++j)
        if (mask & (1 << j)) rows_c.push_back(j);
      for (int i = 0; i < n; ++i)
        if (state[static_cast<std::size_t>(i)] != 0) fixed.push_back(i);
      const int k = me + static_cast<int>(rows_c.size() + fixed.size());
      if (k > n) continue;
      Eigen::MatrixXd E(k, n);
      Eigen::VectorXd e(k);
      E.topRows(me) = p.A;
      e.head(me) = p.b;
      int r = me;
      for (const int j : rows_c) {
        E.row(r) = p.C.row(j);
        e[r++] = p.d[j];
      }
      for (const int i : fixed) {
        E.row(r).setZero();
        E(r, i) = 1.0;
        e[r++] = state[static_cast<std::size_t>(i)] == 1 ? p.lower[i] : p.upper[i];
      }
      if (k > 0 && Eigen::FullPivLU<Eigen::MatrixXd>(E).rank() < k) continue;
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
      K.topLeftCorner(n, n) = p.H;
      K.topRightCorner(n, k) = E.transpose();
      K.bottomLeftCorner(k, n) = E;
      Eigen::VectorXd rhs(n + k);
      rhs << -p.g, e;
      const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
      const Eigen::VectorXd z = sol.head(n), mult = sol.tail(k);
      // Primal feasibility of the inactive constraints, dual feasibility of the active ones.
      double margin = std::numeric_limits<double>::infinity();
      bool ok = true;
      for (int j = 0; j < mi && ok; ++j) {
        const auto it = std::find(rows_c.begin(), rows_c.end(), j);
        if (it == rows_c.end()) {
          const double slack = p.d[j] - p.C.row(j).dot(z);
          ok = slack >= -tol;
          margin = std::min(margin, slack);
        } else {
          const double lambda = mult[me + static_cast<int>(it - rows_c.begin())];
          ok = lambda >= -tol;
          margin = std::min(margin, lambda);
        }
      }
      r = me + static_cast<int>(rows_c.size());
      for (int i = 0; i < n && ok; ++i) {
        const int s = state[static_cast<std::size_t>(i)];
        if (s == 0) {
          if (std::isfinite(p.lower[i])) {
            ok = ok && z[i] - p.lower[i] >= -tol;
            margin = std::min(margin, z[i] - p.lower[i]);
          }
          if (std::isfinite(p.upper[i])) {
            ok = ok && p.upper[i] - z[i] >= -tol;
            margin = std::min(margin, p.upper[i] - z[i]);
          }
        } else {
          // Stationarity Hz + g + Eᵀμ = 0: the row e_i carries −ν_l (lower) or +ν_u (upper).
          const double nu = s == 1 ? -mult[r] : mult[r];
          ok = nu >= -tol;
          margin = std::min(margin, nu);
          // The other side must hold too.
          if (s == 1 && std::isfinite(p.upper[i])) ok = ok && p.upper[i] - z[i] >= -tol;
          if (s == 2 && std::isfinite(p.lower[i])) ok = ok && z[i] - p.lower[i] >= -tol;
          ++r;
        }
      }
      if (!ok) continue;
      ++best.kkt_points;
      if (best.found) continue;
      best.found = true;
      best.margin = margin;
      QpSolution& out = best.solution;
      out.z = z;
      out.y = mult.head(me);
      out.lambda.setZero();
      for (std::size_t q = 0; q < rows_c.size(); ++q)
        out.lambda[rows_c[q]] = mult[me + static_cast<int>(q)];
      out.bound_lower.setZero();
      out.bound_upper.setZero();
      r = me + static_cast<int>(rows_c.size());
      for (const int i : fixed) {
        if (state[static_cast<std::size_t>(i)] == 1)
          out.bound_lower[i] = -mult[r++];
        else
          out.bound_upper[i] = mult[r++];
      }
    }
  } while (next_state());
  return best;
}

QpProblem random_strictly_convex_qp(int n, int me, int mi, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  QpProblem p(QpDimensions{n, me, mi, {}});
  const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
  p.H = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(n, n);
  p.g = Eigen::VectorXd::NullaryExpr(n, [&] { return 3.0 * normal(rng); });
  const Eigen::VectorXd inside =
      Eigen::VectorXd::NullaryExpr(n, [&] { return uniform(rng) - 0.5; });
  p.A = Eigen::MatrixXd::NullaryExpr(me, n, [&] { return normal(rng); });
  p.b = p.A * inside;
  p.C = Eigen::MatrixXd::NullaryExpr(mi, n, [&] { return normal(rng); });
  p.d = p.C * inside + Eigen::VectorXd::NullaryExpr(mi, [&] { return 0.5 * uniform(rng); });
  for (int i = 0; i < n; ++i) {
    if (uniform(rng) < 0.85) p.lower[i] = -1.0 - uniform(rng);
    if (uniform(rng) < 0.85) p.upper[i] = 1.0 + uniform(rng);
  }
  return p;
}

}  // namespace hps::qp::testing
