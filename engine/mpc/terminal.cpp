#include "hps/mpc/terminal.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "hps/invalid_setting.hpp"
#include "hps/mpc/linear_control.hpp"
#include "hps/mpc/steady_state.hpp"

namespace hps::mpc {

namespace {

std::string values_text(const std::vector<std::string>& names, const Eigen::VectorXd& values) {
  std::string text;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    char number[32];
    std::snprintf(number, sizeof number, "%.9g", values(i));
    text += (i > 0 ? ", " : "") + (static_cast<std::size_t>(i) < names.size() ? names[i] : "?") + " = " + number;
  }
  return text;
}

// A closed form is the model writer's claim: F(target, u_s(θ), θ) = 0 is
// checked as Newton's root is, to a tolerance relative to the size of F's
// terms at the target (|F_x|·|x*| + |F_u|·|u_s|), so that rounding passes
// and a wrong formula does not.
void check_closed_form(const Model& model, const Eigen::VectorXd& u, const Eigen::VectorXd& theta) {
  const ModelInfo& info = model.info();
  const int nx = info.nx(), nu = info.nu();
  Eigen::VectorXd f(nx);
  Eigen::MatrixXd fx(nx, nx), fu(nx, nu);
  model.linearize(info.target_state, u, theta, f, fx, fu);
  const double size = 1.0 + fx.norm() * info.target_state.norm() + fu.norm() * u.norm();
  if (u.allFinite() && f.allFinite() && f.norm() <= 1e-8 * size) return;
  char residual[64];
  std::snprintf(residual, sizeof residual, "%.3g (tolerance %.3g)", f.norm(), 1e-8 * size);
  throw InvalidSetting("model.steady_input", "the steady input u_s(θ) (" + values_text(info.input_names, u) +
                                                 ") does not hold model '" + info.name + "' at its target for " +
                                                 values_text(info.parameter_names, theta) +
                                                 ": |F(target, u_s, θ)| = " + residual);
}

}  // namespace

Eigen::VectorXd find_steady_input(const Model& model, const Eigen::VectorXd& theta) {
  if (auto closed_form = model.closed_form_steady_input(theta)) {
    check_closed_form(model, *closed_form, theta);
    return *closed_form;
  }
  const ModelInfo& info = model.info();
  const int nx = info.nx(), nu = info.nu();
  Eigen::MatrixXd fx(nx, nx);
  const double scale = 1.0 + info.target_state.cwiseAbs().maxCoeff();
  const Eigen::VectorXd u = newton_root(
      [&](const Eigen::VectorXd& z, Eigen::VectorXd& f, Eigen::MatrixXd& fu) {
        f.resize(nx);
        fu.resize(nx, nu);
        model.linearize(info.target_state, z, theta, f, fx, fu);
      },
      Eigen::VectorXd::Zero(nu), 1e-12 * scale);
  Eigen::VectorXd f(nx);
  model.dynamics(info.target_state, u, theta, f);
  if (f.allFinite() && f.norm() <= 1e-8 * scale) return u;
  throw std::invalid_argument("no steady input holds model '" + info.name +
                              "' at its target for these parameters (residual " + std::to_string(f.norm()) + ")");
}

double max_terminal_level(const Eigen::MatrixXd& p, const Eigen::MatrixXd& k, const Eigen::VectorXd& steady_input,
                          const MpcProblem& problem) {
  const Eigen::LLT<Eigen::MatrixXd> llt(p);
  double level = std::numeric_limits<double>::infinity();
  // For a halfspace cᵀx ≤ b, max of cᵀx over {½xᵀPx ≤ a} is sqrt(2a cᵀP⁻¹c).
  const auto limit = [&](const Eigen::VectorXd& c, double b) {
    if (b <= 0.0) {
      level = 0.0;
      return;
    }
    const double spread = c.dot(llt.solve(c));
    if (spread > 0.0) level = std::min(level, b * b / (2.0 * spread));
  };
  const Eigen::Index nx = p.rows();
  for (Eigen::Index i = 0; i < nx; ++i) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(nx, i);
    limit(e, problem.state_upper(i));
    limit(-e, -problem.state_lower(i));
  }
  for (Eigen::Index i = 0; i < k.rows(); ++i) {
    const Eigen::VectorXd c = k.row(i).transpose();
    limit(-c, problem.input_upper(i) - steady_input(i));  // u_s − Kx ≤ u_max
    limit(c, steady_input(i) - problem.input_lower(i));   // u_s − Kx ≥ u_min
  }
  return level;
}

TerminalIngredients design_terminal(const Model& model, const Eigen::VectorXd& theta, const MpcProblem& problem) {
  const ModelInfo& info = model.info();
  validated(problem, info);
  if (theta.size() != info.ntheta() || !theta.allFinite()) {
    throw InvalidSetting("theta", "expected " + std::to_string(info.ntheta()) + " finite parameter values");
  }
  const int nx = info.nx(), nu = info.nu();
  TerminalIngredients t;
  t.steady_input = find_steady_input(model, theta);
  for (int i = 0; i < nu; ++i) {
    if (!(t.steady_input(i) >= problem.input_lower(i) && t.steady_input(i) <= problem.input_upper(i))) {
      char bounds[96];
      std::snprintf(bounds, sizeof bounds, "%.9g outside its bounds [%.9g, %.9g]", t.steady_input(i),
                    problem.input_lower(i), problem.input_upper(i));
      throw InvalidSetting("model.steady_input", "the steady input of " + info.input_names[i] + " is " + bounds +
                                                     " (mpc.input_lower / mpc.input_upper) for " +
                                                     values_text(info.parameter_names, theta) +
                                                     ": no terminal set exists around the target");
    }
  }
  Eigen::VectorXd f(nx);
  t.a.resize(nx, nx);
  t.b.resize(nx, nu);
  model.linearize(info.target_state, t.steady_input, theta, f, t.a, t.b);
  if (!t.a.allFinite() || !t.b.allFinite()) throw std::invalid_argument("the linearization at the target is not finite");
  t.k = problem.terminal.gain == TerminalGain::Lqr
            ? lqr_gain(t.a, t.b, problem.state_weight, problem.input_weight)
            : place_poles(t.a, t.b, problem.terminal.poles);
  const Eigen::MatrixXd closed_loop = t.a - t.b * t.k;
  t.closed_loop_poles = Eigen::EigenSolver<Eigen::MatrixXd>(closed_loop, false).eigenvalues();
  const Eigen::MatrixXd q_star = problem.state_weight + t.k.transpose() * problem.input_weight * t.k;
  t.p = solve_lyapunov(closed_loop, 2.0 * q_star);
  t.max_level = max_terminal_level(t.p, t.k, t.steady_input, problem);
  t.level = problem.terminal.level_rule == TerminalLevel::Maximal ? problem.terminal.level_fraction * t.max_level
                                                                   : problem.terminal.level;
  if (!(t.level > 0.0)) {
    throw std::invalid_argument("the terminal level is zero: the steady input u_s(θ) lies on or outside the input bounds");
  }
  return t;
}

}  // namespace hps::mpc
