#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hps/chaos/distribution.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/mpc/model.hpp"
#include "hps/mpc/mpc_options.hpp"
#include "hps/mpc/mpc_problem.hpp"
#include "hps/uq/study/event.hpp"
#include "hps/uq/study/run_options.hpp"

namespace hps::uq {

// One uncertain entry of θ.
struct UncertainParameter {
  std::string name;
  int index = 0;  // position in the model's parameter vector
  chaos::Distribution distribution;
};

// Everything a study needs: the model, the MPC problem and solver options,
// which parameters are uncertain and how, and the study's default settings.
struct Scenario {
  std::string source;  // where it was read from (for messages and the echo)
  std::shared_ptr<const mpc::Model> model;
  mpc::MpcProblem problem;
  mpc::MpcOptions mpc;
  // θ with the fixed parameters at their values and the uncertain ones at
  // their means: what `hps simulate` runs by default.
  Eigen::VectorXd nominal_theta;
  std::vector<UncertainParameter> uncertain;
  RunOptions study;
  // The [[events]] whose probabilities `hps risk` estimates.
  std::vector<Event> events;
  // Things the reader accepted but the user should know (e.g. a non-smooth
  // function in an equation model); the library prints nothing, the program
  // shows them.
  std::vector<std::string> warnings;

  int dimension() const { return static_cast<int>(uncertain.size()); }
  // The germs of the uncertain parameters, in their order.
  std::vector<chaos::Germ> germs() const;
  // θ for a point of the germs (one coordinate per uncertain parameter).
  Eigen::VectorXd theta_from_germ(const Eigen::Ref<const Eigen::VectorXd>& xi) const;
  // θ for a point of the unit cube (quantiles; Monte Carlo and LHS).
  Eigen::VectorXd theta_from_unit(const Eigen::Ref<const Eigen::VectorXd>& u) const;
  // Names of the reported quantities: states then inputs, then, with
  // mpc.plant_watch, the watched state's extremum between instants (a row of
  // SampleResult::values; event_between_instants.hpp).
  std::vector<std::string> quantity_names() const;

  // Every problem, keyed as in the scenario file (e.g. "mpc.Q",
  // "solver.sqp.max_iterations", "parameters.k0"): the model is missing, θ
  // or an uncertain parameter does not fit the model, or the MPC problem or
  // the solver options are invalid. The study settings are checked by
  // validate(RunOptions, dimension) (validate_run_options.hpp).
  std::vector<SettingProblem> validate() const;
};

}  // namespace hps::uq
