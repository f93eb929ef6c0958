#include "hps/mpc/mpc_controller.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include <boost/numeric/odeint.hpp>

#include "hps/invalid_setting.hpp"
#include "hps/mpc/nlp_backends.hpp"
#include "hps/spectral/barycentric.hpp"

namespace hps::mpc {
namespace {

// RK4 steps per tail node of the shifted guess (a span of at most one sample
// time). A guess only: more steps cost more time than the SQP iterations
// they save (docs/performance-history.md, "The warm start's tail").
constexpr int kTailSubsteps = 1;

}  // namespace

MpcController::MpcController(std::shared_ptr<const Model> model, const MpcProblem& problem,
                             const MpcOptions& options)
    : nlp_(std::move(model), problem), options_(validated(options)) {
  const SolverPlan plan = solver_plan(options_);
  if (plan == SolverPlan::Slsqp) {
    first_ = make_slsqp_backend(nlp_, slsqp_options(options_));
  } else {
    first_ = make_sqp_backend(nlp_, options_.sqp);
    if (plan == SolverPlan::SqpThenSlsqp) fallback_ = make_slsqp_backend(nlp_, slsqp_options(options_));
  }
  plan_start_.resize(nlp_.variable_count());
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
  solution_z_.setZero(nlp_.variable_count());
  start_z_.setZero(nlp_.variable_count());
  multipliers_.resize(nlp_.defect_count(), nlp_.variable_count());
  solution_multipliers_.resize(nlp_.defect_count(), nlp_.variable_count());
  states_.resize(nlp_.nx(), n);
  inputs_.resize(nlp_.nu(), n);
  shifted_states_.resize(nlp_.nx(), n);
  shifted_inputs_.resize(nlp_.nu(), n);
  state_nodes_.resize(nlp_.nx(), n);
  input_nodes_.resize(nlp_.nu(), n);
  shifted_state_nodes_.resize(nlp_.nx(), n);
  shifted_input_nodes_.resize(nlp_.nu(), n);
  tail_state_.resize(nlp_.nx());
  tail_absolute_.resize(nlp_.nx());
  tail_input_.resize(nlp_.nu());
  tail_rate_.resize(nlp_.nx());
  tail_buffer_.resize(nlp_.nx());
}

MpcController::~MpcController() = default;

void MpcController::reset(const Eigen::VectorXd& theta, const TerminalIngredients& terminal) {
  nlp_.set_parameters(theta, terminal);
  has_solution_ = false;
  multipliers_.set_zero();
  solution_multipliers_.set_zero();
}

Eigen::Ref<const Eigen::VectorXd> MpcController::first_input() const { return inputs_.col(0); }

void MpcController::cold_start(const Eigen::VectorXd& x) {
  // States held at the measured state, inputs at the steady input (clipped to
  // the bounds). A start that already meets the terminal constraint (e.g. a
  // straight line to the target) can make SLSQP stall.
  const MpcProblem& p = nlp_.problem();
  const Eigen::VectorXd u = nlp_.terminal().steady_input.cwiseMax(p.input_lower).cwiseMin(p.input_upper);
  for (int k = 0; k < nlp_.nodes(); ++k) {
    shifted_states_.col(k) = x;
    shifted_inputs_.col(k) = u;
  }
  nlp_.pack(shifted_states_, shifted_inputs_, z_);
  multipliers_.set_zero();
}

void MpcController::shift_nodes(const Eigen::MatrixXd& values, Eigen::MatrixXd& shifted) const {
  const int n = nlp_.nodes();
  // Coefficient-wise: at these sizes (nx × N × N) a blocked product costs
  // more in packing than in arithmetic.
  shifted.leftCols(interpolated_nodes_).noalias() = values.lazyProduct(shift_rows_.transpose());
  for (int i = interpolated_nodes_; i < n; ++i) shifted.col(i) = values.col(n - 1);
}

void MpcController::shift_multipliers() {
  // A collocation multiplier is a costate times its quadrature weight (the
  // Lagrangian's Σ_k y_k·c_k is a quadrature of ∫ p·(ẋ − F) dt), and so is a
  // bound multiplier (of ∫ ν·(bound − x) dt): the densities y_k/w_k are what
  // is smooth in time, so they are what is shifted. Beyond the old horizon
  // they are held at its end. The terminal multiplier is kept.
  const int n = nlp_.nodes(), nx = nlp_.nx(), nu = nlp_.nu();
  const Eigen::VectorXd& w = nlp_.quadrature_weights();
  const NlpMultipliers& old = solution_multipliers_;
  for (int k = 0; k < n; ++k) state_nodes_.col(k) = old.defects.segment(k * nx, nx) / w(k);
  shift_nodes(state_nodes_, shifted_state_nodes_);
  for (int k = 0; k < n; ++k) multipliers_.defects.segment(k * nx, nx) = shifted_state_nodes_.col(k) * w(k);
  for (Eigen::VectorXd NlpMultipliers::*bound : {&NlpMultipliers::bound_lower, &NlpMultipliers::bound_upper}) {
    const Eigen::VectorXd& from = old.*bound;
    Eigen::VectorXd& to = multipliers_.*bound;
    // No bound active (most steps): the shift of zeros is zeros (+0: the
    // interpolation weights sum to one, so not all of them are negative).
    if (from.isZero(0.0)) {
      to.setZero();
      continue;
    }
    for (int k = 0; k < n; ++k) {
      input_nodes_.col(k) = from.segment(nlp_.input_offset(k), nu) / w(k);
      // X_0 has no bounds (it is not a variable): its column copies node 1's.
      state_nodes_.col(k) = from.segment(nlp_.state_offset(std::max(k, 1)), nx) / w(std::max(k, 1));
    }
    shift_nodes(input_nodes_, shifted_input_nodes_);
    shift_nodes(state_nodes_, shifted_state_nodes_);
    for (int k = 0; k < n; ++k) {
      to.segment(nlp_.input_offset(k), nu) = (shifted_input_nodes_.col(k) * w(k)).cwiseMax(0.0);
      if (k >= 1) to.segment(nlp_.state_offset(k), nx) = (shifted_state_nodes_.col(k) * w(k)).cwiseMax(0.0);
    }
  }
  multipliers_.terminal = old.terminal;
}

void MpcController::shifted_start() {
  const int n = nlp_.nodes();
  const MpcProblem& p = nlp_.problem();
  const TerminalIngredients& t = nlp_.terminal();
  shift_nodes(states_, shifted_states_);
  shift_nodes(inputs_, shifted_inputs_);
  if (interpolated_nodes_ < n) {
    // Past the old horizon: the terminal controller u = u_s − Kx on the
    // model, from the old end state. A guess only, so fixed-step RK4 will do.
    using State = std::vector<double>;
    const Model& model = nlp_.model();
    const Eigen::VectorXd& target = model.info().target_state;
    const auto control = [&](const Eigen::Ref<const Eigen::VectorXd>& state) {
      tail_input_.noalias() = -t.k.lazyProduct(state);  // lazy: too small for a gemv
      tail_input_ += t.steady_input;
      tail_input_ = tail_input_.cwiseMax(p.input_lower).cwiseMin(p.input_upper);
    };
    const auto rhs = [&](const State& s, State& dsdt, double) {
      const Eigen::Map<const Eigen::VectorXd> state(s.data(), nlp_.nx());
      tail_absolute_ = target + state;
      control(state);
      model.dynamics(tail_absolute_, tail_input_, nlp_.parameters(), tail_rate_);
      Eigen::Map<Eigen::VectorXd>(dsdt.data(), nlp_.nx()) = tail_rate_;
    };
    Eigen::Map<Eigen::VectorXd>(tail_buffer_.data(), nlp_.nx()) = states_.col(n - 1);
    double elapsed = 0.0;
    for (int i = interpolated_nodes_; i < n; ++i) {
      const double until = tail_offsets_[i - interpolated_nodes_];
      const double span = until - elapsed;
      // do_step, not integrate_n_steps: that takes the stepper by value, and
      // copying it allocates its buffers at every call.
      if (span > 0.0) {
        const double step = span / kTailSubsteps;
        for (int j = 0; j < kTailSubsteps; ++j) tail_stepper_.do_step(rhs, tail_buffer_, elapsed + j * step, step);
      }
      elapsed = until;
      tail_state_ = Eigen::Map<const Eigen::VectorXd>(tail_buffer_.data(), nlp_.nx());
      if (!tail_state_.allFinite()) tail_state_ = states_.col(n - 1);
      shifted_states_.col(i) = tail_state_.cwiseMax(p.state_lower).cwiseMin(p.state_upper);
      control(tail_state_);
      shifted_inputs_.col(i) = tail_input_;
    }
  }
  nlp_.pack(shifted_states_, shifted_inputs_, z_);
  shift_multipliers();
}

BackendResult MpcController::solve_by_plan() {
  plan_start_ = z_;
  BackendResult result = first_->solve(nlp_, z_, multipliers_);
  if (result.stopped_normally || !fallback_) return result;
  // This attempt is SLSQP's: from the same start, as SLSQP alone would have
  // solved it. SLSQP gives no multipliers: the next step's duals start from
  // zero.
  z_ = plan_start_;
  BackendResult slsqp = fallback_->solve(nlp_, z_, multipliers_);
  slsqp.iterations += result.iterations;
  slsqp.qp_iterations = result.qp_iterations;
  slsqp.fell_back = true;
  return slsqp;
}

bool MpcController::attempt(MpcStepStats& stats) {
  z_ = z_.cwiseMax(nlp_.lower_bounds()).cwiseMin(nlp_.upper_bounds());  // SLSQP rejects starts outside the bounds
  BackendResult result = solve_by_plan();
  const auto count = [&](const BackendResult& r) {
    stats.iterations += r.iterations;
    stats.qp_iterations += r.qp_iterations;
    stats.fell_back = stats.fell_back || r.fell_back;
  };
  count(result);
  if (!result.stopped_normally && nlp_.violation(z_).max() > options_.constraint_tolerance) {
    // SLSQP often stalls (roundoff limited) with its quasi-Newton matrix worn
    // out; a restart from where it stopped, with a fresh one, usually finishes.
    result = solve_by_plan();
    count(result);
  }
  stats.message = result.message;
  const ConstraintViolation v = nlp_.violation(z_);
  stats.violation = v.max();
  const bool feasible = std::isfinite(stats.violation) && stats.violation <= options_.feasibility_tolerance;
  const bool accepted = feasible && result.accept_if_feasible;
  if (accepted) stats.cost = result.cost;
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
  start_z_ = z_.cwiseMax(nlp_.lower_bounds()).cwiseMin(nlp_.upper_bounds());
  bool ok = attempt(stats);
  if (!ok && stats.warm_started && options_.retry_cold_start) {
    stats.retried = true;
    cold_start(x);
    ok = attempt(stats);
  }
  stats.converged = ok;
  if (ok) {
    nlp_.unpack(z_, states_, inputs_);
    solution_z_ = z_;
    solution_multipliers_ = multipliers_;
    has_solution_ = true;
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace hps::mpc
