#pragma once

#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

namespace hps::expr {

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
// A number made from a double (a parameter θ, a model's literal) knows it is
// constant, and an operation with a constant operand skips the terms that
// are products with its zero derivatives: a product becomes a scaling, a sum
// touches the value only. The skipped terms are zeros, so the derivatives
// are the same numbers (up to the sign of a zero). Below 8 variables the
// tests cost more than the terms they skip, and the shortcut is compiled out.
template <int N>
class SecondOrderScalar {
  static_assert(N >= 1, "at least one variable");

 public:
  static constexpr int kTriangle = N * (N + 1) / 2;  // entries of the Hessian's lower triangle
  static constexpr bool kConstantShortcut = N >= 8;

  SecondOrderScalar() = default;
  // Implicit, as for AutoDiffScalar: a constant mixes with variables
  // anywhere a model writes a number.
  SecondOrderScalar(double value) : value_(value) {}

  // Variable `index` at `value`: gradient e_index, Hessian zero.
  static SecondOrderScalar variable(double value, int index) {
    SecondOrderScalar x(value);
    x.gradient_[static_cast<std::size_t>(index)] = 1.0;
    x.mark_variable();
    return x;
  }

  double value() const { return value_; }
  double gradient(int i) const { return gradient_[static_cast<std::size_t>(i)]; }
  double hessian(int i, int j) const { return i >= j ? hessian_[packed(i, j)] : hessian_[packed(j, i)]; }

  // f(x) by the chain rule, from f, f' and f'' at x's value.
  static SecondOrderScalar chain(const SecondOrderScalar& x, double f, double df, double d2f) {
    SecondOrderScalar r(f);
    if constexpr (kConstantShortcut) {
      if (x.constant_) return r;
    }
    r.mark_variable();
    for (int i = 0, p = 0; i < N; ++i) {
      r.gradient_[i] = df * x.gradient_[i];
      for (int j = 0; j <= i; ++j, ++p) r.hessian_[p] = df * x.hessian_[p] + d2f * x.gradient_[i] * x.gradient_[j];
    }
    return r;
  }

  // f(a, b) by the chain rule, from f and its first and second partial
  // derivatives at the values of a and b.
  static SecondOrderScalar chain(const SecondOrderScalar& a, const SecondOrderScalar& b, double f, double fa, double fb,
                                 double faa, double fab, double fbb) {
    SecondOrderScalar r(f);
    if constexpr (kConstantShortcut) {
      if (a.constant_ && b.constant_) return r;
    }
    r.mark_variable();
    for (int i = 0, p = 0; i < N; ++i) {
      r.gradient_[i] = fa * a.gradient_[i] + fb * b.gradient_[i];
      for (int j = 0; j <= i; ++j, ++p) {
        r.hessian_[p] = fa * a.hessian_[p] + fb * b.hessian_[p] + faa * a.gradient_[i] * a.gradient_[j] +
                        fbb * b.gradient_[i] * b.gradient_[j] +
                        fab * (a.gradient_[i] * b.gradient_[j] + b.gradient_[i] * a.gradient_[j]);
      }
    }
    return r;
  }

  SecondOrderScalar operator+() const { return *this; }
  SecondOrderScalar operator-() const { return scaled(-1.0); }

  SecondOrderScalar& operator+=(const SecondOrderScalar& b) {
    value_ += b.value_;
    if constexpr (kConstantShortcut) {
      if (b.constant_) return *this;
    }
    mark_variable();
    for (int i = 0; i < N; ++i) gradient_[i] += b.gradient_[i];
    for (int p = 0; p < kTriangle; ++p) hessian_[p] += b.hessian_[p];
    return *this;
  }
  SecondOrderScalar& operator-=(const SecondOrderScalar& b) {
    value_ -= b.value_;
    if constexpr (kConstantShortcut) {
      if (b.constant_) return *this;
    }
    mark_variable();
    for (int i = 0; i < N; ++i) gradient_[i] -= b.gradient_[i];
    for (int p = 0; p < kTriangle; ++p) hessian_[p] -= b.hessian_[p];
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

  friend SecondOrderScalar operator*(const SecondOrderScalar& a, const SecondOrderScalar& b) {
    if constexpr (kConstantShortcut) {
      if (a.constant_) return b.scaled(a.value_);
      if (b.constant_) return a.scaled(b.value_);
    }
    SecondOrderScalar r(a.value_ * b.value_);
    r.mark_variable();
    for (int i = 0, p = 0; i < N; ++i) {
      r.gradient_[i] = a.value_ * b.gradient_[i] + b.value_ * a.gradient_[i];
      for (int j = 0; j <= i; ++j, ++p) {
        r.hessian_[p] = a.value_ * b.hessian_[p] + b.value_ * a.hessian_[p] + a.gradient_[i] * b.gradient_[j] +
                        a.gradient_[j] * b.gradient_[i];
      }
    }
    return r;
  }

  // q = a/b from a = q b: q' = (a' − q b')/b, q'' = (a'' − q b'' − b' q'ᵀ − q' b'ᵀ)/b.
  friend SecondOrderScalar operator/(const SecondOrderScalar& a, const SecondOrderScalar& b) {
    const double inverse = 1.0 / b.value_;
    if constexpr (kConstantShortcut) {
      if (b.constant_) return a.scaled(inverse);
    }
    SecondOrderScalar q(a.value_ * inverse);
    q.mark_variable();
    for (int i = 0; i < N; ++i) q.gradient_[i] = (a.gradient_[i] - q.value_ * b.gradient_[i]) * inverse;
    for (int i = 0, p = 0; i < N; ++i) {
      for (int j = 0; j <= i; ++j, ++p) {
        q.hessian_[p] = (a.hessian_[p] - q.value_ * b.hessian_[p] - b.gradient_[i] * q.gradient_[j] -
                         q.gradient_[i] * b.gradient_[j]) *
                        inverse;
      }
    }
    return q;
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
    if constexpr (kConstantShortcut) {
      if (constant_) return r;
    }
    r.mark_variable();
    for (int i = 0; i < N; ++i) r.gradient_[i] = c * gradient_[i];
    for (int p = 0; p < kTriangle; ++p) r.hessian_[p] = c * hessian_[p];
    return r;
  }

  // The flag exists only where the shortcut is compiled in: below, the type
  // and its code are those of plain forward mode.
  struct NoFlag {};
  using ConstantFlag = std::conditional_t<kConstantShortcut, bool, NoFlag>;
  static constexpr ConstantFlag initial_flag() {
    if constexpr (kConstantShortcut) {
      return true;
    } else {
      return NoFlag{};
    }
  }
  void mark_variable() {
    if constexpr (kConstantShortcut) constant_ = false;
  }

  double value_ = 0.0;
  [[no_unique_address]] ConstantFlag constant_ = initial_flag();  // true: gradient and Hessian are zero
  std::array<double, N> gradient_{};
  std::array<double, kTriangle> hessian_{};  // (i, j), j ≤ i, row by row
};

// hessian = Σ_k μ_k ∇²f_k over the `count` outputs f_k = *output(k); an
// output that is null (a constant) has no curvature. Each f_k's Hessian is
// symmetric by construction (one triangle), so the sum is too: both
// triangles get the same numbers.
template <int N, class Output>
void write_weighted_hessian(int count, const Eigen::Ref<const Eigen::VectorXd>& mu, Output&& output,
                            Eigen::Ref<Eigen::MatrixXd> hessian) {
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
