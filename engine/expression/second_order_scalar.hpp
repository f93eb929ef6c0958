#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

namespace hps::expr {

// The index band [lo, hi) of the variables a number's derivatives can be
// nonzero in; empty when lo == hi.
struct IndexBand {
  int lo = 0, hi = 0;

  bool empty() const { return lo >= hi; }
  bool contains(IndexBand b) const { return b.empty() || (lo <= b.lo && b.hi <= hi); }
  friend IndexBand hull(IndexBand a, IndexBand b) {
    if (a.empty()) return b;
    if (b.empty()) return a;
    return {a.lo < b.lo ? a.lo : b.lo, a.hi > b.hi ? a.hi : b.hi};
  }
  friend bool operator==(IndexBand, IndexBand) = default;
};

// A number that carries its gradient and its Hessian with respect to n
// variables: forward-mode automatic differentiation to second order. One run
// of a compiled model's dynamics in this type gives the weighted Hessian
// (AutoDiffModel::weighted_hessian); an equation model runs its interpreter
// in it (EquationModel).
//
// Eigen's AutoDiff nested in AutoDiff gives the same derivatives, but it
// carries the gradient twice (as the inner value's derivatives and as the
// outer derivatives' values), keeps the Hessian as a full square and builds
// every operation from expression templates. This type keeps the Hessian's
// lower triangle once and does each operation in one pass over it.
//
// It offers what Eigen's AutoDiffScalar offers a model (arithmetic with
// itself and with double, comparisons, abs, abs2, sqrt, exp, log, pow with a
// number exponent, sin, cos, tan, asin, acos, atan2, sinh, cosh, tanh, min,
// max), so a model that compiles with AutoDiff compiles with it, and atan.
// The functions are found by argument-dependent lookup, as `using std::exp;
// exp(x)` in a model expects.
//
// From 8 variables on, a number keeps the index bands its derivatives are
// nonzero in, and an operation runs over its operands' bands only (Bands,
// below): the numbers are those of the dense formulas.
template <int N>
class SecondOrderScalar {
  static_assert(N >= 1, "at least one variable");

 public:
  static constexpr int kTriangle = N * (N + 1) / 2;  // entries of the Hessian's lower triangle
  static constexpr bool kBanded = N >= 8;
  using Gradient = std::array<double, N>;
  using Triangle = std::array<double, kTriangle>;

  SecondOrderScalar() requires(!kBanded) = default;
  // Leaves the Hessian's storage unwritten: it is read only inside the band.
  SecondOrderScalar() requires kBanded {}
  // Implicit, as for AutoDiffScalar: a constant mixes with variables
  // anywhere a model writes a number.
  SecondOrderScalar(double value) : value_(value) {}

  SecondOrderScalar(const SecondOrderScalar&) requires(!kBanded) = default;
  SecondOrderScalar(const SecondOrderScalar& other) requires kBanded { copy_from(other); }
  SecondOrderScalar& operator=(const SecondOrderScalar&) requires(!kBanded) = default;
  SecondOrderScalar& operator=(const SecondOrderScalar& other) requires kBanded {
    copy_from(other);
    return *this;
  }

  // Variable `index` at `value`: gradient e_index, Hessian zero.
  static SecondOrderScalar variable(double value, int index) {
    SecondOrderScalar x(value);
    x.gradient_.at[static_cast<std::size_t>(index)] = 1.0;
    if constexpr (kBanded) x.bands_.gradient = {index, index + 1};
    return x;
  }

  double value() const { return value_; }
  double gradient(int i) const {
    if constexpr (kBanded) {
      if (i < bands_.gradient.lo || i >= bands_.gradient.hi) return 0.0;
    }
    return gradient_.at[static_cast<std::size_t>(i)];
  }
  double hessian(int i, int j) const {
    if constexpr (kBanded) {
      if (i < j) return hessian(j, i);
      if (j < bands_.hessian.lo || i >= bands_.hessian.hi) return 0.0;
    }
    return i >= j ? hessian_.at[packed(i, j)] : hessian_.at[packed(j, i)];
  }

