#include "hps/qp/active_set_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace hps::qp {

namespace {

// A direction whose curvature dzᵀHdz is below this fraction of n_pᵀK̃⁻¹n_p
// (its value with no constraint in the way) means that n_p lies in the span
// of the working set's normals: the step can only be a dual one.
constexpr double kDependent = 1e-10;

// Iterative refinement steps at the end, at most (the loop also stops as
// soon as a step does not halve the residual). On long LGL horizons the
// working-set systems are conditioned so that a step gains only a few
// digits, and a QP stopped short of the tolerance goes to the interior-point
// method, which costs far more than the steps it would have taken.
constexpr int kMaxRefinement = 8;

double max_abs(const Eigen::VectorXd& v) { return v.size() > 0 ? v.lpNorm<Eigen::Infinity>() : 0.0; }

}  // namespace

ActiveSetSolver::ActiveSetSolver(const QpDimensions& dims) : dims_(dims), kkt_(dims) {
  const int n = dims.num_variables, me = dims.num_equalities, mi = dims.num_inequalities;
  fixed_.setZero(n);
  row_active_.setZero(mi);
  for (Eigen::VectorXd* v :
       {&z_, &nu_lower_, &nu_upper_, &dz_, &dnu_, &rx_, &x_, &fixed_value_, &hz_, &stat_, &hz_iterate_, &aty_})
    v->setZero(n);
  for (Eigen::VectorXd* v : {&y_, &dy_}) v->setZero(me);
  for (Eigen::VectorXd* v : {&lambda_, &dlambda_}) v->setZero(mi);
  for (Eigen::VectorXd* v : {&rv_, &v_}) v->setZero(me + mi);
}

void ActiveSetSolver::cold_working_set() {
  // Variables with lower = upper were marked 2 by solve(); they stay.
  for (Eigen::Index i = 0; i < fixed_.size(); ++i)
    if (fixed_(i) != 2) fixed_(i) = 0;
  row_active_.setZero();
}

void ActiveSetSolver::guess_working_set(const QpProblem& p, const QpSolution& guess, double infinity) {
  // As at any primal-dual solution: active where the multiplier exceeds the slack.
  for (Eigen::Index i = 0; i < fixed_.size(); ++i) {
    if (fixed_(i) == 2) continue;
    const bool lower = p.lower(i) > -infinity && guess.bound_lower(i) > guess.z(i) - p.lower(i);
    const bool upper = p.upper(i) < infinity && guess.bound_upper(i) > p.upper(i) - guess.z(i);
    fixed_(i) = 0;
    if (lower && (!upper || guess.bound_lower(i) >= guess.bound_upper(i))) fixed_(i) = -1;
    else if (upper) fixed_(i) = 1;
  }
  for (Eigen::Index j = 0; j < row_active_.size(); ++j)
    row_active_(j) = guess.lambda(j) > p.d(j) - p.C.row(j).dot(guess.z) ? 1 : 0;
}

bool ActiveSetSolver::factor(const QpProblem& problem, QpSummary& summary, bool after_change) {
  ++summary.factorizations;
  return kkt_.factor(problem, fixed_, row_active_, after_change);
}

void ActiveSetSolver::stationarity(const QpProblem& p, const Eigen::VectorXd& z, const Eigen::VectorXd& y,
                                   const Eigen::VectorXd& lambda, Eigen::VectorXd& out) {
  kkt_.multiply_hessian(p, z, out);
  if (dims_.num_equalities > 0) kkt_.transposed_equalities(p, y, out, true);
  if (dims_.num_inequalities > 0) out.noalias() += p.C.transpose() * lambda;
}

void ActiveSetSolver::update_iterate_products(const QpProblem& p) {
  if (products_current_) return;
  kkt_.multiply_hessian(p, z_, hz_iterate_);
  if (dims_.num_equalities > 0) kkt_.transposed_equalities(p, y_, aty_, false);
  products_current_ = true;
}

