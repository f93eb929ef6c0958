#pragma once
// QPs with the shape of the MPC's SQP subproblems (LGL collocation of a
// linearized model), for tests and benchmarks. Header-only so that the
// benchmark in bench/ can use it too.

#include "hps/qp/qp_problem.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace hps::qp::testing {

/// Legendre–Gauss–Lobatto nodes (ascending) and differentiation matrix.
struct Lgl {
  Eigen::VectorXd nodes, weights;
  Eigen::MatrixXd D;
};

inline Lgl lgl(int points) {
  const int N = points - 1;  // polynomial degree
  Eigen::VectorXd x(points), xold(points);
  for (int i = 0; i < points; ++i) x[i] = -std::cos(std::numbers::pi * i / N);
  Eigen::MatrixXd P(points, points);
  for (int it = 0; it < 100; ++it) {
    xold = x;
    P.col(0).setOnes();
    P.col(1) = x;
    for (int k = 2; k <= N; ++k)
      P.col(k) = ((2.0 * k - 1) * x.cwiseProduct(P.col(k - 1)) - (k - 1.0) * P.col(k - 2)) / k;
    x = xold - (x.cwiseProduct(P.col(N)) - P.col(N - 1)).cwiseQuotient((N + 1.0) * P.col(N));
    if ((x - xold).lpNorm<Eigen::Infinity>() < 1e-15) break;
  }
  Lgl out;
  out.nodes = x;
  out.weights = (2.0 / (N * (N + 1.0))) * P.col(N).cwiseAbs2().cwiseInverse();
  out.D.setZero(points, points);
  for (int i = 0; i < points; ++i)
    for (int j = 0; j < points; ++j)
      if (i != j) out.D(i, j) = P(i, N) / (P(j, N) * (x[i] - x[j]));
  out.D(0, 0) = -N * (N + 1.0) / 4.0;
  out.D(N, N) = N * (N + 1.0) / 4.0;
  return out;
}

/// A linearized model in scaled coordinates with the MPC's settings.
struct MpcCase {
  int nx = 2, nu = 2, points = 10;
  double horizon = 0.25;
  Eigen::MatrixXd Ac, Bc, Q, R, P;   // original units
  Eigen::VectorXd x_scale, u_scale;  // characteristic sizes
  Eigen::VectorXd x_max, u_max;      // symmetric boxes
  Eigen::VectorXd x0;
  double level = 10.0;               // terminal level a
};

/// Scenario 1 of docs/scenarios.md (the CSTR) at the nominal parameters.
inline MpcCase cstr_case() {
  MpcCase c;
  c.nx = 2, c.nu = 2, c.points = 10, c.horizon = 0.25;
  c.Ac.resize(2, 2);
  c.Ac << -1.74409, -0.027299, 148.817, 4.45975;
  c.Bc = Eigen::Vector2d(1.0, 2.51046).asDiagonal();
  c.Q = Eigen::Matrix2d::Identity();
  c.R = 0.1 * Eigen::Matrix2d::Identity();
  c.P.resize(2, 2);
  c.P << 24.6647, 2.23009, 2.23009, 0.483992;
  c.x_scale = Eigen::Vector2d(0.3, 10.0);
  c.u_scale = Eigen::Vector2d(1.0, 92.0);
  c.x_max = Eigen::Vector2d(1.0, 100.0);
  c.u_max = Eigen::Vector2d(1.0, 92.0);
  c.x0 = Eigen::Vector2d(0.27, 5.0);
  c.level = 10.0;
  return c;
}

/// Scenario 2 of docs/scenarios.md (Van der Pol), linearized at the origin.
inline MpcCase vdp_case() {
  MpcCase c;
  c.nx = 2, c.nu = 1, c.points = 4, c.horizon = 0.6;
  c.Ac.resize(2, 2);
  c.Ac << 0.0, 1.0, -1.0, 1.0;
  c.Bc = Eigen::Vector2d(0.0, 1.0);
  c.Q = 1000.0 * Eigen::Matrix2d::Identity();
  c.R = 1e-4 * Eigen::MatrixXd::Identity(1, 1);
  c.P.resize(2, 2);
  c.P << 2500.0, 500.0, 500.0, 500.0;
  c.x_scale = Eigen::Vector2d(3.0, 3.0);
  c.u_scale = Eigen::VectorXd::Constant(1, 100.0);
  c.x_max = Eigen::Vector2d(100.0, 100.0);
  c.u_max = Eigen::VectorXd::Constant(1, 100.0);
  c.x0 = Eigen::Vector2d(3.0, 3.0);
  c.level = 10.0;
  return c;
}

