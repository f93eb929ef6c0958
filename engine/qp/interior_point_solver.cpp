#include "hps/qp/interior_point_solver.hpp"

#include "hps/log.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace hps::qp {

namespace {

double max_abs(const Eigen::VectorXd& v, int size) {
  return size > 0 ? v.head(size).lpNorm<Eigen::Infinity>() : 0.0;
}

double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int size) {
  return size > 0 ? a.head(size).dot(b.head(size)) : 0.0;
}

// Moves v(0:size) into the positive orthant: min(v) becomes 1 when it is below 1.
void shift_to_interior(Eigen::VectorXd& v, int size) {
  if (size == 0) return;
  const double lowest = v.head(size).minCoeff();
  if (lowest < 1.0) v.head(size).array() += 1.0 - lowest;
}

}  // namespace

InteriorPointSolver::InteriorPointSolver(const QpDimensions& dims)
    : dims_(dims), rows_(dims.num_variables, dims.num_inequalities), kkt_(dims) {
  const int n = dims.num_variables, me = dims.num_equalities, p = dims.num_inequalities + 2 * n;
  for (Eigen::VectorXd* v : {&it_.x, &hx_, &aty_, &gtw_, &rx_, &x1_, &x2_, &bx_, &dx_}) v->setZero(n);
  for (Eigen::VectorXd* v : {&it_.y, &ax_, &ry_, &y1_, &y2_, &by_, &dy_}) v->setZero(me);
  for (Eigen::VectorXd* v : {&it_.w, &it_.s, &h_, &gx_, &rw_, &w1_, &w2_, &bw_, &D_, &dw_, &ds_,
                             &ds_comp_, &ds_aff_, &dw_aff_})
    v->setZero(p);
  best_ = it_;
}

void InteriorPointSolver::compute_residuals(const QpProblem& problem) {
  const int p = p_;
  kkt_.multiply_hessian(problem, use_blocks_, it_.x, hx_);
  if (dims_.num_equalities > 0) {
    aty_.noalias() = problem.A.transpose() * it_.y;
    ax_.noalias() = problem.A * it_.x;
  } else {
    aty_.setZero();
  }
  gtw_.setZero();
  rows_.multiply_transpose_add(problem, it_.w, gtw_);
  rows_.multiply(problem, it_.x, gx_);

  rx_ = hx_ + aty_ + gtw_ + it_.tau * problem.g;
  if (dims_.num_equalities > 0) ry_ = ax_ - it_.tau * problem.b;
  if (p > 0) rw_.head(p) = gx_.head(p) + it_.s.head(p) - it_.tau * h_.head(p);
  xhx_ = it_.x.dot(hx_);
  rtau_ = it_.kappa + problem.g.dot(it_.x) + dot(problem.b, it_.y, dims_.num_equalities) + dot(h_, it_.w, p) +
          xhx_ / it_.tau;
  mu_ = (dot(it_.s, it_.w, p) + it_.tau * it_.kappa) / (p + 1);
}

void InteriorPointSolver::measure(const QpProblem& problem, QpSummary& summary) const {
  const int me = dims_.num_equalities, mi = dims_.num_inequalities, p = p_;
  const double inv = 1.0 / it_.tau;
  double primal = 0.0;
  if (me > 0)
    primal = max_abs(ry_, me) * inv /
             std::max({1.0, max_abs(problem.b, me), max_abs(ax_, me) * inv});
  if (mi > 0)
    primal = std::max(primal, max_abs(rw_, mi) * inv /
                                  std::max({1.0, max_abs(problem.d, mi), max_abs(gx_, mi) * inv}));
  for (int j = mi; j < p; ++j)
    primal = std::max(primal, std::abs(rw_[j]) * inv / std::max(1.0, std::abs(h_[j])));
  const double dual_scale =
      std::max({1.0, max_abs(problem.g, dims_.num_variables), max_abs(hx_, dims_.num_variables) * inv,
                max_abs(aty_, dims_.num_variables) * inv, max_abs(gtw_, dims_.num_variables) * inv});
  const double objective = 0.5 * xhx_ * inv * inv + problem.g.dot(it_.x) * inv;
  summary.primal_residual = primal;
  summary.dual_residual = max_abs(rx_, dims_.num_variables) * inv / dual_scale;
  summary.gap = dot(it_.s, it_.w, p) * inv * inv / std::max(1.0, std::abs(objective));
  summary.objective = objective;
}