void ActiveSetSolver::iterate_stationarity(const QpProblem& p, Eigen::VectorXd& out) {
  const int me = dims_.num_equalities, mi = dims_.num_inequalities;
  update_iterate_products(p);
  // (Hz + Aᵀy, then + Cᵀλ: the sums of stationarity(), in its order.)
  if (me > 0) out = hz_iterate_ + aty_;
  else out = hz_iterate_;
  if (mi > 0) out.noalias() += p.C.transpose() * lambda_;
}

void ActiveSetSolver::solve_working_set(const QpProblem& p) {
  const int me = dims_.num_equalities, mi = dims_.num_inequalities;
  for (Eigen::Index i = 0; i < fixed_.size(); ++i)
    fixed_value_(i) = fixed_(i) == 0 ? 0.0 : (fixed_(i) == 1 ? p.upper(i) : p.lower(i));
  // The fixed part moves to the right-hand side; the free part is solved for.
  // With nothing fixed both products are +0 exactly (a sum of ±0 onto +0),
  // so they are skipped (most of an MPC's QPs have no bound active).
  const bool any_fixed = (fixed_.array() != 0).any();
  if (any_fixed) kkt_.multiply_hessian(p, fixed_value_, hz_);
  else hz_.setZero();
  rx_ = -(p.g + hz_);
  if (me > 0) {
    if (any_fixed) kkt_.multiply_equalities(p, fixed_value_, rv_.head(me));
    else rv_.head(me).setZero();
    rv_.head(me) = p.b - rv_.head(me);
  }
  for (int j = 0; j < mi; ++j) rv_(me + j) = row_active_(j) ? p.d(j) - p.C.row(j).dot(fixed_value_) : 0.0;
  for (Eigen::Index i = 0; i < fixed_.size(); ++i)
    if (fixed_(i) != 0) rx_(i) = 0.0;
  kkt_.solve(rx_, rv_, x_, v_);
  z_ = x_ + fixed_value_;
  y_ = v_.head(me);
  for (int j = 0; j < mi; ++j) lambda_(j) = row_active_(j) ? v_(me + j) : 0.0;
  iterate_moved();
  recover_bound_multipliers(p);
}

void ActiveSetSolver::recover_bound_multipliers(const QpProblem& p) {
  iterate_stationarity(p, stat_);
  stat_ += p.g;
  // A fixed variable's bound multiplier is what its stationarity row leaves.
  for (Eigen::Index i = 0; i < fixed_.size(); ++i) {
    const int f = fixed_(i);
    nu_lower_(i) = f == -1 ? stat_(i) : (f == 2 ? std::max(stat_(i), 0.0) : 0.0);
    nu_upper_(i) = f == 1 ? -stat_(i) : (f == 2 ? std::max(-stat_(i), 0.0) : 0.0);
  }
}

ActiveSetSolver::Constraint ActiveSetSolver::most_negative(double threshold) const {
  Constraint worst;
  double lowest = -threshold;
  for (Eigen::Index j = 0; j < row_active_.size(); ++j)
    if (row_active_(j) && lambda_(j) < lowest) lowest = lambda_(j), worst = {Kind::Row, static_cast<int>(j)};
  for (Eigen::Index i = 0; i < fixed_.size(); ++i) {
    if (fixed_(i) == -1 && nu_lower_(i) < lowest) lowest = nu_lower_(i), worst = {Kind::Lower, static_cast<int>(i)};
    if (fixed_(i) == 1 && nu_upper_(i) < lowest) lowest = nu_upper_(i), worst = {Kind::Upper, static_cast<int>(i)};
  }
  return worst;
}

double ActiveSetSolver::violation(const QpProblem& p, Constraint c) const {
  switch (c.kind) {
    case Kind::Row: return p.C.row(c.index).dot(z_) - p.d(c.index);
    case Kind::Lower: return p.lower(c.index) - z_(c.index);
    case Kind::Upper: return z_(c.index) - p.upper(c.index);
  }
  return 0.0;
}

