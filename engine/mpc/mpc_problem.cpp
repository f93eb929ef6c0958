#include "hps/mpc/mpc_problem.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "hps/mpc/invalid_setting.hpp"

namespace hps::mpc {
namespace {

void require_size(const Eigen::VectorXd& v, int size, const std::string& key, const std::string& what) {
  if (v.size() != size) {
    throw InvalidSetting(key, "expected " + std::to_string(size) + " values (one per " + what + "), got " +
                                  std::to_string(v.size()));
  }
  if (!v.allFinite()) throw InvalidSetting(key, "expected finite numbers");
}

void require_positive_definite(const Eigen::MatrixXd& m, int size, const std::string& key) {
  if (m.rows() != size || m.cols() != size) {
    throw InvalidSetting(key, "expected a " + std::to_string(size) + "x" + std::to_string(size) +
                                  " matrix (or " + std::to_string(size) + " diagonal entries)");
  }
  if (!m.allFinite() || (m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + m.cwiseAbs().maxCoeff())) {
    throw InvalidSetting(key, "expected a finite symmetric matrix");
  }
  Eigen::LLT<Eigen::MatrixXd> llt(m);
  if (llt.info() != Eigen::Success) throw InvalidSetting(key, "expected a positive definite matrix");
}

}  // namespace

int MpcProblem::steps() const { return static_cast<int>(std::lround(final_time / sample_time)); }

double MpcProblem::time_of_step(int k) const {
  // k·Δt to 12 significant digits as the double nearest that decimal (a
  // multiple of an inexact power of ten is not): 115 prints as 115, 0.1 as
  // 0.1, in every file, and reads back as the same double.
  const double t = k * sample_time;
  char text[32];
  const char* end = std::to_chars(text, text + sizeof text, t, std::chars_format::general, 12).ptr;
  double rounded = t;
  std::from_chars(text, end, rounded);
  return rounded;
}

void MpcProblem::validate(const ModelInfo& model) const {
  const int nx = model.nx(), nu = model.nu();
  if (nodes < 2 || nodes > 64) throw InvalidSetting("mpc.nodes", "expected an integer in [2, 64], got " + std::to_string(nodes));
  if (!(horizon > 0.0) || !std::isfinite(horizon)) throw InvalidSetting("mpc.horizon", "expected a positive time");
  if (!(sample_time > 0.0) || !std::isfinite(sample_time)) throw InvalidSetting("mpc.sample_time", "expected a positive time");
  if (sample_time > horizon) throw InvalidSetting("mpc.sample_time", "expected a sample time no longer than the horizon");
  if (!(final_time >= 0.0) || !std::isfinite(final_time)) throw InvalidSetting("mpc.final_time", "expected a non-negative time");
  if (std::abs(steps() * sample_time - final_time) > 1e-9 * std::max(1.0, final_time)) {
    throw InvalidSetting("mpc.final_time", "expected a whole multiple of mpc.sample_time");
  }
  require_positive_definite(state_weight, nx, "mpc.Q");
  require_positive_definite(input_weight, nu, "mpc.R");
  require_size(initial_state, nx, "mpc.x0", "state");
  require_size(state_lower, nx, "mpc.state_lower", "state");
  require_size(state_upper, nx, "mpc.state_upper", "state");
  require_size(input_lower, nu, "mpc.input_lower", "input");
  require_size(input_upper, nu, "mpc.input_upper", "input");
  require_size(state_scale, nx, "mpc.state_scale", "state");
  require_size(input_scale, nu, "mpc.input_scale", "input");
  for (int i = 0; i < nx; ++i) {
    if (!(state_lower(i) < state_upper(i))) {
      throw InvalidSetting("mpc.state_lower", "expected the lower bound of state '" + model.state_names[i] +
                                                  "' below its upper bound");
    }
    if (initial_state(i) < state_lower(i) || initial_state(i) > state_upper(i)) {
      throw InvalidSetting("mpc.x0", "expected state '" + model.state_names[i] + "' inside its bounds [" +
                                         std::to_string(state_lower(i)) + ", " + std::to_string(state_upper(i)) + "]");
    }
    if (!(state_lower(i) < 0.0 && state_upper(i) > 0.0)) {
      throw InvalidSetting("mpc.state_lower", "expected the target (deviation 0) strictly inside the bounds of state '" +
                                                  model.state_names[i] + "'");
    }
  }
  for (int i = 0; i < nu; ++i) {
    if (!(input_lower(i) < input_upper(i))) {
      throw InvalidSetting("mpc.input_lower", "expected the lower bound of input '" + model.input_names[i] +
                                                  "' below its upper bound");
    }
  }
  if ((state_scale.array() <= 0.0).any()) throw InvalidSetting("mpc.state_scale", "expected positive scales");
  if ((input_scale.array() <= 0.0).any()) throw InvalidSetting("mpc.input_scale", "expected positive scales");
  if (!(terminal_scale > 0.0) || !std::isfinite(terminal_scale)) {
    throw InvalidSetting("mpc.terminal_scale", "expected a positive number");
  }
  if (terminal.gain == TerminalGain::PolePlacement) {
    require_size(terminal.poles, nx, "mpc.terminal.poles", "state");
    if ((terminal.poles.array() >= 0.0).any()) {
      throw InvalidSetting("mpc.terminal.poles", "expected stable (negative) poles");
    }
  }
  if (terminal.level_rule == TerminalLevel::Fixed && !(terminal.level > 0.0 && std::isfinite(terminal.level))) {
    throw InvalidSetting("mpc.terminal.level", "expected a positive level or \"max\"");
  }
  if (terminal.level_rule == TerminalLevel::Maximal &&
      !(terminal.level_fraction > 0.0 && terminal.level_fraction <= 1.0)) {
    throw InvalidSetting("mpc.terminal.level_fraction", "expected a fraction in (0, 1]");
  }
}

const MpcProblem& validated(const MpcProblem& problem, const ModelInfo& model) {
  problem.validate(model);
  return problem;
}

MpcProblem MpcProblem::with_model_defaults(const ModelInfo& model) {
  MpcProblem p;
  p.state_lower = model.state_lower;
  p.state_upper = model.state_upper;
  p.input_lower = model.input_lower;
  p.input_upper = model.input_upper;
  p.state_scale = Eigen::VectorXd::Ones(model.nx());
  p.input_scale = Eigen::VectorXd::Ones(model.nu());
  p.initial_state = Eigen::VectorXd::Zero(model.nx());
  return p;
}

}  // namespace hps::mpc