/// The SQP subproblem in the scaled step variables: variables
/// [U_0, X_1, U_1, ..., X_{N−1}, U_{N−1}], blocks [nu, nx+nu, ...], one
/// defect per node, the linearized terminal constraint (Vf − a)/a ≤ 0.
/// `perturbation` > 0 varies the Jacobians per node, adds PSD curvature
/// within blocks and a gradient, the way a nonlinear model's SQP
/// iterates do; 0 gives the linear-quadratic MPC problem at x(0).
template <class Rng>
QpProblem mpc_qp(const MpcCase& c, Rng& rng, double perturbation = 0.0) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const int nx = c.nx, nu = c.nu, N = c.points, nb = nx + nu;
  const int n = nu + (N - 1) * nb, me = N * nx;
  const Lgl rule = lgl(N);
  const double h = c.horizon / 2.0;
  const Eigen::MatrixXd Sx = c.x_scale.asDiagonal(), Su = c.u_scale.asDiagonal();
  const Eigen::MatrixXd Sx_inv = c.x_scale.cwiseInverse().asDiagonal();
  const Eigen::VectorXd x0 = Sx_inv * c.x0;

  QpDimensions dims{n, me, 1, {}};
  dims.block_sizes.push_back(nu);
  for (int k = 1; k < N; ++k) dims.block_sizes.push_back(nb);
  QpProblem qp(dims);
  auto x_col = [&](int k) { return nu + (k - 1) * nb; };  // first column of X_k, k ≥ 1
  auto u_col = [&](int k) { return k == 0 ? 0 : nu + (k - 1) * nb + nx; };

  for (int k = 0; k < N; ++k) {
    Eigen::MatrixXd Ak = Sx_inv * c.Ac * Sx, Bk = Sx_inv * c.Bc * Su;
    if (perturbation > 0.0) {
      for (int i = 0; i < Ak.size(); ++i) Ak(i) *= 1.0 + perturbation * normal(rng);
      for (int i = 0; i < Bk.size(); ++i) Bk(i) *= 1.0 + perturbation * normal(rng);
    }
    const int row = k * nx;
    for (int j = 1; j < N; ++j)
      qp.A.block(row, x_col(j), nx, nx) += rule.D(k, j) * Eigen::MatrixXd::Identity(nx, nx);
    if (k > 0) qp.A.block(row, x_col(k), nx, nx) -= h * Ak;
    qp.A.block(row, u_col(k), nx, nu) = -h * Bk;
    qp.b.segment(row, nx) = -rule.D(k, 0) * x0;
    if (k == 0) qp.b.segment(row, nx) += h * Ak * x0;
  }
  const Eigen::MatrixXd Qs = Sx * c.Q * Sx, Rs = Su * c.R * Su, Ps = Sx * c.P * Sx;
  for (int k = 0; k < N; ++k) {
    const double weight = h * rule.weights[k];
    qp.H.block(u_col(k), u_col(k), nu, nu) += weight * Rs;
    if (k > 0) qp.H.block(x_col(k), x_col(k), nx, nx) += weight * Qs;
  }
  qp.H.block(x_col(N - 1), x_col(N - 1), nx, nx) += Ps;
  if (perturbation > 0.0) {
    int offset = 0;
    for (const int size : dims.block_sizes) {
      Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(size, size, [&] { return normal(rng); });
      auto block = qp.H.block(offset, offset, size, size);
      const double scale = block.diagonal().mean();
      block += perturbation * scale * M * M.transpose() / size;
      offset += size;
    }
    for (int i = 0; i < n; ++i) qp.g[i] = perturbation * normal(rng) * std::sqrt(qp.H(i, i));
  }
  for (int k = 1; k < N; ++k) {
    qp.lower.segment(x_col(k), nx) = -c.x_max.cwiseQuotient(c.x_scale);
    qp.upper.segment(x_col(k), nx) = c.x_max.cwiseQuotient(c.x_scale);
  }
  for (int k = 0; k < N; ++k) {
    qp.lower.segment(u_col(k), nu) = -c.u_max.cwiseQuotient(c.u_scale);
    qp.upper.segment(u_col(k), nu) = c.u_max.cwiseQuotient(c.u_scale);
  }
  // Vf(X) ≤ a linearized at X̄ = x(0): (P X̄)ᵀX ≤ a + ½X̄ᵀPX̄, divided by a.
  const Eigen::VectorXd gradient = Ps * x0;
  qp.C.block(0, x_col(N - 1), 1, nx) = gradient.transpose() / c.level;
  qp.d[0] = (c.level + 0.5 * x0.dot(Ps * x0)) / c.level;
  return qp;
}

}  // namespace hps::qp::testing