  // f(entry (i, j), its value) for each stored entry of the Hessian's lower
  // triangle: all of them, or those of the band.
  template <class F>
  void for_each_hessian_entry(F&& f) const {
    const IndexBand band = hessian_band();
    for (int i = band.lo; i < band.hi; ++i) {
      for (int j = band.lo; j <= i; ++j) f(i, j, hessian_.at[packed(i, j)]);
    }
  }

  // f(x) by the chain rule, from f, f' and f'' at x's value.
  static SecondOrderScalar chain(const SecondOrderScalar& x, double f, double df, double d2f) {
    SecondOrderScalar r(f);
    if constexpr (kBanded) {
      if (x.constant()) return r;
      const IndexBand gradient_band = r.bands_.gradient = x.bands_.gradient;
      for (int i = gradient_band.lo; i < gradient_band.hi; ++i) r.gradient_.at[i] = df * x.gradient_.at[i];
      const IndexBand band = r.bands_.hessian = hull(x.bands_.hessian, gradient_band);
      Gradient gradient_scratch;
      Triangle scratch;
      const double* xg = x.gradient_over(band, gradient_scratch);
      const double* xh = x.hessian_over(band, scratch);
      for (int i = band.lo; i < band.hi; ++i) {
        for (int j = band.lo; j <= i; ++j) {
          const std::size_t p = packed(i, j);
          r.hessian_.at[p] = df * xh[p] + d2f * xg[i] * xg[j];
        }
      }
    } else {
      for (int i = 0, p = 0; i < N; ++i) {
        r.gradient_.at[i] = df * x.gradient_.at[i];
        for (int j = 0; j <= i; ++j, ++p) {
          r.hessian_.at[p] = df * x.hessian_.at[p] + d2f * x.gradient_.at[i] * x.gradient_.at[j];
        }
      }
    }
    return r;
  }

  // f(a, b) by the chain rule, from f and its first and second partial
  // derivatives at the values of a and b.
  static SecondOrderScalar chain(const SecondOrderScalar& a, const SecondOrderScalar& b, double f, double fa, double fb,
                                 double faa, double fab, double fbb) {
    if constexpr (kBanded) {
      return banded_chain(a, b, f, fa, fb, faa, fab, fbb);
    } else {
      SecondOrderScalar r(f);
      for (int i = 0, p = 0; i < N; ++i) {
        r.gradient_.at[i] = fa * a.gradient_.at[i] + fb * b.gradient_.at[i];
        for (int j = 0; j <= i; ++j, ++p) {
          r.hessian_.at[p] = fa * a.hessian_.at[p] + fb * b.hessian_.at[p] +
                             faa * a.gradient_.at[i] * a.gradient_.at[j] + fbb * b.gradient_.at[i] * b.gradient_.at[j] +
                             fab * (a.gradient_.at[i] * b.gradient_.at[j] + b.gradient_.at[i] * a.gradient_.at[j]);
        }
      }
      return r;
    }
  }

  SecondOrderScalar operator+() const { return *this; }
  SecondOrderScalar operator-() const { return scaled(-1.0); }