ActiveSetSolver::Constraint ActiveSetSolver::most_violated(const QpProblem& p, double infinity,
                                                           double tolerance) const {
  Constraint worst;
  double largest = tolerance;
  auto consider = [&](Constraint c, double rhs) {
    const double scaled = violation(p, c) / std::max(1.0, std::abs(rhs));
    if (scaled > largest) largest = scaled, worst = c;
  };
  for (Eigen::Index j = 0; j < row_active_.size(); ++j)
    if (!row_active_(j)) consider({Kind::Row, static_cast<int>(j)}, p.d(j));
  for (Eigen::Index i = 0; i < fixed_.size(); ++i) {
    if (fixed_(i) != 0) continue;
    if (p.lower(i) > -infinity) consider({Kind::Lower, static_cast<int>(i)}, p.lower(i));
    if (p.upper(i) < infinity) consider({Kind::Upper, static_cast<int>(i)}, p.upper(i));
  }
  return worst;
}

double ActiveSetSolver::direction(const QpProblem& p, Constraint c) {
  const int me = dims_.num_equalities, mi = dims_.num_inequalities;
  // The KKT system on W with right-hand side −n_p (n_p: p's outward normal).
  rx_.setZero();
  if (c.kind == Kind::Row) rx_ = -p.C.row(c.index).transpose();
  else rx_(c.index) = c.kind == Kind::Lower ? 1.0 : -1.0;
  for (Eigen::Index i = 0; i < fixed_.size(); ++i)
    if (fixed_(i) != 0) rx_(i) = 0.0;
  rv_.setZero();
  reference_ = kkt_.solve(rx_, rv_, dz_, v_);
  dy_ = v_.head(me);
  for (int j = 0; j < mi; ++j) dlambda_(j) = row_active_(j) ? v_(me + j) : 0.0;
  stationarity(p, dz_, dy_, dlambda_, dnu_);
  if (c.kind == Kind::Row) {
    dnu_ += p.C.row(c.index).transpose();
    return -p.C.row(c.index).dot(dz_);
  }
  dnu_(c.index) += c.kind == Kind::Lower ? -1.0 : 1.0;
  return c.kind == Kind::Lower ? dz_(c.index) : -dz_(c.index);
}

void ActiveSetSolver::set_active(Constraint c, bool active) {
  switch (c.kind) {
    case Kind::Row:
      row_active_(c.index) = active ? 1 : 0;
      if (!active) lambda_(c.index) = 0.0;
      break;
    case Kind::Lower:
    case Kind::Upper:
      fixed_(c.index) = active ? (c.kind == Kind::Lower ? -1 : 1) : 0;
      if (!active) nu_lower_(c.index) = nu_upper_(c.index) = 0.0;
      break;
  }
}

