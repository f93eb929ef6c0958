#include "hps/mpc/sqp/sqp_kkt.hpp"

#include <algorithm>
#include <cmath>

namespace hps::mpc {

NlpPoint::NlpPoint(const LglTranscription& nlp)
    : z(Eigen::VectorXd::Zero(nlp.variable_count())),
      gradient(Eigen::VectorXd::Zero(nlp.variable_count())),
      defects(Eigen::VectorXd::Zero(nlp.defect_count())),
      // The constant part once: evaluate() rewrites only the model's blocks.
      jacobian(nlp.constant_defect_jacobian()),
      terminal_gradient(Eigen::VectorXd::Zero(nlp.variable_count())) {}

void NlpPoint::evaluate(LglTranscription& nlp, const Eigen::Ref<const Eigen::VectorXd>& at) {
  z = at;
  cost = nlp.cost(z, &gradient);
  jacobian_finite = nlp.update_defects(z, defects, jacobian);
  terminal = nlp.terminal_constraint(z, &terminal_gradient);
}

bool NlpPoint::all_finite() const {
  // A sum is finite only if every term is (an inf or NaN term makes it inf
  // or NaN; finite terms near 1e308 could overflow, which is no loss here):
  // one vectorized pass instead of Eigen's allFinite.
  return std::isfinite(cost) && std::isfinite(terminal) && std::isfinite(gradient.sum()) &&
         std::isfinite(defects.sum()) && jacobian_finite && std::isfinite(terminal_gradient.sum());
}

double NlpPoint::l1_violation() const { return defects.lpNorm<1>() + std::max(terminal, 0.0); }

KktResiduals kkt_residuals(const NlpPoint& point, const NlpMultipliers& m, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, Eigen::VectorXd& work) {
  KktResiduals r;
  work = point.gradient - m.bound_lower + m.bound_upper + m.terminal * point.terminal_gradient;
  work.noalias() += point.jacobian.transpose() * m.defects;
  r.stationarity = work.lpNorm<Eigen::Infinity>() / std::max(1.0, point.gradient.lpNorm<Eigen::Infinity>());

  const double bound_violation = std::max({0.0, (lower - point.z).maxCoeff(), (point.z - upper).maxCoeff()});
  r.feasibility = std::max({point.defects.lpNorm<Eigen::Infinity>(), std::max(point.terminal, 0.0), bound_violation});

  double c = std::abs(m.terminal * point.terminal);
  c = std::max(c, -std::min(m.terminal, 0.0));
  for (int i = 0; i < point.z.size(); ++i) {
    c = std::max(c, std::abs(m.bound_lower(i) * (point.z(i) - lower(i))));
    c = std::max(c, std::abs(m.bound_upper(i) * (upper(i) - point.z(i))));
    c = std::max({c, -m.bound_lower(i), -m.bound_upper(i)});
  }
  r.complementarity = c;
  return r;
}

}  // namespace hps::mpc