bool InteriorPointSolver::factor(const QpProblem& problem, const QpOptions& options,
                                 QpSummary& summary) {
  double rho = options.primal_regularization;
  for (int attempt = 0; attempt < 5; ++attempt, rho *= 100.0) {
    ++summary.factorizations;
    if (kkt_.factor(problem, rows_, D_, use_blocks_, rho, options.dual_regularization)) {
      rho_ = rho;
      summary.regularization = std::max(summary.regularization, rho);
      return true;
    }
  }
  return false;
}

bool InteriorPointSolver::cold_start(const QpProblem& problem, const QpOptions& options,
                                     QpSummary& summary, bool keep_primal) {
  // The KKT point of min ½zᵀHz + gᵀz + ½‖Gz − h‖² s.t. Az = b (D = I) gives
  // s = h − Gz and w = Gz − h, both then shifted into the interior.
  const int p = p_;
  if (p > 0) D_.head(p).setOnes();
  it_.tau = it_.kappa = 1.0;
  if (!factor(problem, options, summary)) return false;
  bx_ = -problem.g;
  if (dims_.num_equalities > 0) by_ = problem.b;
  if (p > 0) bw_.head(p) = h_.head(p);
  summary.refinement_steps +=
      kkt_.solve(bx_, by_, bw_, x1_, it_.y, it_.w, options.max_refinement_steps);
  if (!keep_primal) it_.x = x1_;
  if (p > 0) {
    it_.s.head(p) = -it_.w.head(p);
    if (keep_primal) {
      rows_.multiply(problem, it_.x, gx_);
      it_.s.head(p) = (h_.head(p) - gx_.head(p)).cwiseMax(options.warm_start_margin);
    } else {
      shift_to_interior(it_.s, p);
    }
    shift_to_interior(it_.w, p);
  }
  return true;
}

void InteriorPointSolver::warm_start(const QpProblem& problem, const QpOptions& options,
                                     const QpSolution& guess) {
  // Take the guess, then raise slacks and multipliers to the margin: an
  // interior-point method cannot start on the boundary, and starting close
  // to it only costs short steps.
  const int p = p_, mi = dims_.num_inequalities;
  const double margin = options.warm_start_margin;
  it_.x = guess.z;
  if (dims_.num_equalities > 0) it_.y = guess.y;
  if (p > 0) {
    rows_.multiply(problem, it_.x, gx_);
    it_.s.head(p) = (h_.head(p) - gx_.head(p)).cwiseMax(margin);
    if (mi > 0) it_.w.head(mi) = guess.lambda;
    for (int k = 0; k < rows_.num_lower(); ++k)
      it_.w[rows_.lower_offset() + k] = guess.bound_lower[rows_.lower_variable(k)];
    for (int k = 0; k < rows_.num_upper(); ++k)
      it_.w[rows_.upper_offset() + k] = guess.bound_upper[rows_.upper_variable(k)];
    it_.w.head(p) = it_.w.head(p).cwiseMax(margin);
  }
  it_.tau = 1.0;
  it_.kappa = p > 0 ? dot(it_.s, it_.w, p) / p : 1.0;
}

