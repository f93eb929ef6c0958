#pragma once

// Comparisons of an equation model (a scenario's [model] table) with its
// compiled twin (a models/*.hpp struct): the same model description, the
// same values and derivatives at a point, the same closed loops.

#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Dense>

#include "hps/mpc/closed_loop.hpp"
#include "hps/mpc/model.hpp"

namespace hps::testing {

// The bound for a difference between an equation model and its compiled
// twin. The interpreter performs the C++'s floating-point operations in the
// same order, in the same scalar types, so they agree bit for bit where the
// compiler does not fuse a multiply and an add (x86-64's baseline has no
// fused multiply-add); where it may (__FP_FAST_FMA), only to `rounding`.
inline double same_bits_or(double rounding) {
#ifdef __FP_FAST_FMA
  return rounding;
#else
  (void)rounding;
  return 0.0;
#endif
}

// max |a − b| relative to max |b|.
inline double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

inline void expect_same_model_info(const mpc::ModelInfo& e, const mpc::ModelInfo& c) {
  EXPECT_EQ(e.state_names, c.state_names);
  EXPECT_EQ(e.state_units, c.state_units);
  EXPECT_EQ(e.input_names, c.input_names);
  EXPECT_EQ(e.input_units, c.input_units);
  EXPECT_EQ(e.parameter_names, c.parameter_names);
  EXPECT_EQ(e.parameter_units, c.parameter_units);
  EXPECT_EQ(e.nominal_parameters, c.nominal_parameters);
  EXPECT_EQ(e.target_state, c.target_state);
  EXPECT_EQ(e.state_lower, c.state_lower);
  EXPECT_EQ(e.state_upper, c.state_upper);
  EXPECT_EQ(e.input_lower, c.input_lower);
  EXPECT_EQ(e.input_upper, c.input_upper);
}

// The relative differences of F, of its Jacobians and of the weighted
// Hessian between two models at one point.
struct DerivativeGaps {
  double values = 0.0, jacobians = 0.0, hessian = 0.0;

  void include(const DerivativeGaps& other) {
    values = std::max(values, other.values);
    jacobians = std::max(jacobians, other.jacobians);
    hessian = std::max(hessian, other.hessian);
  }
};

inline DerivativeGaps derivative_gaps(const mpc::Model& e, const mpc::Model& c, const Eigen::VectorXd& x,
                                      const Eigen::VectorXd& u, const Eigen::VectorXd& theta,
                                      const Eigen::VectorXd& mu) {
  const int nx = c.nx(), nu = c.nu();
  Eigen::VectorXd fe(nx), fc(nx), ge(nx), gc(nx);
  Eigen::MatrixXd ae(nx, nx), ac(nx, nx), be(nx, nu), bc(nx, nu), he(nx + nu, nx + nu), hc(nx + nu, nx + nu);
  e.dynamics(x, u, theta, fe);
  c.dynamics(x, u, theta, fc);
  e.linearize(x, u, theta, ge, ae, be);
  c.linearize(x, u, theta, gc, ac, bc);
  e.weighted_hessian(x, u, theta, mu, he);
  c.weighted_hessian(x, u, theta, mu, hc);
  return {std::max(relative(fe, fc), relative(ge, gc)), std::max(relative(ae, ac), relative(be, bc)),
          relative(he, hc)};
}

// The largest difference over all instants of states and inputs, as a
// fraction of each quantity's range over time in `reference`.
inline double trajectory_gap(const mpc::ClosedLoopResult& a, const mpc::ClosedLoopResult& reference) {
  double worst = 0.0;
  const auto compare = [&](const Eigen::MatrixXd& x, const Eigen::MatrixXd& r) {
    for (Eigen::Index q = 0; q < r.rows(); ++q) {
      const double range = r.row(q).maxCoeff() - r.row(q).minCoeff();
      worst = std::max(worst, (x.row(q) - r.row(q)).cwiseAbs().maxCoeff() / range);
    }
  };
  compare(a.states, reference.states);
  compare(a.inputs, reference.inputs);
  return worst;
}

}  // namespace hps::testing