  SecondOrderScalar& operator+=(const SecondOrderScalar& b) {
    value_ += b.value_;
    if constexpr (kBanded) {
      if (b.constant()) return *this;
      const IndexBand gradient_band = b.bands_.gradient;
      widen_gradient(hull(bands_.gradient, gradient_band));
      for (int i = gradient_band.lo; i < gradient_band.hi; ++i) gradient_.at[i] += b.gradient_.at[i];
      const IndexBand band = b.bands_.hessian;
      widen_hessian(hull(bands_.hessian, band));
      for (int i = band.lo; i < band.hi; ++i) {
        for (int j = band.lo; j <= i; ++j) hessian_.at[packed(i, j)] += b.hessian_.at[packed(i, j)];
      }
    } else {
      for (int i = 0; i < N; ++i) gradient_.at[i] += b.gradient_.at[i];
      for (int p = 0; p < kTriangle; ++p) hessian_.at[p] += b.hessian_.at[p];
    }
    return *this;
  }
  SecondOrderScalar& operator-=(const SecondOrderScalar& b) {
    value_ -= b.value_;
    if constexpr (kBanded) {
      if (b.constant()) return *this;
      const IndexBand gradient_band = b.bands_.gradient;
      widen_gradient(hull(bands_.gradient, gradient_band));
      for (int i = gradient_band.lo; i < gradient_band.hi; ++i) gradient_.at[i] -= b.gradient_.at[i];
      const IndexBand band = b.bands_.hessian;
      widen_hessian(hull(bands_.hessian, band));
      for (int i = band.lo; i < band.hi; ++i) {
        for (int j = band.lo; j <= i; ++j) hessian_.at[packed(i, j)] -= b.hessian_.at[packed(i, j)];
      }
    } else {
      for (int i = 0; i < N; ++i) gradient_.at[i] -= b.gradient_.at[i];
      for (int p = 0; p < kTriangle; ++p) hessian_.at[p] -= b.hessian_.at[p];
    }
    return *this;
  }
  SecondOrderScalar& operator*=(const SecondOrderScalar& b) { return *this = *this * b; }
  SecondOrderScalar& operator/=(const SecondOrderScalar& b) { return *this = *this / b; }
  SecondOrderScalar& operator+=(double c) {
    value_ += c;
    return *this;
  }
  SecondOrderScalar& operator-=(double c) {
    value_ -= c;
    return *this;
  }
  SecondOrderScalar& operator*=(double c) { return *this = scaled(c); }
  SecondOrderScalar& operator/=(double c) { return *this = scaled(1.0 / c); }

  friend SecondOrderScalar operator+(SecondOrderScalar a, const SecondOrderScalar& b) { return a += b; }
  friend SecondOrderScalar operator-(SecondOrderScalar a, const SecondOrderScalar& b) { return a -= b; }
  friend SecondOrderScalar operator+(SecondOrderScalar a, double c) { return a += c; }
  friend SecondOrderScalar operator+(double c, SecondOrderScalar a) { return a += c; }
  friend SecondOrderScalar operator-(SecondOrderScalar a, double c) { return a -= c; }
  friend SecondOrderScalar operator-(double c, const SecondOrderScalar& a) { return (-a) += c; }
  friend SecondOrderScalar operator*(const SecondOrderScalar& a, double c) { return a.scaled(c); }
  friend SecondOrderScalar operator*(double c, const SecondOrderScalar& a) { return a.scaled(c); }
  friend SecondOrderScalar operator/(const SecondOrderScalar& a, double c) { return a.scaled(1.0 / c); }
  friend SecondOrderScalar operator/(double c, const SecondOrderScalar& a) {
    const double inverse = 1.0 / a.value_;
    return chain(a, c * inverse, -c * inverse * inverse, 2.0 * c * inverse * inverse * inverse);
  }

  // Forced: beside the banded form GCC stops inlining the small dense
  // products (SecondOrderScalar<3>'s), a call per operation of the paper's
  // plants.
  [[gnu::always_inline]] friend SecondOrderScalar operator*(const SecondOrderScalar& a, const SecondOrderScalar& b) {
    if constexpr (kBanded) {
      return banded_product(a, b);
    } else {
      SecondOrderScalar r(a.value_ * b.value_);
      for (int i = 0, p = 0; i < N; ++i) {
        r.gradient_.at[i] = a.value_ * b.gradient_.at[i] + b.value_ * a.gradient_.at[i];
        for (int j = 0; j <= i; ++j, ++p) {
          r.hessian_.at[p] = a.value_ * b.hessian_.at[p] + b.value_ * a.hessian_.at[p] +
                             a.gradient_.at[i] * b.gradient_.at[j] + a.gradient_.at[j] * b.gradient_.at[i];
        }
      }
      return r;
    }
  }