double InteriorPointSolver::tau_coupling(const QpProblem& problem, const Eigen::VectorXd& x,
                                         const Eigen::VectorXd& y, const Eigen::VectorXd& w) const {
  // (g + 2Hx/τ)ᵀx' + bᵀy' + hᵀw': the τ row of the embedding applied to a KKT solution.
  return problem.g.dot(x) + 2.0 * hx_.dot(x) / it_.tau + dot(problem.b, y, dims_.num_equalities) +
         dot(h_, w, p_);
}

void InteriorPointSolver::direction(const QpProblem& problem, QpSummary& summary, double eta,
                                    double dk_comp, int refinement) {
  const int p = p_, me = dims_.num_equalities;
  bx_ = -eta * rx_;
  if (me > 0) by_ = -eta * ry_;
  if (p > 0) bw_.head(p) = -eta * rw_.head(p) + ds_comp_.head(p).cwiseQuotient(it_.w.head(p));
  summary.refinement_steps += kkt_.solve(bx_, by_, bw_, x2_, y2_, w2_, refinement);
  // The τ row, linearized: dκ + (g + 2Hx/τ)ᵀdx + bᵀdy + hᵀdw − (xᵀHx/τ²)dτ = −η r_τ,
  // with (dx, dy, dw) = sol2 + dτ·sol1 and τ dκ = −dk_comp − κ dτ.
  const double numerator =
      -eta * rtau_ + dk_comp / it_.tau - tau_coupling(problem, x2_, y2_, w2_);
  dtau_ = numerator / den_;
  dkappa_ = -(dk_comp + it_.kappa * dtau_) / it_.tau;
  dx_ = x2_ + dtau_ * x1_;
  if (me > 0) dy_ = y2_ + dtau_ * y1_;
  if (p > 0) {
    dw_.head(p) = w2_.head(p) + dtau_ * w1_.head(p);
    // w∘ds + s∘dw = −ds_comp.
    ds_.head(p) = -(ds_comp_.head(p) + it_.s.head(p).cwiseProduct(dw_.head(p))).cwiseQuotient(it_.w.head(p));
  }
}

double InteriorPointSolver::step_to_boundary() const {
  double alpha = std::numeric_limits<double>::infinity();
  for (int j = 0; j < p_; ++j) {
    if (ds_[j] < 0.0) alpha = std::min(alpha, -it_.s[j] / ds_[j]);
    if (dw_[j] < 0.0) alpha = std::min(alpha, -it_.w[j] / dw_[j]);
  }
  if (dtau_ < 0.0) alpha = std::min(alpha, -it_.tau / dtau_);
  if (dkappa_ < 0.0) alpha = std::min(alpha, -it_.kappa / dkappa_);
  return alpha;
}

void InteriorPointSolver::write_solution(const QpProblem& problem, QpSolution& solution) const {
  (void)problem;
  const double inv = 1.0 / it_.tau;
  solution.z = it_.x * inv;
  if (dims_.num_equalities > 0) solution.y = it_.y * inv;
  if (dims_.num_inequalities > 0) solution.lambda = it_.w.head(dims_.num_inequalities) * inv;
  solution.bound_lower.setZero();
  solution.bound_upper.setZero();
  for (int k = 0; k < rows_.num_lower(); ++k)
    solution.bound_lower[rows_.lower_variable(k)] = it_.w[rows_.lower_offset() + k] * inv;
  for (int k = 0; k < rows_.num_upper(); ++k)
    solution.bound_upper[rows_.upper_variable(k)] = it_.w[rows_.upper_offset() + k] * inv;
}

