#pragma once
// Dual active-set QP solver (Goldfarb–Idnani), warm-started from a guessed
// working set: for a sequence of nearby QPs (the SQP's, the MPC's steps)
// whose active set rarely changes.

#include "hps/qp/qp_options.hpp"
#include "hps/qp/qp_problem.hpp"
#include "hps/qp/qp_solution.hpp"
#include "hps/qp/qp_summary.hpp"
#include "hps/qp/working_set_kkt.hpp"

#include <Eigen/Core>

namespace hps::qp {

/// Solves strictly convex QpProblem instances of one shape repeatedly.
///
/// Method (Goldfarb & Idnani's dual method). The iterate is always the
/// minimizer of the QP on a working set W (the equalities, variables fixed
/// at one bound, active C rows) with multipliers ≥ 0: dual feasible. Each
/// step picks the most violated constraint p outside W and moves z and the
/// multipliers along the direction that reduces p's violation while keeping
/// W's constraints active; a constraint of W whose multiplier reaches 0 on
/// the way leaves W (partial step), else p joins W (full step). The dual
/// objective grows with every step, so no working set repeats. Every change
/// of W refactors the working-set KKT system exactly (detail::WorkingSetKkt:
/// per-block Cholesky, Schur complement on the rows) — no updates, no
/// regularization — so the answer is the QP's exact KKT point up to
/// rounding, and a full step is followed by a fresh solve on the new W.
///
/// Warm start (options.warm_start == PrimalDual): W starts as the guess's
/// active set — a bound or C row whose multiplier exceeds its slack at the
/// guess's z, as at any primal-dual solution — and constraints whose
/// multiplier on it comes out negative leave it one by one (most negative
/// first) until the point is dual feasible. When the guessed set is right,
/// the solve is one factorization and one solve; each wrong constraint
/// costs one factorization. Otherwise (or when the guessed set is
/// singular) W starts from the equalities and the fixed variables.
///
/// Requirements and reports. H must be positive definite on the free
/// variables of every working set (the SQP's convexified H is): else
/// NumericalError. Dependent equality rows (with the fixed variables) are
/// NumericalError too — the interior-point solver regularizes them, this
/// method does not. A violated constraint that depends linearly on W with
/// no multiplier to give way proves infeasibility: Infeasible, with the
/// Farkas certificate of QpSolution. options.max_iterations caps the
/// working-set changes (MaxIterations). The tolerances are QpOptions'
/// (tol_primal for a violated constraint, the QpSummary measures at the
/// end). options.infinity marks absent bounds.
///
/// Memory: the constructor sizes everything; solve() allocates nothing.
class ActiveSetSolver {
 public:
  explicit ActiveSetSolver(const QpDimensions& dims);

  const QpDimensions& dimensions() const { return dims_; }

  /// Writes the result into *solution (sized for the dimensions); with
  /// options.warm_start == PrimalDual it is read as the guess first.
  /// summary.iterations counts working-set changes (0: the guess was right).
  QpSummary solve(const QpOptions& options, const QpProblem& problem, QpSolution* solution);

 private:
  // A constraint outside or inside the working set.
  enum class Kind { Row, Lower, Upper };
  struct Constraint {
    Kind kind = Kind::Row;
    int index = -1;
  };

  void guess_working_set(const QpProblem& problem, const QpSolution& guess, double infinity);
  void cold_working_set();
  // after_change: one working-set change since the last factor (may update).
  bool factor(const QpProblem& problem, QpSummary& summary, bool after_change = false);
  // z and all multipliers: the minimizer on the working set.
  void solve_working_set(const QpProblem& problem);
  // out = H z + Aᵀ y + Cᵀ λ at the iterate (z_, y_, λ_). H z and Aᵀ y are
  // kept for measure() and refine() until iterate_moved() says z_ or y_
  // changed: the end of most solves measures the point it just solved for.
  void iterate_stationarity(const QpProblem& problem, Eigen::VectorXd& out);
  void iterate_moved() { products_current_ = false; }
  // ν of the fixed variables from the stationarity rows at the iterate.
  void recover_bound_multipliers(const QpProblem& problem);
  void update_iterate_products(const QpProblem& problem);
  // Multipliers of the fixed variables from the stationarity rows of v.
  void stationarity(const QpProblem& problem, const Eigen::VectorXd& z, const Eigen::VectorXd& y,
                    const Eigen::VectorXd& lambda, Eigen::VectorXd& out);
  // The working-set inequality with the most negative multiplier below
  // −threshold, or index −1.
  Constraint most_negative(double threshold) const;
  // The most violated constraint outside W (scaled), or index −1.
  Constraint most_violated(const QpProblem& problem, double infinity, double tolerance) const;
  double violation(const QpProblem& problem, Constraint c) const;
  // dz, dy, dλ, dν for a unit increase of p's multiplier; returns the
  // curvature dzᵀHdz and sets reference_ to p's own ‖n_p‖² in K̃⁻¹.
  double direction(const QpProblem& problem, Constraint p);
  void set_active(Constraint c, bool active);
  void measure(const QpProblem& problem, QpSummary& summary);
  void refine(const QpProblem& problem);
  void write_solution(QpSolution& solution) const;
  bool write_certificate(const QpProblem& problem, Constraint p, QpSolution& solution);

  QpDimensions dims_;
  detail::WorkingSetKkt kkt_;
  // Per variable: 0 free, −1 fixed at its lower bound, +1 at its upper, 2
  // lower = upper (always fixed). Per C row: 1 active.
  Eigen::VectorXi fixed_, row_active_;
  Eigen::VectorXd z_, y_, lambda_, nu_lower_, nu_upper_;
  Eigen::VectorXd dz_, dy_, dlambda_, dnu_;  // dnu_: stationarity residual of the direction
  Eigen::VectorXd rx_, rv_, x_, v_, fixed_value_, hz_, stat_;
  Eigen::VectorXd hz_iterate_, aty_;  // H z_ and Aᵀ y_ (iterate_stationarity)
  bool products_current_ = false;
  double reference_ = 0.0;
};

}  // namespace hps::qp