  // q = a/b from a = q b: q' = (a' − q b')/b, q'' = (a'' − q b'' − b' q'ᵀ − q' b'ᵀ)/b.
  friend SecondOrderScalar operator/(const SecondOrderScalar& a, const SecondOrderScalar& b) {
    if constexpr (kBanded) {
      return banded_quotient(a, b);
    } else {
      const double inverse = 1.0 / b.value_;
      SecondOrderScalar q(a.value_ * inverse);
      for (int i = 0; i < N; ++i) q.gradient_.at[i] = (a.gradient_.at[i] - q.value_ * b.gradient_.at[i]) * inverse;
      for (int i = 0, p = 0; i < N; ++i) {
        for (int j = 0; j <= i; ++j, ++p) {
          q.hessian_.at[p] = (a.hessian_.at[p] - q.value_ * b.hessian_.at[p] - b.gradient_.at[i] * q.gradient_.at[j] -
                              q.gradient_.at[i] * b.gradient_.at[j]) *
                             inverse;
        }
      }
      return q;
    }
  }

  // Comparisons look at values only, as AutoDiffScalar's do.
  friend bool operator<(const SecondOrderScalar& a, const SecondOrderScalar& b) { return a.value_ < b.value_; }
  friend bool operator<=(const SecondOrderScalar& a, const SecondOrderScalar& b) { return a.value_ <= b.value_; }
  friend bool operator>(const SecondOrderScalar& a, const SecondOrderScalar& b) { return a.value_ > b.value_; }
  friend bool operator>=(const SecondOrderScalar& a, const SecondOrderScalar& b) { return a.value_ >= b.value_; }
  friend bool operator==(const SecondOrderScalar& a, const SecondOrderScalar& b) { return a.value_ == b.value_; }
  friend bool operator!=(const SecondOrderScalar& a, const SecondOrderScalar& b) { return a.value_ != b.value_; }
  friend bool operator<(const SecondOrderScalar& a, double c) { return a.value_ < c; }
  friend bool operator<=(const SecondOrderScalar& a, double c) { return a.value_ <= c; }
  friend bool operator>(const SecondOrderScalar& a, double c) { return a.value_ > c; }
  friend bool operator>=(const SecondOrderScalar& a, double c) { return a.value_ >= c; }
  friend bool operator==(const SecondOrderScalar& a, double c) { return a.value_ == c; }
  friend bool operator!=(const SecondOrderScalar& a, double c) { return a.value_ != c; }
  friend bool operator<(double c, const SecondOrderScalar& a) { return c < a.value_; }
  friend bool operator<=(double c, const SecondOrderScalar& a) { return c <= a.value_; }
  friend bool operator>(double c, const SecondOrderScalar& a) { return c > a.value_; }
  friend bool operator>=(double c, const SecondOrderScalar& a) { return c >= a.value_; }
  friend bool operator==(double c, const SecondOrderScalar& a) { return c == a.value_; }
  friend bool operator!=(double c, const SecondOrderScalar& a) { return c != a.value_; }

