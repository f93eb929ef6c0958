#pragma once
// Primal-dual interior-point QP solver (homogeneous self-dual embedding,
// Mehrotra predictor-corrector) for the SQP subproblems of the MPC.

#include "hps/qp/inequality_rows.hpp"
#include "hps/qp/kkt_system.hpp"
#include "hps/qp/qp_options.hpp"
#include "hps/qp/qp_problem.hpp"
#include "hps/qp/qp_solution.hpp"
#include "hps/qp/qp_summary.hpp"

#include <Eigen/Core>

#include <chrono>

namespace hps::qp {

/// Solves QpProblem instances of one shape (QpDimensions) repeatedly.
///
/// Method. All one-sided constraints are stacked as G z + s = h, s ≥ 0
/// (general rows, then finite lower bounds, then finite upper bounds; a
/// bound is never a matrix row). The homogeneous self-dual embedding
/// (unknowns z, y, w, s and the scalars τ, κ) is solved by Mehrotra's
/// predictor-corrector method; τ → 0 with κ > 0 signals infeasibility,
/// which is then confirmed by a certificate (see QpSolution). Each
/// iteration factors one KKT matrix (KktSystem: block Schur complement when
/// the problem gives block sizes, dense LDLᵀ otherwise) and solves it three
/// times.
///
/// Memory. The constructor sizes every buffer; solve() allocates nothing.
/// One solver per thread.
class InteriorPointSolver {
 public:
  explicit InteriorPointSolver(const QpDimensions& dims);

  const QpDimensions& dimensions() const { return dims_; }

  /// Solves the problem; writes the result into *solution, which must be
  /// sized for the dimensions (QpSolution(dims)). With options.warm_start
  /// other than None, *solution is also read as the initial guess.
  QpSummary solve(const QpOptions& options, const QpProblem& problem, QpSolution* solution);

 private:
  // An iterate of the homogeneous embedding (as HPIPM's qp_sol): primal x,
  // equality multipliers y, inequality multipliers w and slacks s of the
  // stacked rows, and the embedding's τ and κ.
  struct Iterate {
    Eigen::VectorXd x, y, w, s;
    double tau = 1.0, kappa = 1.0;
  };
  void compute_residuals(const QpProblem& problem);
  bool cold_start(const QpProblem& problem, const QpOptions& options, QpSummary& summary,
                  bool keep_primal);
  void warm_start(const QpProblem& problem, const QpOptions& options, const QpSolution& guess);
  bool factor(const QpProblem& problem, const QpOptions& options, QpSummary& summary);
  // Newton direction for complementarity residuals ds_comp_ (vector) and
  // dk_comp (scalar) and linear residual factor eta (1 or 1 − σ).
  void direction(const QpProblem& problem, QpSummary& summary, double eta, double dk_comp,
                 int refinement);
  double tau_coupling(const QpProblem& problem, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                      const Eigen::VectorXd& w) const;
  QpSummary finish(QpSummary& summary, QpStatus status, const char* message,
                   const QpProblem& problem, QpSolution& solution,
                   std::chrono::steady_clock::time_point start) const;
  double step_to_boundary() const;
  void write_solution(const QpProblem& problem, QpSolution& solution) const;
  void measure(const QpProblem& problem, QpSummary& summary) const;

  QpDimensions dims_;
  detail::InequalityRows rows_;
  detail::KktSystem kkt_;
  bool use_blocks_ = false;
  int p_ = 0;  // number of stacked inequality rows in this solve

  // The iterate, and the best one so far (what a stalled or capped run
  // returns).
  Iterate it_, best_;
  // Data and products.
  Eigen::VectorXd h_, hx_, aty_, gtw_, ax_, gx_;
  double xhx_ = 0.0;
  // Residuals.
  Eigen::VectorXd rx_, ry_, rw_;
  double rtau_ = 0.0, mu_ = 0.0;
  // KKT solutions: 1 for the τ column, 2 for the residual right-hand side.
  Eigen::VectorXd x1_, y1_, w1_, x2_, y2_, w2_;
  Eigen::VectorXd bx_, by_, bw_;  // right-hand sides
  Eigen::VectorXd D_;
  // Directions.
  Eigen::VectorXd dx_, dy_, dw_, ds_, ds_comp_, ds_aff_, dw_aff_;
  double dtau_ = 0.0, dkappa_ = 0.0;
  double den_ = 0.0;  // τ-equation coefficient, fixed per factorization
  double rho_ = 0.0;
};

}  // namespace hps::qp