QpSummary InteriorPointSolver::finish(QpSummary& summary, QpStatus status, const char* message,
                                      const QpProblem& problem, QpSolution& solution,
                                      std::chrono::steady_clock::time_point start) const {
  summary.status = status;
  summary.message = message;
  if (status == QpStatus::Infeasible) {
    // The certificate: the dual part of the iterate, scaled to max-norm 1.
    const double scale = std::max(max_abs(it_.y, dims_.num_equalities), max_abs(it_.w, p_));
    write_solution(problem, solution);
    const double to_unit = it_.tau / scale;
    solution.y *= to_unit;
    solution.lambda *= to_unit;
    solution.bound_lower *= to_unit;
    solution.bound_upper *= to_unit;
  } else if (status == QpStatus::Unbounded) {
    solution.z = it_.x / max_abs(it_.x, dims_.num_variables);
    solution.y.setZero();
    solution.lambda.setZero();
    solution.bound_lower.setZero();
    solution.bound_upper.setZero();
  } else if (status != QpStatus::InvalidInput) {
    write_solution(problem, solution);
  }
  summary.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

QpSummary InteriorPointSolver::solve(const QpOptions& options, const QpProblem& problem,
                                     QpSolution* solution_ptr) {
  const auto start = std::chrono::steady_clock::now();
  QpSummary summary;
  const int n = dims_.num_variables, me = dims_.num_equalities, mi = dims_.num_inequalities;
  auto invalid = [&](const char* why) {
    summary.status = QpStatus::InvalidInput;
    summary.message = why;
    summary.solve_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
  };
  if (solution_ptr == nullptr) return invalid("no solution object given");
  QpSolution& solution = *solution_ptr;
  if (const char* why = check_dimensions(problem)) return invalid(why);
  if (problem.num_variables() != n || problem.num_equalities() != me ||
      problem.num_inequalities() != mi)
    return invalid("the problem's sizes differ from the solver's");
  if (!problem.block_sizes.empty() && problem.block_sizes != dims_.block_sizes)
    return invalid("the problem's block sizes differ from the solver's");
  if (solution.z.size() != n || solution.y.size() != me || solution.lambda.size() != mi ||
      solution.bound_lower.size() != n || solution.bound_upper.size() != n)
    return invalid("the solution is not sized for the solver's dimensions");
  if (options.validate_input) {
    if (const char* why = validate(problem)) return invalid(why);
  }

  use_blocks_ = options.use_block_structure && !problem.block_sizes.empty();
  kkt_.set_refinement_tolerance(options.refinement_tolerance);
  summary.block_structure = use_blocks_;
  rows_.build(problem, options.infinity);
  p_ = rows_.size();
  const int p = p_;

  // Crossed bounds: infeasible with the certificate ν_l,i = ν_u,i = 1.
  for (int i = 0; i < n; ++i) {
    if (problem.lower[i] > problem.upper[i]) {
      solution.resize(dims_);
      solution.bound_lower[i] = solution.bound_upper[i] = 1.0;
      summary.status = QpStatus::Infeasible;
      summary.message = "a lower bound exceeds its upper bound";
      summary.solve_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return summary;
    }
  }
  rows_.right_hand_side(problem, h_);

  const bool finite_guess = solution.z.allFinite() && solution.y.allFinite() &&
                            solution.lambda.allFinite() && solution.bound_lower.allFinite() &&
                            solution.bound_upper.allFinite();
  if (options.warm_start == WarmStart::PrimalDual && finite_guess) {
    warm_start(problem, options, solution);
    summary.warm_started = true;
  } else {
    const bool keep_primal = options.warm_start == WarmStart::Primal && finite_guess;
    if (keep_primal) it_.x = solution.z;
    summary.warm_started = keep_primal;
    if (!cold_start(problem, options, summary, keep_primal))
      return finish(summary, QpStatus::NumericalError,
                    "KKT matrix not quasi-definite (H not positive semidefinite?)", problem,
                    solution, start);
  }

  // The best iterate so far (by its largest measure relative to its
  // tolerance) is what a stalled or capped run returns.
  double best_merit = std::numeric_limits<double>::infinity();
  int best_iteration = 0;
  QpSummary best = summary;
  auto stop_with_best = [&](QpStatus status, const char* message) {
    if (std::isfinite(best_merit)) {
      it_ = best_;
      summary.primal_residual = best.primal_residual;
      summary.dual_residual = best.dual_residual;
      summary.gap = best.gap;
      summary.objective = best.objective;
      if (std::max({best.primal_residual, best.dual_residual, best.gap}) <= options.tol_reduced)
        return finish(summary, QpStatus::SolvedInaccurate,
                      "stopped short of the tolerances; reduced accuracy reached", problem,
                      solution, start);
    }
    return finish(summary, status, message, problem, solution, start);
  };

  int short_steps = 0;
  for (int iteration = 0;; ++iteration) {
    compute_residuals(problem);
    measure(problem, summary);
    if (!std::isfinite(summary.primal_residual + summary.dual_residual + summary.gap) ||
        !std::isfinite(it_.tau + it_.kappa))
      return stop_with_best(QpStatus::NumericalError, "non-finite iterate");
    if (summary.primal_residual <= options.tol_primal &&
        summary.dual_residual <= options.tol_dual && summary.gap <= options.tol_gap)
      return finish(summary, QpStatus::Solved, "converged", problem, solution, start);
    const double merit = std::max({summary.primal_residual / options.tol_primal,
                                   summary.dual_residual / options.tol_dual,
                                   summary.gap / options.tol_gap});
    if (merit < best_merit) {
      best_merit = merit;
      best_iteration = iteration;
      best = summary;
      best_ = it_;
    } else if (iteration - best_iteration >= options.stall_iterations &&
               std::max({best.primal_residual, best.dual_residual, best.gap}) <=
                   options.tol_reduced) {
      // Only at an accuracy floor: far from it, worse iterates on the way
      // (a poor warm start, an infeasible problem's certificate) are normal.
      return stop_with_best(QpStatus::NumericalError, "no progress (accuracy limit reached)");
    }

    // Certificates, on the unnormalized iterate (their tests are scale-free).
    const double eps = options.tol_infeasibility;
    const double dual_norm = std::max(max_abs(it_.y, me), max_abs(it_.w, p));
    if (dual_norm > 0.0) {
      const double cert = (dot(problem.b, it_.y, me) + dot(h_, it_.w, p)) / dual_norm;
      if (cert < -eps && (aty_ + gtw_).lpNorm<Eigen::Infinity>() / dual_norm <= -eps * cert)
        return finish(summary, QpStatus::Infeasible, "primal infeasible (Farkas certificate)",
                      problem, solution, start);
    }
    const double primal_norm = max_abs(it_.x, n);
    if (primal_norm > 0.0) {
      const double descent = problem.g.dot(it_.x) / primal_norm;
      if (descent < -eps) {
        double ray = std::max(max_abs(hx_, n), max_abs(ax_, me));
        if (p > 0) ray = std::max(ray, gx_.head(p).maxCoeff());
        if (ray / primal_norm <= -eps * descent)
          return finish(summary, QpStatus::Unbounded, "dual infeasible (descent ray)", problem,
                        solution, start);
      }
    }
    if (iteration >= options.max_iterations)
      return stop_with_best(QpStatus::MaxIterations, "iteration limit reached");
    summary.iterations = iteration + 1;

    // Newton system for this iterate (refining every iteration: skipping it
    // while μ is large saves little and loses robustness).
    const int refinement = options.max_refinement_steps;
    if (p > 0) D_.head(p) = it_.s.head(p).cwiseQuotient(it_.w.head(p));
    if (!factor(problem, options, summary))
      return finish(summary, QpStatus::NumericalError,
                    "KKT matrix not quasi-definite (H not positive semidefinite?)", problem,
                    solution, start);
    bx_ = -problem.g;
    if (me > 0) by_ = problem.b;
    if (p > 0) bw_.head(p) = h_.head(p);
    summary.refinement_steps +=
        kkt_.solve(bx_, by_, bw_, x1_, y1_, w1_, refinement);
    // The τ-row coefficient −κ/τ + (g + 2Hx/τ)ᵀx1 + bᵀy1 + hᵀw1 − xᵀHx/τ² equals,
    // by the KKT equations of sol1, −κ/τ − (x/τ − x1)ᵀH(x/τ − x1) − w1ᵀD w1 < 0.
    // Evaluated in this form it keeps its sign however inexact the solve.
    dx_ = it_.x / it_.tau - x1_;
    kkt_.multiply_hessian(problem, use_blocks_, dx_, x2_);
    den_ = -it_.kappa / it_.tau - dx_.dot(x2_);
    if (p > 0) den_ -= w1_.head(p).cwiseAbs2().dot(D_.head(p));
    if (!(den_ < 0.0))
      return finish(summary, QpStatus::NumericalError, "embedding step undefined", problem,
                    solution, start);

    // Predictor (affine scaling).
    if (p > 0) ds_comp_.head(p) = it_.s.head(p).cwiseProduct(it_.w.head(p));
    // The predictor only serves to choose σ and the second-order term: no refinement.
    direction(problem, summary, 1.0, it_.tau * it_.kappa, 0);
    const double alpha_affine = std::min(1.0, step_to_boundary());
    const double sigma = std::pow(1.0 - alpha_affine, 3);
    const double dtau_affine = dtau_, dkappa_affine = dkappa_;
    if (p > 0) {
      ds_aff_.head(p) = ds_.head(p);
      dw_aff_.head(p) = dw_.head(p);
    }

    // Corrector: centring σμ plus Mehrotra's second-order term.
    const double target = sigma * mu_;
    if (p > 0)
      ds_comp_.head(p) = (it_.s.head(p).cwiseProduct(it_.w.head(p)) +
                          ds_aff_.head(p).cwiseProduct(dw_aff_.head(p)))
                             .array() -
                         target;
    direction(problem, summary, 1.0 - sigma, it_.tau * it_.kappa + dtau_affine * dkappa_affine - target,
              refinement);
    // Close to the solution, going nearer the boundary is safe and turns the
    // 1/(1 − fraction) residual reduction per step into a much larger one.
    // (Capped, so that no slack or multiplier lands exactly on zero.)
    const double fraction =
        std::max(options.step_fraction, 1.0 - std::max(mu_ / (it_.tau * it_.tau), 1e-8));
    const double alpha = std::min(1.0, fraction * step_to_boundary());

    it_.x += alpha * dx_;
    if (me > 0) it_.y += alpha * dy_;
    if (p > 0) {
      it_.w.head(p) += alpha * dw_.head(p);
      it_.s.head(p) += alpha * ds_.head(p);
    }
    it_.tau += alpha * dtau_;
    it_.kappa += alpha * dkappa_;

    if (options.verbose) {
      engine_log()->trace("qp {:3d}  primal {:.2e}  dual {:.2e}  gap {:.2e}  mu {:.2e}  tau {:.2e}  kappa {:.2e}  "
                          "sigma {:.2e}  alpha {:.3f}",
                          iteration, summary.primal_residual, summary.dual_residual, summary.gap, mu_, it_.tau, it_.kappa,
                          sigma, alpha);
    }
    short_steps = alpha < 1e-8 ? short_steps + 1 : 0;
    if (short_steps >= 3)
      return stop_with_best(QpStatus::NumericalError, "no progress (step length below 1e-8)");
    // The embedding is homogeneous: rescaling the whole iterate changes
    // neither the normalized point nor the next direction, and keeps a
    // drifting τ (seen when an accuracy floor is hit) from overflowing.
    const double scale = std::max(it_.tau, it_.kappa);
    if (scale > 1e3 || scale < 1e-3) {
      const double c = 1.0 / scale;
      it_.x *= c;
      if (me > 0) it_.y *= c;
      if (p > 0) {
        it_.w.head(p) *= c;
        it_.s.head(p) *= c;
      }
      it_.tau *= c;
      it_.kappa *= c;
    }
  }
}

}  // namespace hps::qp