  // The elementary functions, each f from f, f', f''.
  friend SecondOrderScalar exp(const SecondOrderScalar& x) {
    const double e = std::exp(x.value_);
    return chain(x, e, e, e);
  }
  friend SecondOrderScalar log(const SecondOrderScalar& x) {
    const double inverse = 1.0 / x.value_;
    return chain(x, std::log(x.value_), inverse, -inverse * inverse);
  }
  friend SecondOrderScalar sqrt(const SecondOrderScalar& x) {
    const double s = std::sqrt(x.value_);
    const double ds = 0.5 / s;
    return chain(x, s, ds, -0.5 * ds / x.value_);
  }
  // The derivative factors c and c (c − 1) are tested first: 0 · 0^(c−1)
  // would be 0 · ∞ at x = 0 for c = 0 or 1.
  friend SecondOrderScalar pow(const SecondOrderScalar& x, double c) {
    const double df = c == 0.0 ? 0.0 : c * std::pow(x.value_, c - 1.0);
    const double d2f = c == 0.0 || c == 1.0 ? 0.0 : c * (c - 1.0) * std::pow(x.value_, c - 2.0);
    return chain(x, std::pow(x.value_, c), df, d2f);
  }
  friend SecondOrderScalar abs(const SecondOrderScalar& x) { return x.value_ < 0.0 ? -x : x; }
  friend SecondOrderScalar abs2(const SecondOrderScalar& x) { return x * x; }
  friend SecondOrderScalar sin(const SecondOrderScalar& x) {
    const double s = std::sin(x.value_);
    return chain(x, s, std::cos(x.value_), -s);
  }
  friend SecondOrderScalar cos(const SecondOrderScalar& x) {
    const double c = std::cos(x.value_);
    return chain(x, c, -std::sin(x.value_), -c);
  }
  friend SecondOrderScalar tan(const SecondOrderScalar& x) {
    const double t = std::tan(x.value_);
    const double dt = 1.0 + t * t;
    return chain(x, t, dt, 2.0 * t * dt);
  }
  friend SecondOrderScalar asin(const SecondOrderScalar& x) {
    const double rest = 1.0 - x.value_ * x.value_;
    const double d = 1.0 / std::sqrt(rest);
    return chain(x, std::asin(x.value_), d, x.value_ * d / rest);
  }
  friend SecondOrderScalar acos(const SecondOrderScalar& x) {
    const double rest = 1.0 - x.value_ * x.value_;
    const double d = 1.0 / std::sqrt(rest);
    return chain(x, std::acos(x.value_), -d, -x.value_ * d / rest);
  }
  friend SecondOrderScalar atan(const SecondOrderScalar& x) {
    const double d = 1.0 / (1.0 + x.value_ * x.value_);
    return chain(x, std::atan(x.value_), d, -2.0 * x.value_ * d * d);
  }
  friend SecondOrderScalar sinh(const SecondOrderScalar& x) {
    const double s = std::sinh(x.value_);
    return chain(x, s, std::cosh(x.value_), s);
  }
  friend SecondOrderScalar cosh(const SecondOrderScalar& x) {
    const double c = std::cosh(x.value_);
    return chain(x, c, std::sinh(x.value_), c);
  }
  friend SecondOrderScalar tanh(const SecondOrderScalar& x) {
    const double t = std::tanh(x.value_);
    const double dt = 1.0 - t * t;
    return chain(x, t, dt, -2.0 * t * dt);
  }
  // atan2(y, x) = arg(x + iy): ∂/∂y = x/r², ∂/∂x = −y/r².
  friend SecondOrderScalar atan2(const SecondOrderScalar& y, const SecondOrderScalar& x) {
    const double r2 = x.value_ * x.value_ + y.value_ * y.value_;
    const double r4 = r2 * r2;
    const double xy = x.value_ * y.value_;
    return chain(y, x, std::atan2(y.value_, x.value_), x.value_ / r2, -y.value_ / r2, -2.0 * xy / r4,
                 (y.value_ * y.value_ - x.value_ * x.value_) / r4, 2.0 * xy / r4);
  }
  // The smaller (larger) argument, ties decided as AutoDiffScalar decides
  // them, so that the Hessian is of the branch the Jacobian took.
  friend SecondOrderScalar min(const SecondOrderScalar& a, const SecondOrderScalar& b) { return a < b ? a : b; }
  friend SecondOrderScalar max(const SecondOrderScalar& a, const SecondOrderScalar& b) { return a >= b ? a : b; }
  friend SecondOrderScalar min(const SecondOrderScalar& a, double c) { return a <= c ? a : SecondOrderScalar(c); }
  friend SecondOrderScalar max(const SecondOrderScalar& a, double c) { return a >= c ? a : SecondOrderScalar(c); }
  friend SecondOrderScalar min(double c, const SecondOrderScalar& a) { return c < a ? SecondOrderScalar(c) : a; }
  friend SecondOrderScalar max(double c, const SecondOrderScalar& a) { return c > a ? SecondOrderScalar(c) : a; }

