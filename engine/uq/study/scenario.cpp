#include "hps/uq/study/scenario.hpp"

#include <set>

namespace hps::uq {

std::vector<SettingProblem> Scenario::validate() const {
  if (!model) return {{"model", "expected a model, got none"}};
  std::vector<SettingProblem> problems;
  const mpc::ModelInfo& info = model->info();
  if (nominal_theta.size() != info.ntheta() || !nominal_theta.allFinite()) {
    problems.push_back({"parameters", "expected " + std::to_string(info.ntheta()) +
                                          " finite nominal parameter values (one per model parameter)"});
  }
  std::set<int> seen;
  for (const UncertainParameter& u : uncertain) {
    if (u.index < 0 || u.index >= info.ntheta()) {
      problems.push_back({"parameters." + u.name, "expected a parameter of model '" + info.name + "'"});
    } else if (!seen.insert(u.index).second) {
      problems.push_back({"parameters." + u.name, "expected each parameter once"});
    }
  }
  for (SettingProblem& p : problem.validate(info)) problems.push_back(std::move(p));
  for (SettingProblem& p : mpc::validate(mpc)) problems.push_back(std::move(p));
  return problems;
}

std::vector<chaos::Germ> Scenario::germs() const {
  std::vector<chaos::Germ> out;
  for (const auto& u : uncertain) out.push_back(u.distribution.germ());
  return out;
}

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
  const mpc::PlantWatch& watch = mpc.plant_watch;
  if (watch.active() && watch.state < static_cast<int>(model->info().state_names.size())) {
    names.push_back(model->info().state_names[watch.state] + (watch.maximum ? " max" : " min") + " between instants");
  }
  return names;
}

}  // namespace hps::uq
