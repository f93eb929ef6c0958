#pragma once

#include <stdexcept>

namespace hps::spectral {

// The affine map between the reference interval τ ∈ [-1, 1] and t ∈ [t0, tf]
// (paper eq. 12), with the factors it induces on derivatives (eq. 19) and on
// quadrature weights (eq. 21).
struct TimeMap {
  double t0 = -1.0;
  double tf = 1.0;

  TimeMap(double start, double end) : t0(start), tf(end) {
    if (!(tf > t0)) throw std::invalid_argument("TimeMap: need tf > t0");
  }

  double half_length() const { return 0.5 * (tf - t0); }
  double to_time(double tau) const { return t0 + (tau + 1.0) * half_length(); }
  double to_tau(double t) const { return (2.0 * t - (tf + t0)) / (tf - t0); }
  // d/dt = derivative_scale · d/dτ
  double derivative_scale() const { return 2.0 / (tf - t0); }
  // ∫ f dt = weight_scale · Σ w_k f(τ_k)
  double weight_scale() const { return half_length(); }
};

}  // namespace hps::spectral
