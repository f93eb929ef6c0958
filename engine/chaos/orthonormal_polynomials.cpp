#include "hps/chaos/orthonormal_polynomials.hpp"

#include <cmath>
#include <string>

#include "hps/chaos/detail/checks.hpp"

namespace hps::chaos {

// Closed forms from Gautschi, "Orthogonal Polynomials: Computation and
// Approximation" (2004), Table 1.1, rescaled to probability measures (which
// only changes b_0 to 1).
double recurrence_a(const Germ& g, int n) {
  switch (g.family) {
    case GermFamily::Hermite:
    case GermFamily::Legendre: return 0;
    case GermFamily::Laguerre: return 2.0 * n + g.alpha + 1;
    case GermFamily::Jacobi: {
      const double ab = g.alpha + g.beta;
      // n = 0 written in its cancelled form: the general one is 0/0 at α + β = 0.
      if (n == 0) return (g.beta - g.alpha) / (ab + 2);
      const double s = 2.0 * n + ab;
      return (g.beta * g.beta - g.alpha * g.alpha) / (s * (s + 2));
    }
  }
  return 0;
}

double recurrence_b(const Germ& g, int n) {
  if (n == 0) return 1;  // probability measure
  const double nn = n;
  switch (g.family) {
    case GermFamily::Hermite: return nn;
    case GermFamily::Legendre: return nn * nn / (4 * nn * nn - 1);
    case GermFamily::Laguerre: return nn * (nn + g.alpha);
    case GermFamily::Jacobi: {
      const double a = g.alpha, b = g.beta, ab = a + b;
      // n = 1 cancelled by hand: the general form is 0/0 at α + β = -1.
      if (n == 1) return 4 * (1 + a) * (1 + b) / ((2 + ab) * (2 + ab) * (3 + ab));
      const double s = 2 * nn + ab;
      return 4 * nn * (nn + a) * (nn + b) * (nn + ab) / (s * s * (s + 1) * (s - 1));
    }
  }
  return 0;
}

RecurrenceCoefficients recurrence_coefficients(const Germ& germ, int n) {
  validate(germ);
  detail::require(n >= 0, "recurrence_coefficients", "n", ">= 0", n);
  RecurrenceCoefficients rc{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int k = 0; k < n; ++k) {
    rc.a[k] = recurrence_a(germ, k);
    rc.b[k] = recurrence_b(germ, k);
  }
  return rc;
}

void orthonormal_values(const Germ& germ, double xi, int max_degree,
                        Eigen::Ref<Eigen::VectorXd> out) {
  validate(germ);
  detail::require(max_degree >= 0, "orthonormal_values", "max_degree", ">= 0", max_degree);
  // Checked by hand rather than with require(): the message is only built on
  // failure, and this runs once per sample and dimension.
  if (out.size() != max_degree + 1)
    detail::throw_invalid("orthonormal_values", "out.size()",
                          "max_degree + 1 = " + std::to_string(max_degree + 1), out.size());
  out[0] = 1;
  double previous = 0, sqrt_b = 0;  // Φ_{n-1} and √b_n
  for (int n = 0; n < max_degree; ++n) {
    const double sqrt_b_next = std::sqrt(recurrence_b(germ, n + 1));
    out[n + 1] = ((xi - recurrence_a(germ, n)) * out[n] - sqrt_b * previous) / sqrt_b_next;
    previous = out[n];
    sqrt_b = sqrt_b_next;
  }
}

}  // namespace hps::chaos
