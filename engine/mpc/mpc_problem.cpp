#include "hps/mpc/mpc_problem.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "hps/invalid_setting.hpp"

namespace hps::mpc {
namespace {

// Adds a problem with `key` unless `v` holds `size` finite values; false
// when it does not, so that nothing indexes it.
bool require_size(std::vector<SettingProblem>& problems, const Eigen::VectorXd& v, int size, const std::string& key,
                  const std::string& what) {
  if (v.size() != size) {
    problems.push_back({key, "expected " + std::to_string(size) + " values (one per " + what + "), got " +
                                 std::to_string(v.size())});
    return false;
  }
  if (!v.allFinite()) {
    problems.push_back({key, "expected finite numbers"});
    return false;
  }
  return true;
}

void require_positive_definite(std::vector<SettingProblem>& problems, const Eigen::MatrixXd& m, int size,
                               const std::string& key) {
  if (m.rows() != size || m.cols() != size) {
    problems.push_back({key, "expected a " + std::to_string(size) + "x" + std::to_string(size) + " matrix (or " +
                                 std::to_string(size) + " diagonal entries)"});
    return;
  }
  if (!m.allFinite() || (m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + m.cwiseAbs().maxCoeff())) {
    problems.push_back({key, "expected a finite symmetric matrix"});
    return;
  }
  Eigen::LLT<Eigen::MatrixXd> llt(m);
  if (llt.info() != Eigen::Success) problems.push_back({key, "expected a positive definite matrix"});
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

std::vector<SettingProblem> MpcProblem::validate(const ModelInfo& model) const {
  std::vector<SettingProblem> problems;
  const auto fail = [&problems](const std::string& key, const std::string& expectation) {
    problems.push_back({key, expectation});
  };
  const int nx = model.nx(), nu = model.nu();
  if (nodes < 2 || nodes > 64) fail("mpc.nodes", "expected an integer in [2, 64], got " + std::to_string(nodes));
  const bool horizon_positive = horizon > 0.0 && std::isfinite(horizon);
  const bool sample_time_positive = sample_time > 0.0 && std::isfinite(sample_time);
  if (!horizon_positive) fail("mpc.horizon", "expected a positive time");
  if (!sample_time_positive) {
    fail("mpc.sample_time", "expected a positive time");
  } else if (horizon_positive && sample_time > horizon) {
    fail("mpc.sample_time", "expected a sample time no longer than the horizon");
  }
  if (!(final_time >= 0.0) || !std::isfinite(final_time)) {
    fail("mpc.final_time", "expected a non-negative time");
  } else if (sample_time_positive &&
             std::abs(steps() * sample_time - final_time) > 1e-9 * std::max(1.0, final_time)) {
    fail("mpc.final_time", "expected a whole multiple of mpc.sample_time");
  }
  require_positive_definite(problems, state_weight, nx, "mpc.Q");
  require_positive_definite(problems, input_weight, nu, "mpc.R");
  const bool x0_sized = require_size(problems, initial_state, nx, "mpc.x0", "state");
  const bool lower_sized = require_size(problems, state_lower, nx, "mpc.state_lower", "state");
  const bool upper_sized = require_size(problems, state_upper, nx, "mpc.state_upper", "state");
  const bool input_lower_sized = require_size(problems, input_lower, nu, "mpc.input_lower", "input");
  const bool input_upper_sized = require_size(problems, input_upper, nu, "mpc.input_upper", "input");
  const bool state_scale_sized = require_size(problems, state_scale, nx, "mpc.state_scale", "state");
  const bool input_scale_sized = require_size(problems, input_scale, nu, "mpc.input_scale", "input");
  for (int i = 0; lower_sized && upper_sized && i < nx; ++i) {
    if (!(state_lower(i) < state_upper(i))) {
      fail("mpc.state_lower", "expected the lower bound of state '" + model.state_names[i] + "' below its upper bound");
    }
    if (x0_sized && (initial_state(i) < state_lower(i) || initial_state(i) > state_upper(i))) {
      fail("mpc.x0", "expected state '" + model.state_names[i] + "' inside its bounds [" +
                         std::to_string(state_lower(i)) + ", " + std::to_string(state_upper(i)) + "]");
    }
    if (!(state_lower(i) < 0.0 && state_upper(i) > 0.0)) {
      fail("mpc.state_lower",
           "expected the target (deviation 0) strictly inside the bounds of state '" + model.state_names[i] + "'");
    }
  }
  for (int i = 0; input_lower_sized && input_upper_sized && i < nu; ++i) {
    if (!(input_lower(i) < input_upper(i))) {
      fail("mpc.input_lower", "expected the lower bound of input '" + model.input_names[i] + "' below its upper bound");
    }
  }
  if (state_scale_sized && (state_scale.array() <= 0.0).any()) fail("mpc.state_scale", "expected positive scales");
  if (input_scale_sized && (input_scale.array() <= 0.0).any()) fail("mpc.input_scale", "expected positive scales");
  if (!(terminal_scale > 0.0) || !std::isfinite(terminal_scale)) fail("mpc.terminal_scale", "expected a positive number");
  if (terminal.gain == TerminalGain::PolePlacement &&
      require_size(problems, terminal.poles, nx, "mpc.terminal.poles", "state") &&
      (terminal.poles.array() >= 0.0).any()) {
    fail("mpc.terminal.poles", "expected stable (negative) poles");
  }
  if (terminal.level_rule == TerminalLevel::Fixed && !(terminal.level > 0.0 && std::isfinite(terminal.level))) {
    fail("mpc.terminal.level", "expected a positive level or \"max\"");
  }
  if (terminal.level_rule == TerminalLevel::Maximal &&
      !(terminal.level_fraction > 0.0 && terminal.level_fraction <= 1.0)) {
    fail("mpc.terminal.level_fraction", "expected a fraction in (0, 1]");
  }
  return problems;
}

const MpcProblem& validated(const MpcProblem& problem, const ModelInfo& model) {
  throw_if_any(problem.validate(model));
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
