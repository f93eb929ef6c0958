#include "hps/chaos/sparse_regression.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/QR>

namespace hps::chaos {
namespace {

void check_inputs(const Eigen::MatrixXd& psi, const Eigen::MatrixXd& y) {
  if (psi.rows() != y.rows()) {
    throw std::invalid_argument("select_terms: psi has " + std::to_string(psi.rows()) + " rows, y " +
                                std::to_string(y.rows()));
  }
  if (psi.rows() < 3) throw std::invalid_argument("select_terms: expected at least 3 runs");
  if (psi.cols() < 1 || y.cols() < 1) throw std::invalid_argument("select_terms: expected a candidate and an output");
  if (!psi.allFinite() || !y.allFinite()) throw std::invalid_argument("select_terms: a value is not finite");
}

// A candidate whose part orthogonal to the chosen terms is below this share
// of its own norm is (numerically) in their span: choosing it would make the
// fit ill-conditioned for no gain.
constexpr double kDependence = 1e-8;

}  // namespace

SparseSelection select_terms(const Eigen::MatrixXd& psi, const Eigen::MatrixXd& y,
                             const SparseRegressionOptions& options) {
  check_inputs(psi, y);
  const Eigen::Index n = psi.rows(), candidates = psi.cols();
  const int cap = options.max_terms > 0 ? options.max_terms : static_cast<int>(n / 2);
  const int max_terms = static_cast<int>(std::min<Eigen::Index>({static_cast<Eigen::Index>(cap), candidates, n - 2}));

  // The working state: the orthonormal basis q of the chosen terms, the
  // outputs' part orthogonal to it (the residual E), and the candidates'
  // correlations with it, C = Ψ̃ᵀ E, and their squared orthogonal norms, kept
  // by rank-one updates. The candidates' orthogonal parts Ψ̃ themselves are
  // never formed: a new direction v is orthogonal to the chosen terms, so
  // vᵀΨ̃ = vᵀΨ, and one product with Ψ per step updates C and the norms.
  Eigen::MatrixXd residual = y;
  Eigen::MatrixXd q(n, max_terms);
  Eigen::VectorXd hat = Eigen::VectorXd::Zero(n);  // diag of q qᵀ
  Eigen::MatrixXd r_inverse = Eigen::MatrixXd::Zero(max_terms, max_terms);
  double trace_gram_inverse = 0.0;  // tr((ΨₐᵀΨₐ)⁻¹) = ‖R⁻¹‖²
  const Eigen::VectorXd original_norms = psi.colwise().squaredNorm().transpose();
  std::vector<bool> chosen(static_cast<std::size_t>(candidates), false);

  const double total_variance = (y.rowwise() - y.colwise().mean()).squaredNorm();
  SparseSelection out;
  int since_best = 0;
  Eigen::MatrixXd correlation;  // P × K, formed after the constant is in
  Eigen::VectorXd norms;

  for (int m = 0; m < max_terms; ++m) {
    int pick = -1;
    if (m == 0) {
      pick = 0;
    } else {
      double best = 0.0;
      for (Eigen::Index j = 1; j < candidates; ++j) {
        if (chosen[static_cast<std::size_t>(j)] || !(norms(j) > kDependence * original_norms(j))) continue;
        const double score = correlation.row(j).squaredNorm() / norms(j);
        if (score > best) {
          best = score;
          pick = static_cast<int>(j);
        }
      }
      if (pick < 0) break;  // every candidate is chosen or in the span of the chosen
    }
    // The new direction, orthogonalized twice against q (classical
    // Gram–Schmidt loses orthogonality once the candidates are correlated).
    const Eigen::VectorXd column = psi.col(pick);
    Eigen::VectorXd r = q.leftCols(m).transpose() * column;
    Eigen::VectorXd v = column - q.leftCols(m) * r;
    const Eigen::VectorXd again = q.leftCols(m).transpose() * v;
    v -= q.leftCols(m) * again;
    r += again;
    const double rho = v.norm();
    if (!(rho > kDependence * std::sqrt(original_norms(pick)))) {
      if (m == 0) throw std::invalid_argument("select_terms: the constant column is zero");
      chosen[static_cast<std::size_t>(pick)] = true;
      --m;
      continue;
    }
    v /= rho;
    q.col(m) = v;
    // R gets the column (r, ρ); its inverse the column (−R⁻¹ r / ρ, 1 / ρ).
    if (m > 0) r_inverse.col(m).head(m) = -r_inverse.topLeftCorner(m, m) * r / rho;
    r_inverse(m, m) = 1.0 / rho;
    trace_gram_inverse += r_inverse.col(m).head(m + 1).squaredNorm();

    const Eigen::RowVectorXd a = v.transpose() * psi;
    const Eigen::RowVectorXd b = v.transpose() * residual;
    residual.noalias() -= v * b;
    hat += v.cwiseAbs2();
    if (m == 0) {
      // The candidates less their means, once, for exact first norms.
      Eigen::MatrixXd centred = psi;
      centred.noalias() -= v * a;
      correlation = centred.transpose() * residual;
      norms = centred.colwise().squaredNorm().transpose();
    } else {
      correlation.noalias() -= a.transpose() * b;
      norms -= a.transpose().cwiseAbs2();
    }
    chosen[static_cast<std::size_t>(pick)] = true;
    out.path.push_back(pick);

    const int size = m + 1;
    if (hat.maxCoeff() >= 1.0 - 1e-12) break;  // a run fitted exactly: its leave-one-out residual is undefined
    double loo = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) loo += residual.row(i).squaredNorm() / ((1.0 - hat(i)) * (1.0 - hat(i)));
    const double correction = static_cast<double>(n) / static_cast<double>(n - size) * (1.0 + trace_gram_inverse);
    const double error = total_variance > 0.0 ? correction * loo / total_variance : 0.0;
    out.loo_path.push_back(error);
    if (out.terms.empty() || error < out.loo_error) {
      out.loo_error = error;
      out.terms = out.path;
      since_best = 0;
    } else if (++since_best >= options.patience) {
      break;
    }
    if (total_variance == 0.0) break;  // constant outputs: the constant term is the fit
  }
  return out;
}

Eigen::MatrixXd least_squares(const Eigen::MatrixXd& psi, const std::vector<int>& terms, const Eigen::MatrixXd& y) {
  Eigen::MatrixXd a(psi.rows(), static_cast<Eigen::Index>(terms.size()));
  for (std::size_t k = 0; k < terms.size(); ++k) a.col(static_cast<Eigen::Index>(k)) = psi.col(terms[k]);
  return Eigen::HouseholderQR<Eigen::MatrixXd>(a).solve(y);
}

}  // namespace hps::chaos
