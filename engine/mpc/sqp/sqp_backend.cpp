#include "hps/mpc/sqp/sqp_backend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "hps/mpc/nlp_backends.hpp"

namespace hps::mpc {
namespace {

qp::QpDimensions qp_dimensions(const LglTranscription& nlp) {
  // The defect Jacobian is D ⊗ [I 0] off its node blocks (one row block of
  // nx defects per node).
  return {nlp.variable_count(), nlp.defect_count(), 1, nlp.block_sizes(), nlp.nx()};
}

bool is_zero(const NlpMultipliers& m) {
  return m.terminal == 0.0 && m.defects.isZero(0.0) && m.bound_lower.isZero(0.0) && m.bound_upper.isZero(0.0);
}

}  // namespace

std::unique_ptr<NlpBackend> make_sqp_backend(const LglTranscription& nlp, const SqpOptions& options) {
  return std::make_unique<SqpBackend>(nlp, options);
}

SqpBackend::SqpBackend(const LglTranscription& nlp, const SqpOptions& options)
    : options_(options),
      qp_options_(options.qp),
      qp_(qp_dimensions(nlp)),
      qp_solution_(qp_dimensions(nlp)),
      qp_solver_(qp_dimensions(nlp)),
      active_set_(qp_dimensions(nlp)),
      convexification_(nlp.block_sizes()),
      polish_(qp_dimensions(nlp)),
      current_(nlp),
      trial_(nlp),
      start_(nlp.variable_count()),
      step_(nlp.variable_count()),
      work_(nlp.variable_count()) {}

BackendResult SqpBackend::solve(LglTranscription& nlp, Eigen::VectorXd& z, NlpMultipliers& multipliers) {
  convexified_blocks_ = 0;
  backtracks_ = 0;
  polished_qps_ = 0;
  active_set_qps_ = 0;
  failure_ = "";
  start_ = z;
  if (!multipliers.all_finite()) multipliers.set_zero();
  BackendResult result;
  if (iterate(nlp, multipliers, result)) {
    z = current_.z;
    result.cost = current_.cost;
    result.stopped_normally = true;
    result.accept_if_feasible = true;
    return result;
  }
  failure_ = result.message;
  // The last iterate, for the record; the controller will not accept it.
  if (current_.z.allFinite()) z = current_.z;
  result.cost = current_.cost;
  return result;
}

void SqpBackend::build_qp(LglTranscription& nlp, const NlpMultipliers& m) {
  // In the step d = z⁺ − z: min ½dᵀHd + ∇Jᵀd s.t. c + ∇c d = 0, t + ∇tᵀd ≤ 0,
  // lower − z ≤ d ≤ upper − z.
  nlp.lagrangian_hessian(current_.z, m.defects, m.terminal, qp_.H);
  convexified_blocks_ += convexification_.project(qp_.H, options_.eigenvalue_floor);
  qp_.g = current_.gradient;
  qp_.A = current_.jacobian;
  qp_.b = -current_.defects;
  qp_.C.row(0) = current_.terminal_gradient.transpose();
  qp_.d(0) = -current_.terminal;
  qp_.lower = nlp.lower_bounds() - current_.z;
  qp_.upper = nlp.upper_bounds() - current_.z;
  set_guess(m);
}

void SqpBackend::set_guess(const NlpMultipliers& m) {
  // The guess: no step, the current multipliers (the QP's multipliers are
  // the next iterate's, so near convergence they barely change).
  qp_solution_.z.setZero();
  qp_solution_.y = m.defects;
  qp_solution_.lambda(0) = m.terminal;
  qp_solution_.bound_lower = m.bound_lower;
  qp_solution_.bound_upper = m.bound_upper;
}

bool SqpBackend::iterate(LglTranscription& nlp, NlpMultipliers& m, BackendResult& result) {
  const Eigen::VectorXd& lower = nlp.lower_bounds();
  const Eigen::VectorXd& upper = nlp.upper_bounds();
  work_ = start_.cwiseMax(lower).cwiseMin(upper);
  current_.evaluate(nlp, work_);
  if (!current_.all_finite()) {
    result.message = "non-finite model values at the start";
    return false;
  }
  // Without a dual guess the interior-point method's own start is better
  // than multipliers raised from zero to its margin.
  bool warm_duals = !is_zero(m);
  double penalty = 0.0;
  for (int iteration = 0;; ++iteration) {
    const KktResiduals kkt = kkt_residuals(current_, m, lower, upper, work_);
    if (kkt.stationarity <= options_.stationarity_tolerance && kkt.feasibility <= options_.feasibility_tolerance &&
        kkt.complementarity <= options_.complementarity_tolerance) {
      result.message = "KKT tolerances met";
      return true;
    }
    if (iteration >= options_.max_iterations) {
      result.message = "SQP iteration cap reached";
      return false;
    }

    build_qp(nlp, m);
    qp::QpSummary qp_summary;
    bool active_set_solved = false;
    if (options_.qp_solver == SqpQpSolver::ActiveSet) {
      // The guess's active set is the last QP's (or, in a new MPC step, the
      // shifted solution's): usually right, then this is one factorization.
      qp_options_.warm_start = warm_duals ? qp::WarmStart::PrimalDual : qp::WarmStart::None;
      qp_summary = active_set_.solve(qp_options_, qp_, &qp_solution_);
      active_set_solved = qp_summary.solved();
      result.qp_iterations += qp_summary.iterations;
      if (!active_set_solved) set_guess(m);  // the interior point starts from the same guess
    }
    if (!active_set_solved) {
      qp_options_.warm_start = warm_duals ? qp::WarmStart::PrimalDual : qp::WarmStart::Primal;
      qp_summary = qp_solver_.solve(qp_options_, qp_, &qp_solution_);
      result.qp_iterations += qp_summary.iterations;
    }
    active_set_qps_ += active_set_solved;
    ++result.iterations;
    // An interior point stalls on degenerate QPs (QpPolish): an exact
    // solution on the guessed active set replaces it when it checks out.
    const bool polished = !qp_summary.solved() && polish_.polish(qp_, &qp_solution_, options_.polish_tolerance);
    polished_qps_ += polished;
    if ((!qp_summary.usable() && !polished) || !qp_solution_.z.allFinite()) {
      result.message = "QP subproblem not solved";
      return false;
    }
    warm_duals = true;
    step_ = qp_solution_.z;

    // The ℓ1 merit function is exact for ρ above the multipliers; ρ only
    // grows within a solve (and starts from zero in every solve).
    const double largest = std::max(qp_solution_.y.lpNorm<Eigen::Infinity>(), std::abs(qp_solution_.lambda(0)));
    if (penalty <= largest) penalty = options_.penalty_margin * largest;
    const double violation = current_.l1_violation();
    const double merit = current_.cost + penalty * violation;
    // The directional derivative of φ along a step that solves the QP's
    // linearized constraints.
    const double slope = std::min(current_.gradient.dot(step_) - penalty * violation, 0.0);
    // Near the target φ is at rounding level; a step cannot be judged finer.
    const double noise = 1e-13 * (1.0 + std::abs(current_.cost) + penalty * violation);
    double alpha = 1.0;
    for (;;) {
      work_ = (current_.z + alpha * step_).cwiseMax(lower).cwiseMin(upper);
      trial_.evaluate(nlp, work_);
      if (trial_.all_finite() &&
          trial_.cost + penalty * trial_.l1_violation() <= merit + options_.armijo * alpha * slope + noise) {
        break;
      }
      alpha *= 0.5;
      ++backtracks_;
      if (alpha < options_.min_step) {
        result.message = "line search failed";
        return false;
      }
    }
    // The multipliers move with the step (all the way for a full step).
    m.defects += alpha * (qp_solution_.y - m.defects);
    m.terminal += alpha * (qp_solution_.lambda(0) - m.terminal);
    m.bound_lower += alpha * (qp_solution_.bound_lower - m.bound_lower);
    m.bound_upper += alpha * (qp_solution_.bound_upper - m.bound_upper);
    std::swap(current_, trial_);
  }
}

}  // namespace hps::mpc
