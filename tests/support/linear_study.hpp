#pragma once

// A study whose moments are known exactly: the shifted linear plant
// (tests/support/test_models.hpp), where x(t) does not depend on θ and u(t)
// is affine in θ, with one normal offset.

#include <Eigen/Dense>

#include "hps/mpc/autodiff_model.hpp"
#include "hps/uq/study/scenario.hpp"
#include "tests/support/test_models.hpp"

namespace hps::testing {

inline uq::Scenario shifted_linear_study() {
  uq::Scenario s;
  s.model = mpc::make_model(ShiftedLinear{});
  s.problem = mpc::MpcProblem::with_model_defaults(s.model->info());
  s.problem.nodes = 6;
  s.problem.horizon = 1.0;
  s.problem.sample_time = 0.1;
  s.problem.final_time = 1.0;
  s.problem.state_weight = Eigen::Matrix2d::Identity();
  s.problem.input_weight = Eigen::Matrix2d::Identity();
  s.problem.initial_state = Eigen::Vector2d(1.0, 0.0);
  s.problem.terminal.poles = Eigen::Vector2d(-1.0, -2.0);
  s.problem.terminal.level = 10.0;
  s.mpc.relative_cost_tolerance = 1e-14;
  s.nominal_theta = Eigen::VectorXd::Constant(1, 0.3);
  s.uncertain.push_back({"offset", 0, chaos::Distribution::normal(0.3, 0.1)});
  return s;
}

}  // namespace hps::testing
