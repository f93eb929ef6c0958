#include "hps/qp/qp_kkt_residuals.hpp"

#include <algorithm>
#include <cmath>

namespace hps::qp {

double QpKktResiduals::max() const {
  return std::max({stationarity, equality, inequality, bounds, dual_feasibility, complementarity});
}

QpKktResiduals kkt_residuals(const QpProblem& problem, const QpSolution& solution,
                             double infinity) {
  QpKktResiduals r;
  const Eigen::VectorXd& z = solution.z;
  Eigen::VectorXd grad = problem.H * z + problem.g - solution.bound_lower + solution.bound_upper;
  if (problem.num_equalities() > 0) grad += problem.A.transpose() * solution.y;
  if (problem.num_inequalities() > 0) grad += problem.C.transpose() * solution.lambda;
  r.stationarity = grad.lpNorm<Eigen::Infinity>();
  r.objective = problem.objective(z);
  if (problem.num_equalities() > 0)
    r.equality = (problem.A * z - problem.b).lpNorm<Eigen::Infinity>();
  for (int j = 0; j < problem.num_inequalities(); ++j) {
    const double slack = problem.d[j] - problem.C.row(j).dot(z);
    r.inequality = std::max(r.inequality, -slack);
    r.dual_feasibility = std::max(r.dual_feasibility, -solution.lambda[j]);
    r.complementarity = std::max(r.complementarity, std::abs(solution.lambda[j] * slack));
  }
  for (int i = 0; i < problem.num_variables(); ++i) {
    const double nl = solution.bound_lower[i], nu = solution.bound_upper[i];
    if (problem.lower[i] > -infinity) {
      const double slack = z[i] - problem.lower[i];
      r.bounds = std::max(r.bounds, -slack);
      r.dual_feasibility = std::max(r.dual_feasibility, -nl);
      r.complementarity = std::max(r.complementarity, std::abs(nl * slack));
    } else {
      r.dual_feasibility = std::max(r.dual_feasibility, std::abs(nl));
    }
    if (problem.upper[i] < infinity) {
      const double slack = problem.upper[i] - z[i];
      r.bounds = std::max(r.bounds, -slack);
      r.dual_feasibility = std::max(r.dual_feasibility, -nu);
      r.complementarity = std::max(r.complementarity, std::abs(nu * slack));
    } else {
      r.dual_feasibility = std::max(r.dual_feasibility, std::abs(nu));
    }
  }
  return r;
}

}  // namespace hps::qp
