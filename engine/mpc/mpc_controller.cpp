#include "engine/mpc/mpc_controller.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include <boost/numeric/odeint.hpp>

#include "engine/mpc/invalid_setting.hpp"
#include "engine/mpc/slsqp_backend.hpp"
#include "engine/spectral/barycentric.hpp"

namespace hps::mpc {
namespace {

std::unique_ptr<NlpBackend> make_backend(const LglTranscription& nlp, const MpcOptions& options) {
  if (options.solver == SolverKind::Sqp) {
    throw InvalidSetting("solver.name", "the \"sqp\" backend is not available in this build");
  }
  return std::make_unique<SlsqpBackend>(nlp, options);
}

}  // namespace

MpcController::MpcController(std::shared_ptr<const Model> model, const MpcProblem& problem,
                             const MpcOptions& options)
    : nlp_(std::move(model), problem), options_(options), backend_(make_backend(nlp_, options)) {
  const int n = nlp_.nodes();
  const double delta = 2.0 * problem.sample_time / problem.horizon;
  const Eigen::VectorXd& tau = nlp_.tau();
  std::vector<double> inside;
  for (int i = 0; i < n; ++i) {
    const double shifted = tau(i) + delta;
    if (shifted <= 1.0) {
      inside.push_back(shifted);
    } else {
      tail_offsets_.push_back((shifted - 1.0) * nlp_.half_horizon());
    }
  }
  interpolated_nodes_ = static_cast<int>(inside.size());
  shift_rows_ = spectral::interpolation_matrix(tau, Eigen::Map<const Eigen::VectorXd>(inside.data(), interpolated_nodes_));
  z_.resize(nlp_.variable_count());
  states_.resize(nlp_.nx(), n);
  inputs_.resize(nlp_.nu(), n);
  shifted_states_.resize(nlp_.nx(), n);
  shifted_inputs_.resize(nlp_.nu(), n);
}

MpcController::~MpcController() = default;

void MpcController::reset(const Eigen::VectorXd& theta, const TerminalIngredients& terminal) {
  nlp_.set_parameters(theta, terminal);
  has_solution_ = false;
}

Eigen::VectorXd MpcController::first_input() const { return inputs_.col(0); }

void MpcController::cold_start(const Eigen::VectorXd& x) {
  // States held at the measured state, inputs at the steady input (clipped to
  // the bounds). A start that already meets the terminal constraint (e.g. a
  // straight line to the target) made SLSQP stall on the Van der Pol system.
  const MpcProblem& p = nlp_.problem();
  const Eigen::VectorXd u = nlp_.terminal().steady_input.cwiseMax(p.input_lower).cwiseMin(p.input_upper);
  for (int k = 0; k < nlp_.nodes(); ++k) {
    shifted_states_.col(k) = x;
    shifted_inputs_.col(k) = u;
  }
  nlp_.pack(shifted_states_, shifted_inputs_, z_);
}

void MpcController::shifted_start() {
  const int n = nlp_.nodes();
  const MpcProblem& p = nlp_.problem();
  const TerminalIngredients& t = nlp_.terminal();
  shifted_states_.leftCols(interpolated_nodes_).noalias() = states_ * shift_rows_.transpose();
  shifted_inputs_.leftCols(interpolated_nodes_).noalias() = inputs_ * shift_rows_.transpose();
  if (interpolated_nodes_ < n) {
    // Past the old horizon: the terminal controller u = u_s − Kx on the
    // model, from the old end state. A guess only, so fixed-step RK4 will do.
    using State = std::vector<double>;
    const Model& model = nlp_.model();
    const Eigen::VectorXd& target = model.info().target_state;
    Eigen::VectorXd x = states_.col(n - 1), absolute(nlp_.nx()), u(nlp_.nu()), rate(nlp_.nx());
    const auto control = [&](const Eigen::VectorXd& state) {
      return Eigen::VectorXd((t.steady_input - t.k * state).cwiseMax(p.input_lower).cwiseMin(p.input_upper));
    };
    const auto rhs = [&](const State& s, State& dsdt, double) {
      const Eigen::Map<const Eigen::VectorXd> state(s.data(), nlp_.nx());
      absolute = target + state;
      model.dynamics(absolute, control(state), nlp_.parameters(), rate);
      Eigen::Map<Eigen::VectorXd>(dsdt.data(), nlp_.nx()) = rate;
    };
    State s(x.data(), x.data() + x.size());
    double elapsed = 0.0;
    boost::numeric::odeint::runge_kutta4<State> rk4;
    for (int i = interpolated_nodes_; i < n; ++i) {
      const double until = tail_offsets_[i - interpolated_nodes_];
      const double span = until - elapsed;
      if (span > 0.0) boost::numeric::odeint::integrate_n_steps(rk4, rhs, s, elapsed, span / 8.0, 8);
      elapsed = until;
      x = Eigen::Map<const Eigen::VectorXd>(s.data(), nlp_.nx());
      if (!x.allFinite()) x = states_.col(n - 1);
      shifted_states_.col(i) = x.cwiseMax(p.state_lower).cwiseMin(p.state_upper);
      shifted_inputs_.col(i) = control(x);
    }
  }
  nlp_.pack(shifted_states_, shifted_inputs_, z_);
}

bool MpcController::attempt(MpcStepStats& stats) {
  z_ = z_.cwiseMax(nlp_.lower_bounds()).cwiseMin(nlp_.upper_bounds());  // SLSQP rejects starts outside the bounds
  BackendResult result = backend_->solve(nlp_, z_);
  stats.iterations += result.iterations;
  if (!result.stopped_normally && nlp_.violation(z_).max() > options_.constraint_tolerance) {
    // SLSQP often stalls (roundoff limited) with its quasi-Newton matrix worn
    // out; a restart from where it stopped, with a fresh one, usually finishes.
    result = backend_->solve(nlp_, z_);
    stats.iterations += result.iterations;
  }
  stats.message = result.message;
  const ConstraintViolation v = nlp_.violation(z_);
  stats.violation = v.max();
  const bool feasible = std::isfinite(stats.violation) && stats.violation <= options_.feasibility_tolerance;
  // The iteration cap leaves a point that may be feasible but is not optimal.
  const bool accepted = feasible && std::string_view(result.message) != "iteration cap reached";
  if (accepted) stats.cost = nlp_.cost(z_, nullptr);
  return accepted;
}

MpcStepStats MpcController::solve(int step, double time, const Eigen::VectorXd& x) {
  const auto start = std::chrono::steady_clock::now();
  MpcStepStats stats;
  stats.step = step;
  stats.time = time;
  nlp_.set_initial_state(x);
  stats.warm_started = options_.warm_start && has_solution_;
  if (stats.warm_started) {
    shifted_start();
  } else {
    cold_start(x);
  }
  bool ok = attempt(stats);
  if (!ok && stats.warm_started && options_.retry_cold_start) {
    stats.retried = true;
    cold_start(x);
    ok = attempt(stats);
  }
  stats.converged = ok;
  if (ok) {
    nlp_.unpack(z_, states_, inputs_);
    has_solution_ = true;
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace hps::mpc