QpSummary ActiveSetSolver::solve(const QpOptions& options, const QpProblem& problem, QpSolution* solution) {
  const auto start = std::chrono::steady_clock::now();
  QpSummary summary;
  summary.block_structure = !dims_.block_sizes.empty();
  auto finish = [&](QpStatus status, const char* message) {
    summary.status = status;
    summary.message = message;
    summary.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
  };
  const int n = dims_.num_variables, me = dims_.num_equalities, mi = dims_.num_inequalities;
  if (check_dimensions(problem) != nullptr || problem.num_variables() != n || problem.num_equalities() != me ||
      problem.num_inequalities() != mi || solution == nullptr || solution->z.size() != n ||
      solution->y.size() != me || solution->lambda.size() != mi)
    return finish(QpStatus::InvalidInput, "problem or solution sizes differ from the solver's dimensions");
  if (options.validate_input)
    if (const char* why = validate(problem)) return finish(QpStatus::InvalidInput, why);
  QpSolution& s = *solution;
  const double infinity = options.infinity;
  for (int i = 0; i < n; ++i) {
    if (problem.lower(i) > problem.upper(i)) {
      // Certificate: ν_l = ν_u = 1 on that variable (−1 + 1 = 0, −l + u < 0).
      s.resize(dims_);
      s.bound_lower(i) = s.bound_upper(i) = 1.0;
      return finish(QpStatus::Infeasible, "a lower bound exceeds its upper bound");
    }
    fixed_(i) = problem.lower(i) == problem.upper(i) && std::abs(problem.lower(i)) < infinity ? 2 : 0;
  }
  cold_working_set();
  iterate_moved();
  const bool warm = options.warm_start == WarmStart::PrimalDual && s.z.allFinite() && s.y.allFinite() &&
                    s.lambda.allFinite() && s.bound_lower.allFinite() && s.bound_upper.allFinite();
  summary.warm_started = warm;
  if (warm) guess_working_set(problem, s, infinity);
  if (!factor(problem, summary)) {
    cold_working_set();
    if (!warm || !factor(problem, summary))
      return finish(QpStatus::NumericalError,
                    "singular working set: H not positive definite on the free variables, or dependent equalities");
  }
  solve_working_set(problem);

  const double negative = options.tol_dual * std::max(1.0, max_abs(problem.g));
  const char* const singular = "singular working set after a change (H not positive definite?)";
  auto change = [&]() {
    ++summary.iterations;
    return factor(problem, summary, true);
  };
  for (;;) {
    if (summary.iterations >= options.max_iterations) {
      write_solution(s);
      return finish(QpStatus::MaxIterations, "working-set change cap reached");
    }
    // A guessed constraint that pulls the wrong way leaves (warm starts only:
    // the dual steps below keep every multiplier ≥ 0).
    const Constraint wrong = most_negative(negative);
    if (wrong.index >= 0) {
      set_active(wrong, false);
      if (!change()) return finish(QpStatus::NumericalError, singular);
      solve_working_set(problem);
      continue;
    }
    const Constraint p = most_violated(problem, infinity, options.tol_primal);
    if (p.index < 0) break;
    // Goldfarb–Idnani: raise p's multiplier until p holds (full step) or a
    // multiplier of W reaches zero (partial step: that constraint leaves W).
    for (;;) {
      const double curvature = direction(problem, p);
      const bool dependent = !(curvature > kDependent * reference_);
      double t2 = std::numeric_limits<double>::infinity();
      Constraint blocking;
      auto block = [&](Constraint c, double value, double rate) {
        if (rate < 0.0 && std::max(value, 0.0) / -rate < t2) t2 = std::max(value, 0.0) / -rate, blocking = c;
      };
      for (int j = 0; j < mi; ++j)
        if (row_active_(j)) block({Kind::Row, j}, lambda_(j), dlambda_(j));
      for (int i = 0; i < n; ++i) {
        if (fixed_(i) == -1) block({Kind::Lower, i}, nu_lower_(i), dnu_(i));
        if (fixed_(i) == 1) block({Kind::Upper, i}, nu_upper_(i), -dnu_(i));
      }
      if (dependent && blocking.index < 0) {
        if (write_certificate(problem, p, s)) return finish(QpStatus::Infeasible, "infeasible (Farkas certificate)");
        write_solution(s);
        return finish(QpStatus::NumericalError, "a violated constraint depends on the working set (degenerate)");
      }
      const double t1 = dependent ? std::numeric_limits<double>::infinity() : violation(problem, p) / curvature;
      const double t = std::min(t1, t2);
      if (!dependent) z_ += t * dz_;
      y_ += t * dy_;
      iterate_moved();
      for (int j = 0; j < mi; ++j)
        if (row_active_(j)) lambda_(j) += t * dlambda_(j);
      for (int i = 0; i < n; ++i) {
        if (fixed_(i) == -1) nu_lower_(i) += t * dnu_(i);
        if (fixed_(i) == 1) nu_upper_(i) -= t * dnu_(i);
      }
      if (t1 <= t2) {
        set_active(p, true);
        if (!change()) return finish(QpStatus::NumericalError, singular);
        solve_working_set(problem);  // exact again: no drift from the steps
        break;
      }
      set_active(blocking, false);
      if (!change()) return finish(QpStatus::NumericalError, singular);
      if (summary.iterations >= options.max_iterations) break;
    }
  }
  // The range-space solve loses digits when H is ill-conditioned on the free
  // variables (the SQP's eigenvalue floor allows 1e8): a few Newton
  // corrections on the working set recover them while they pay.
  measure(problem, summary);
  for (int step = 0; step < kMaxRefinement; ++step) {
    if (summary.primal_residual <= options.tol_primal && summary.dual_residual <= options.tol_dual) break;
    const double before = std::max(summary.primal_residual, summary.dual_residual);
    refine(problem);
    ++summary.refinement_steps;
    measure(problem, summary);
    if (!(std::max(summary.primal_residual, summary.dual_residual) < 0.5 * before)) break;
  }
  write_solution(s);
  if (summary.primal_residual <= options.tol_primal && summary.dual_residual <= options.tol_dual &&
      summary.gap <= options.tol_gap)
    return finish(QpStatus::Solved, "optimal working set");
  if (summary.primal_residual <= options.tol_reduced && summary.dual_residual <= options.tol_reduced &&
      summary.gap <= options.tol_reduced)
    return finish(QpStatus::SolvedInaccurate, "optimal working set, residuals above tolerance (ill-conditioned)");
  return finish(QpStatus::NumericalError, "working-set solution inaccurate (ill-conditioned)");
}

