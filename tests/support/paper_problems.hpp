#pragma once

// The two benchmark MPC problems of docs/scenarios.md, built in code so the MPC
// tests do not depend on the scenario-file reader (whose own tests check that
// models/*.toml give the same problems). The models come from the built-in
// registry, compiled once, rather than each test instantiating the AutoDiff
// templates again.

#include <memory>

#include "hps/mpc/model.hpp"
#include "hps/mpc/mpc_problem.hpp"
#include "hps/models/cstr.hpp"
#include "hps/models/registry.hpp"
#include "hps/models/van_der_pol.hpp"

namespace hps::testing {

inline std::shared_ptr<const mpc::Model> cstr_model() { return models::builtin_models().make("cstr"); }
inline std::shared_ptr<const mpc::Model> vdp_model() { return models::builtin_models().make("van_der_pol"); }

inline mpc::MpcProblem cstr_problem() {
  auto p = mpc::MpcProblem::with_model_defaults(models::Cstr{}.info());
  p.nodes = 10;
  p.horizon = 0.25;
  p.sample_time = 0.025;
  p.final_time = 3.0;
  p.state_weight = Eigen::Vector2d(1.0, 1.0).asDiagonal();
  p.input_weight = Eigen::Vector2d(0.1, 0.1).asDiagonal();
  p.initial_state = Eigen::Vector2d(0.27, 5.0);
  p.state_scale = Eigen::Vector2d(0.3, 10.0);
  p.input_scale = Eigen::Vector2d(1.0, 92.0);
  p.terminal.poles = Eigen::Vector2d(-15.0, -5.0);
  p.terminal.level = 10.0;
  return p;
}

inline mpc::MpcProblem vdp_problem() {
  auto p = mpc::MpcProblem::with_model_defaults(models::VanDerPol{}.info());
  p.nodes = 4;
  p.horizon = 0.6;
  p.sample_time = 0.1;
  p.final_time = 11.0;
  p.state_weight = Eigen::Vector2d(1000.0, 1000.0).asDiagonal();
  p.input_weight = Eigen::MatrixXd::Constant(1, 1, 1e-4);
  p.initial_state = Eigen::Vector2d(3.0, 3.0);
  p.state_scale = Eigen::Vector2d(3.0, 3.0);
  p.input_scale = Eigen::VectorXd::Constant(1, 100.0);
  p.terminal.poles = Eigen::Vector2d(-2.0, -1.0);
  p.terminal.level = 10.0;
  return p;
}

}  // namespace hps::testing
