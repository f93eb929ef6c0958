#include "hps/mpc/slsqp/slsqp_backend.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "hps/mpc/nlp_backends.hpp"

namespace hps::mpc {

std::unique_ptr<NlpBackend> make_slsqp_backend(const LglTranscription& nlp, const SlsqpOptions& options) {
  return std::make_unique<SlsqpBackend>(nlp, options);
}

SlsqpBackend::SlsqpBackend(const LglTranscription& nlp, const SlsqpOptions& options)
    : opt_(nlopt::LD_SLSQP, static_cast<unsigned>(nlp.variable_count())),
      x_(nlp.variable_count()),
      gradient_(nlp.variable_count()),
      defect_values_(nlp.defect_count()),
      jacobian_(nlp.defect_count(), nlp.variable_count()),
      stall_step_(options.stall_step_tolerance),
      feasibility_tolerance_(options.constraint_tolerance),
      stop_point_(nlp.variable_count()) {
  if (!(options.constraint_tolerance > 0.0)) {
    throw std::invalid_argument("SlsqpOptions.constraint_tolerance must be > 0 for NLopt's SLSQP");
  }
  opt_.set_lower_bounds(std::vector<double>(nlp.lower_bounds().begin(), nlp.lower_bounds().end()));
  opt_.set_upper_bounds(std::vector<double>(nlp.upper_bounds().begin(), nlp.upper_bounds().end()));
  opt_.set_min_objective(&SlsqpBackend::objective, this);
  opt_.add_equality_mconstraint(&SlsqpBackend::defect_rows, this,
                                std::vector<double>(nlp.defect_count(), options.constraint_tolerance));
  opt_.add_inequality_constraint(&SlsqpBackend::terminal_row, this, options.constraint_tolerance);
  opt_.set_ftol_rel(options.relative_cost_tolerance);
  if (options.relative_step_tolerance > 0.0) opt_.set_xtol_rel(options.relative_step_tolerance);
  opt_.set_maxeval(options.max_iterations);
}

void SlsqpBackend::record_failure() {
  if (!model_error_) model_error_ = std::current_exception();
  opt_.force_stop();
}

double SlsqpBackend::objective(unsigned n, const double* x, double* grad, void* self) {
  auto& s = *static_cast<SlsqpBackend*>(self);
  try {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    if (!grad) return s.nlp_->cost(z, nullptr);
    ++s.evaluations_;
    const double value = s.nlp_->cost(z, &s.gradient_);
    Eigen::Map<Eigen::VectorXd>(grad, n) = s.gradient_;
    if (s.absolute_cost_tolerance_ > 0.0) {
      if (s.nlp_->violation(z).max() <= s.feasibility_tolerance_) {
        if (s.has_previous_feasible_ && std::abs(value - s.previous_feasible_cost_) <= s.absolute_cost_tolerance_) {
          s.stop_point_ = z;
          s.stopped_by_us_ = true;
          s.opt_.force_stop();
        }
        s.previous_feasible_cost_ = value;
        s.has_previous_feasible_ = true;
      }
    }
    return value;
  } catch (...) {
    s.record_failure();
    return HUGE_VAL;
  }
}

void SlsqpBackend::defect_rows(unsigned m, double* result, unsigned n, const double* x, double* grad, void* self) {
  auto& s = *static_cast<SlsqpBackend*>(self);
  try {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    s.nlp_->defects(z, s.defect_values_, grad ? &s.jacobian_ : nullptr);
    Eigen::Map<Eigen::VectorXd>(result, m) = s.defect_values_;
    // NLopt wants the Jacobian row-major: grad[i * n + j] = ∂c_i/∂x_j.
    if (grad) Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(grad, m, n) = s.jacobian_;
  } catch (...) {
    s.record_failure();
    Eigen::Map<Eigen::VectorXd>(result, m).setConstant(HUGE_VAL);
  }
}

double SlsqpBackend::terminal_row(unsigned n, const double* x, double* grad, void* self) {
  auto& s = *static_cast<SlsqpBackend*>(self);
  const Eigen::Map<const Eigen::VectorXd> z(x, n);
  if (!grad) return s.nlp_->terminal_constraint(z, nullptr);
  const double value = s.nlp_->terminal_constraint(z, &s.gradient_);
  Eigen::Map<Eigen::VectorXd>(grad, n) = s.gradient_;
  return value;
}

BackendResult SlsqpBackend::solve(LglTranscription& nlp, Eigen::VectorXd& z, NlpMultipliers& multipliers) {
  nlp_ = &nlp;
  multipliers.set_zero();
  evaluations_ = 0;
  model_error_ = nullptr;
  // A cost change of ½·c·δ² is what a scaled step δ costs near the optimum
  // (c: the cost's mean curvature in z). Ftol_rel alone would keep SLSQP
  // iterating on rounding noise once the cost is tiny near the target.
  absolute_cost_tolerance_ = 0.5 * nlp.cost_curvature() * stall_step_ * stall_step_;
  has_previous_feasible_ = false;
  stopped_by_us_ = false;
  Eigen::Map<Eigen::VectorXd>(x_.data(), z.size()) = z;
  BackendResult result;
  double value = HUGE_VAL;
  try {
    const nlopt::result code = opt_.optimize(x_, value);
    result.stopped_normally = code == nlopt::SUCCESS || code == nlopt::FTOL_REACHED || code == nlopt::XTOL_REACHED ||
                              code == nlopt::STOPVAL_REACHED;
    switch (code) {
      case nlopt::FTOL_REACHED: result.message = "ftol reached"; break;
      case nlopt::XTOL_REACHED: result.message = "xtol reached"; break;
      case nlopt::MAXEVAL_REACHED: result.message = "iteration cap reached"; break;
      case nlopt::MAXTIME_REACHED: result.message = "time cap reached"; break;
      default: result.message = "success"; break;
    }
  } catch (const nlopt::roundoff_limited&) {
    // Typical when started at the optimum; the point is judged by its violation.
    result.message = "roundoff limited";
  } catch (const nlopt::forced_stop&) {
    result.message = "forced stop";
    if (stopped_by_us_) {
      result.message = "cost converged";
      result.stopped_normally = true;
      Eigen::Map<Eigen::VectorXd>(x_.data(), z.size()) = stop_point_;
    }
  } catch (const std::invalid_argument&) {
    result.message = "invalid argument";
  } catch (const std::runtime_error&) {
    result.message = "SLSQP failure";  // e.g. more than iter SQP iterations, singular LSQ subproblem
  }
  // Roundoff-limited and similar stops are judged by their point's
  // feasibility; an iteration cap leaves a point that may be feasible but is
  // not optimal.
  result.accept_if_feasible = result.message != std::string_view("iteration cap reached");
  if (model_error_) std::rethrow_exception(model_error_);
  z = Eigen::Map<const Eigen::VectorXd>(x_.data(), z.size());
  result.iterations = evaluations_;
  // At z itself, so that every way the solve ends (converged, stopped by us,
  // an exception) reports the cost of the point it returns.
  result.cost = nlp.cost(z, nullptr);
  return result;
}

}  // namespace hps::mpc