void ActiveSetSolver::refine(const QpProblem& p) {
  // One Newton correction on the same working set: the residual of its
  // equations, solved with the factorization at hand.
  const int me = dims_.num_equalities, mi = dims_.num_inequalities;
  iterate_stationarity(p, rx_);
  rx_ = -(rx_ + p.g);
  for (Eigen::Index i = 0; i < fixed_.size(); ++i)
    if (fixed_(i) != 0) rx_(i) = 0.0;
  if (me > 0) {
    kkt_.multiply_equalities(p, z_, rv_.head(me));
    rv_.head(me) = p.b - rv_.head(me);
  }
  for (int j = 0; j < mi; ++j) rv_(me + j) = row_active_(j) ? p.d(j) - p.C.row(j).dot(z_) : 0.0;
  kkt_.solve(rx_, rv_, x_, v_);
  z_ += x_;
  y_ += v_.head(me);
  for (int j = 0; j < mi; ++j)
    if (row_active_(j)) lambda_(j) += v_(me + j);
  iterate_moved();
  recover_bound_multipliers(p);
}

void ActiveSetSolver::measure(const QpProblem& p, QpSummary& summary) {
  // QpSummary's definitions, at (z, y, λ, ν) with the multipliers clipped at 0.
  const int me = dims_.num_equalities, mi = dims_.num_inequalities;
  update_iterate_products(p);
  const Eigen::VectorXd& hz = hz_iterate_;
  double primal = 0.0, gap = 0.0;
  if (me > 0) {
    kkt_.multiply_equalities(p, z_, rv_.head(me));
    const double scale = std::max({1.0, max_abs(p.b), rv_.head(me).lpNorm<Eigen::Infinity>()});
    primal = (rv_.head(me) - p.b).lpNorm<Eigen::Infinity>() / scale;
  }
  for (int j = 0; j < mi; ++j) {
    const double cz = p.C.row(j).dot(z_);
    primal = std::max(primal, std::max(cz - p.d(j), 0.0) / std::max({1.0, std::abs(p.d(j)), std::abs(cz)}));
    gap += std::max(lambda_(j), 0.0) * std::abs(p.d(j) - cz);
  }
  for (Eigen::Index i = 0; i < fixed_.size(); ++i) {
    // (An absent bound, at ±infinity or ±1e20, is never violated here.)
    primal = std::max(primal, std::max(p.lower(i) - z_(i), 0.0) / std::max(1.0, std::abs(p.lower(i))));
    primal = std::max(primal, std::max(z_(i) - p.upper(i), 0.0) / std::max(1.0, std::abs(p.upper(i))));
    // Only a fixed variable's own bounds carry a multiplier (the other
    // side may be infinite).
    if (fixed_(i) == -1 || fixed_(i) == 2) gap += std::max(nu_lower_(i), 0.0) * std::abs(z_(i) - p.lower(i));
    if (fixed_(i) == 1 || fixed_(i) == 2) gap += std::max(nu_upper_(i), 0.0) * std::abs(p.upper(i) - z_(i));
  }
  // Dual: stat_ = Hz + g + Aᵀy + Cᵀλ⁺ − ν_l⁺ + ν_u⁺, scaled by its parts.
  double scale = std::max({1.0, max_abs(p.g), max_abs(hz)});
  x_.setZero();
  if (me > 0) {
    x_ = aty_;
    scale = std::max(scale, max_abs(x_));
  }
  dlambda_ = lambda_.cwiseMax(0.0);  // a free buffer here: no direction is pending
  stat_ = hz + p.g + x_;
  x_.setZero();
  if (mi > 0) x_.noalias() = p.C.transpose() * dlambda_;
  x_ += nu_upper_.cwiseMax(0.0) - nu_lower_.cwiseMax(0.0);
  scale = std::max(scale, max_abs(x_));
  stat_ += x_;
  const double objective = 0.5 * z_.dot(hz) + p.g.dot(z_);
  summary.primal_residual = primal;
  summary.dual_residual = max_abs(stat_) / scale;
  summary.gap = gap / std::max(1.0, std::abs(objective));
  summary.objective = objective;
}