 private:
  static constexpr std::size_t packed(int i, int j) { return static_cast<std::size_t>(i * (i + 1) / 2 + j); }

  SecondOrderScalar scaled(double c) const {
    SecondOrderScalar r(c * value_);
    if constexpr (kBanded) {
      if (constant()) return r;
      r.bands_ = bands_;
      const IndexBand gradient_band = bands_.gradient;
      for (int i = gradient_band.lo; i < gradient_band.hi; ++i) r.gradient_.at[i] = c * gradient_.at[i];
      const IndexBand band = bands_.hessian;
      for (int i = band.lo; i < band.hi; ++i) {
        for (int j = band.lo; j <= i; ++j) r.hessian_.at[packed(i, j)] = c * hessian_.at[packed(i, j)];
      }
    } else {
      for (int i = 0; i < N; ++i) r.gradient_.at[i] = c * gradient_.at[i];
      for (int p = 0; p < kTriangle; ++p) r.hessian_.at[p] = c * hessian_.at[p];
    }
    return r;
  }

  // The banded forms of the binary operations (see Bands).
  static SecondOrderScalar banded_product(const SecondOrderScalar& a, const SecondOrderScalar& b) {
    if (a.constant()) return b.scaled(a.value_);
    if (b.constant()) return a.scaled(b.value_);
    SecondOrderScalar r(a.value_ * b.value_);
    const IndexBand gradient_band = r.bands_.gradient = hull(a.bands_.gradient, b.bands_.gradient);
    const IndexBand band = r.bands_.hessian = hull(hull(a.bands_.hessian, b.bands_.hessian), gradient_band);
    const BandedOperands o(a, b, band);
    for (int i = gradient_band.lo; i < gradient_band.hi; ++i) {
      r.gradient_.at[i] = a.value_ * o.bg[i] + b.value_ * o.ag[i];
    }
    for (int i = band.lo; i < band.hi; ++i) {
      for (int j = band.lo; j <= i; ++j) {
        const std::size_t p = packed(i, j);
        r.hessian_.at[p] = a.value_ * o.bh[p] + b.value_ * o.ah[p] + o.ag[i] * o.bg[j] + o.ag[j] * o.bg[i];
      }
    }
    return r;
  }

  static SecondOrderScalar banded_quotient(const SecondOrderScalar& a, const SecondOrderScalar& b) {
    const double inverse = 1.0 / b.value_;
    SecondOrderScalar q(a.value_ * inverse);
    if (b.constant()) return a.scaled(inverse);
    q.bands_.gradient = hull(a.bands_.gradient, b.bands_.gradient);
    const IndexBand band = q.bands_.hessian = hull(hull(a.bands_.hessian, b.bands_.hessian), q.bands_.gradient);
    const BandedOperands o(a, b, band);
    // Over the Hessian's band (zeros outside the gradient's), which the
    // Hessian's terms read.
    for (int i = band.lo; i < band.hi; ++i) q.gradient_.at[i] = (o.ag[i] - q.value_ * o.bg[i]) * inverse;
    const double* qg = q.gradient_.at.data();
    for (int i = band.lo; i < band.hi; ++i) {
      for (int j = band.lo; j <= i; ++j) {
        const std::size_t p = packed(i, j);
        q.hessian_.at[p] = (o.ah[p] - q.value_ * o.bh[p] - o.bg[i] * qg[j] - qg[i] * o.bg[j]) * inverse;
      }
    }
    return q;
  }

