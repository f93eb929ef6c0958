#include "engine/uq/scenario.hpp"

namespace hps::uq {

Eigen::VectorXd Scenario::theta_from_germ(const Eigen::Ref<const Eigen::VectorXd>& xi) const {
  Eigen::VectorXd theta = nominal_theta;
  for (int i = 0; i < dimension(); ++i) theta(uncertain[i].index) = uncertain[i].distribution.from_germ(xi(i));
  return theta;
}

Eigen::VectorXd Scenario::theta_from_unit(const Eigen::Ref<const Eigen::VectorXd>& u) const {
  Eigen::VectorXd theta = nominal_theta;
  for (int i = 0; i < dimension(); ++i) theta(uncertain[i].index) = uncertain[i].distribution.from_unit(u(i));
  return theta;
}

std::vector<std::string> Scenario::quantity_names() const {
  std::vector<std::string> names = model->info().state_names;
  const auto& inputs = model->info().input_names;
  names.insert(names.end(), inputs.begin(), inputs.end());
  return names;
}

}  // namespace hps::uq