void ActiveSetSolver::write_solution(QpSolution& s) const {
  s.z = z_;
  s.y = y_;
  s.lambda = lambda_.cwiseMax(0.0);
  s.bound_lower = nu_lower_.cwiseMax(0.0);
  s.bound_upper = nu_upper_.cwiseMax(0.0);
}

bool ActiveSetSolver::write_certificate(const QpProblem& p, Constraint c, QpSolution& s) {
  // n_p + Σ_W du_k n_k = 0 with du ≥ 0 on W's inequalities (no blocking),
  // and Σ h = h_p + Σ du_k h_k = h_p − n_pᵀz < 0 (W holds at z, p is
  // violated): a Farkas certificate in QpSolution's convention.
  const int mi = dims_.num_inequalities;
  s.z = z_;
  s.y = dy_;
  for (int j = 0; j < mi; ++j) s.lambda(j) = row_active_(j) ? std::max(dlambda_(j), 0.0) : 0.0;
  for (Eigen::Index i = 0; i < fixed_.size(); ++i) {
    const int f = fixed_(i);
    s.bound_lower(i) = (f == -1 || f == 2) ? std::max(dnu_(i), 0.0) : 0.0;
    s.bound_upper(i) = (f == 1 || f == 2) ? std::max(-dnu_(i), 0.0) : 0.0;
  }
  if (c.kind == Kind::Row) s.lambda(c.index) = 1.0;
  else if (c.kind == Kind::Lower) s.bound_lower(c.index) = 1.0;
  else s.bound_upper(c.index) = 1.0;
  double rhs = p.b.dot(s.y) + p.d.dot(s.lambda);
  for (Eigen::Index i = 0; i < fixed_.size(); ++i) {
    if (s.bound_lower(i) > 0.0) rhs -= p.lower(i) * s.bound_lower(i);
    if (s.bound_upper(i) > 0.0) rhs += p.upper(i) * s.bound_upper(i);
  }
  if (!(rhs < 0.0)) return false;
  const double norm = std::max({max_abs(s.y), max_abs(s.lambda), max_abs(s.bound_lower), max_abs(s.bound_upper)});
  s.y /= norm;
  s.lambda /= norm;
  s.bound_lower /= norm;
  s.bound_upper /= norm;
  return true;
}

}  // namespace hps::qp