  static SecondOrderScalar banded_chain(const SecondOrderScalar& a, const SecondOrderScalar& b, double f, double fa,
                                        double fb, double faa, double fab, double fbb) {
    SecondOrderScalar r(f);
    if (a.constant() && b.constant()) return r;
    const IndexBand gradient_band = r.bands_.gradient = hull(a.bands_.gradient, b.bands_.gradient);
    const IndexBand band = r.bands_.hessian = hull(hull(a.bands_.hessian, b.bands_.hessian), gradient_band);
    const BandedOperands o(a, b, band);
    for (int i = gradient_band.lo; i < gradient_band.hi; ++i) r.gradient_.at[i] = fa * o.ag[i] + fb * o.bg[i];
    for (int i = band.lo; i < band.hi; ++i) {
      for (int j = band.lo; j <= i; ++j) {
        const std::size_t p = packed(i, j);
        r.hessian_.at[p] = fa * o.ah[p] + fb * o.bh[p] + faa * o.ag[i] * o.ag[j] + fbb * o.bg[i] * o.bg[j] +
                           fab * (o.ag[i] * o.bg[j] + o.bg[i] * o.ag[j]);
      }
    }
    return r;
  }

  // From 8 variables on, a number keeps the bands of its gradient's and its
  // Hessian's nonzeros, and outside them its storage is neither written nor
  // read (a model's term couples a few states, so most of the triangle
  // stays untouched). An operation runs over the
  // hull of its operands' bands; the terms it skips are products with zero,
  // so the numbers are those of the dense formulas (up to the sign of a
  // zero). A constant (a parameter θ, a literal) has empty bands: a product
  // with one is a scaling, a sum with one touches the value only. Below 8
  // variables the bookkeeping costs more than it skips and is compiled out.
  struct Bands {
    IndexBand gradient, hessian;
  };
  struct NoBands {};
  struct ZeroedGradient {
    Gradient at{};
  };
  struct OpenGradient {
    Gradient at;
  };
  struct ZeroedTriangle {
    Triangle at{};
  };
  struct OpenTriangle {
    Triangle at;
  };

  bool constant() const { return bands_.gradient.empty(); }
  IndexBand hessian_band() const {
    if constexpr (kBanded) {
      return bands_.hessian;
    } else {
      return {0, N};
    }
  }

  // The Hessian's entries over `band`: this number's own storage where its
  // band covers `band`, else `scratch` filled with its entries and zeros.
  const double* hessian_over(IndexBand band, Triangle& scratch) const {
    const IndexBand own = bands_.hessian;
    if (own.contains(band)) return hessian_.at.data();
    for (int i = band.lo; i < band.hi; ++i) {
      const bool row_inside = !own.empty() && i >= own.lo && i < own.hi;
      for (int j = band.lo; j <= i; ++j) scratch[packed(i, j)] = row_inside && j >= own.lo ? hessian_.at[packed(i, j)] : 0.0;
    }
    return scratch.data();
  }

  // The gradient's entries over `band`: its own storage where its band
  // covers `band`, else `scratch` filled with its entries and zeros.
  const double* gradient_over(IndexBand band, Gradient& scratch) const {
    const IndexBand own = bands_.gradient;
    if (own.contains(band)) return gradient_.at.data();
    for (int i = band.lo; i < band.hi; ++i) scratch[i] = i >= own.lo && i < own.hi ? gradient_.at[i] : 0.0;
    return scratch.data();
  }

  // Two operands' gradients and Hessians over one band (gradient_over,
  // hessian_over), as the binary operations read them.
  struct BandedOperands {
    BandedOperands(const SecondOrderScalar& a, const SecondOrderScalar& b, IndexBand band)
        : ag(a.gradient_over(band, gradient_scratch_a)),
          bg(b.gradient_over(band, gradient_scratch_b)),
          ah(a.hessian_over(band, scratch_a)),
          bh(b.hessian_over(band, scratch_b)) {}
    Gradient gradient_scratch_a, gradient_scratch_b;
    Triangle scratch_a, scratch_b;
    const double *ag, *bg, *ah, *bh;
  };

  void widen_gradient(IndexBand band) {
    const IndexBand own = bands_.gradient;
    if (own == band) return;
    for (int i = band.lo; i < band.hi; ++i) {
      if (own.empty() || i < own.lo || i >= own.hi) gradient_.at[i] = 0.0;
    }
    bands_.gradient = band;
  }

  // Grows the Hessian's band to `band` (which holds it), writing zeros into
  // the entries it gains.
  void widen_hessian(IndexBand band) {
    const IndexBand own = bands_.hessian;
    if (own == band) return;
    for (int i = band.lo; i < band.hi; ++i) {
      const bool row_inside = !own.empty() && i >= own.lo && i < own.hi;
      const int end = row_inside ? own.lo : i + 1;
      for (int j = band.lo; j < end; ++j) hessian_.at[packed(i, j)] = 0.0;
    }
    bands_.hessian = band;
  }

  void copy_from(const SecondOrderScalar& other) {
    value_ = other.value_;
    bands_ = other.bands_;
    const IndexBand gradient_band = bands_.gradient;
    std::copy(other.gradient_.at.begin() + gradient_band.lo, other.gradient_.at.begin() + gradient_band.hi,
              gradient_.at.begin() + gradient_band.lo);
    const IndexBand band = bands_.hessian;
    for (int i = band.lo; i < band.hi; ++i) {
      const std::size_t row = packed(i, 0);
      std::copy(other.hessian_.at.begin() + row + band.lo, other.hessian_.at.begin() + row + i + 1,
                hessian_.at.begin() + row + band.lo);
    }
  }

  double value_ = 0.0;
  [[no_unique_address]] std::conditional_t<kBanded, Bands, NoBands> bands_;
  std::conditional_t<kBanded, OpenGradient, ZeroedGradient> gradient_;
  std::conditional_t<kBanded, OpenTriangle, ZeroedTriangle> hessian_;  // (i, j), j ≤ i, row by row
};

// hessian = Σ_k μ_k ∇²f_k over the `count` outputs f_k = *output(k); an
// output that is null (a constant) has no curvature. Each f_k's Hessian is
// symmetric by construction (one triangle), so the sum is too: both
// triangles get the same numbers.
template <int N, class Output>
void write_weighted_hessian(int count, const Eigen::Ref<const Eigen::VectorXd>& mu, Output&& output,
                            Eigen::Ref<Eigen::MatrixXd> hessian) {
  if constexpr (SecondOrderScalar<N>::kBanded) {
    // The sums of the dense loop below in the same order, without their
    // terms outside each output's band (zeros).
    hessian.setZero();
    for (int k = 0; k < count; ++k) {
      if (const SecondOrderScalar<N>* f = output(k)) {
        const double weight = mu(k);
        f->for_each_hessian_entry([&](int a, int b, double entry) { hessian(a, b) += weight * entry; });
      }
    }
    for (int b = 0; b < N; ++b) {
      for (int a = b + 1; a < N; ++a) hessian(b, a) = hessian(a, b);
    }
  } else {
    for (int b = 0; b < N; ++b) {
      for (int a = b; a < N; ++a) {
        double sum = 0.0;
        for (int k = 0; k < count; ++k) {
          if (const SecondOrderScalar<N>* f = output(k)) sum += mu(k) * f->hessian(a, b);
        }
        hessian(a, b) = hessian(b, a) = sum;
      }
    }
  }
}

}  // namespace hps::expr

namespace Eigen {

// What Eigen needs to hold the type in its matrices and mix it with double,
// as it has for AutoDiffScalar.
template <int N>
struct NumTraits<hps::expr::SecondOrderScalar<N>> : NumTraits<double> {
  using Real = hps::expr::SecondOrderScalar<N>;
  using NonInteger = hps::expr::SecondOrderScalar<N>;
  using Nested = hps::expr::SecondOrderScalar<N>;
  using Literal = double;
  enum {
    RequireInitialization = 1,
    ReadCost = 1 + N + N * (N + 1) / 2,
    AddCost = 1 + N + N * (N + 1) / 2,
    MulCost = 3 * (1 + N + N * (N + 1) / 2),
  };
};

template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<hps::expr::SecondOrderScalar<N>, double, BinaryOp> {
  using ReturnType = hps::expr::SecondOrderScalar<N>;
};

template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, hps::expr::SecondOrderScalar<N>, BinaryOp> {
  using ReturnType = hps::expr::SecondOrderScalar<N>;
};

}  // namespace Eigen
