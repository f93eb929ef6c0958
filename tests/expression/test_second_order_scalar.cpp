// SecondOrderScalar against an independent computation (the gradient by
// Eigen's first-order AutoDiff, the Hessian by central differences of it),
// against identities and against closed forms.
//
// Every test function names its return type (-> decltype(x)): returned as
// `auto`, an AutoDiff result is a lazy expression over temporaries that end
// with the return statement.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include "hps/mpc/autodiff_model.hpp"
#include "hps/expression/second_order_scalar.hpp"

namespace hps {
namespace {

constexpr int n = 3;
using Jet = expr::SecondOrderScalar<n>;
using FirstOrder = Eigen::AutoDiffScalar<Eigen::Vector3d>;

struct Derivatives {
  double value = 0.0;
  Eigen::Vector3d gradient;
  Eigen::Matrix3d hessian;
};

Derivatives of(const Jet& f) {
  Derivatives d;
  d.value = f.value();
  for (int i = 0; i < n; ++i) {
    d.gradient(i) = f.gradient(i);
    for (int j = 0; j < n; ++j) d.hessian(i, j) = f.hessian(i, j);
  }
  return d;
}

template <class Function>
Derivatives jet(const Function& f, const Eigen::Vector3d& at) {
  return of(f(Jet::variable(at(0), 0), Jet::variable(at(1), 1), Jet::variable(at(2), 2)));
}

template <class Function>
Eigen::Vector3d first_order_gradient(const Function& f, const Eigen::Vector3d& at) {
  const FirstOrder value = f(FirstOrder(at(0), 3, 0), FirstOrder(at(1), 3, 1), FirstOrder(at(2), 3, 2));
  return value.derivatives();
}

// The value in double, the gradient by first-order AutoDiff (exact to
// rounding), the Hessian by central differences of that gradient (to ~1e-9
// with steps of 1e-5: the expressions below have no third derivative above
// a few hundred).
template <class Function>
Derivatives reference(const Function& f, const Eigen::Vector3d& at) {
  Derivatives d;
  d.value = f(at(0), at(1), at(2));
  d.gradient = first_order_gradient(f, at);
  const double step = 1e-5;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d e = step * Eigen::Vector3d::Unit(j);
    d.hessian.col(j) = (first_order_gradient(f, at + e) - first_order_gradient(f, at - e)) / (2.0 * step);
  }
  return d;
}

double scale(const Derivatives& d) {
  return std::max({1.0, std::abs(d.value), d.gradient.cwiseAbs().maxCoeff(), d.hessian.cwiseAbs().maxCoeff()});
}

void expect_near(const Derivatives& a, const Derivatives& b, double tolerance, double hessian_tolerance) {
  const double s = tolerance * scale(b), sh = hessian_tolerance * scale(b);
  EXPECT_NEAR(a.value, b.value, s);
  EXPECT_LE((a.gradient - b.gradient).cwiseAbs().maxCoeff(), s) << a.gradient.transpose() << " vs "
                                                                << b.gradient.transpose();
  EXPECT_LE((a.hessian - b.hessian).cwiseAbs().maxCoeff(), sh) << a.hessian << "\nvs\n" << b.hessian;
}

void expect_near(const Derivatives& a, const Derivatives& b, double tolerance) {
  expect_near(a, b, tolerance, tolerance);
}

// Each expression combines the three variables so that every Hessian entry is
// exercised; each is evaluated in both ways at two points.
template <class Function>
void expect_matches_reference(const Function& f) {
  for (const Eigen::Vector3d& at : {Eigen::Vector3d(0.3, -0.7, 0.45), Eigen::Vector3d(-0.2, 0.55, 0.8)}) {
    SCOPED_TRACE(::testing::Message() << "at " << at.transpose());
    expect_near(jet(f, at), reference(f, at), 1e-14, 1e-8);
  }
}

TEST(SecondOrderScalar, ArithmeticMatchesTheReference) {
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return x * y * z + 2.0 * x - y / 3.0 + 1.5; });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) {
    return (x - y) / (z + 2.0) - (y * z + 4.0) / (x + 3.0);
  });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) {
    return 1.0 - x * x * z + (y - 2.0) * (y + z) - 4.0 / x;
  });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) {
    auto s = x;
    s += y;
    s *= z;
    s -= 0.5 * x;
    s /= (y + 3.0);
    s *= 2.0;
    s /= 4.0;
    s -= 1.0;
    s += 0.25;
    return -s;
  });
}

// Constants as SecondOrderScalar operands (a model's parameters θ are), and
// variables far apart: from 8 variables on, a number keeps the bands its
// derivatives live in, an operation with a constant is a scaling or touches
// the value only, and an operation runs over the hull of its operands'
// bands. Those must give the numbers of the dense formulas (as
// SecondOrderScalar<3>, which has no bands, computes them) and of the
// reference, with every entry outside the three variables' rows zero.
template <int N>
Derivatives with_constants_at(const Eigen::Vector3d& at, const std::array<int, 3>& index) {
  using S = expr::SecondOrderScalar<N>;
  const S x = S::variable(at(0), index[0]), y = S::variable(at(1), index[1]), z = S::variable(at(2), index[2]);
  const S a = S(1.7), b = S(-0.6), c = S(2.5);
  S s = a * x + y * b - z / c + c / (x + 3.0) + (a - x) * (y + b) + exp(b) * z;
  s += a;
  s -= b * c;
  S t = x * x;  // a Hessian band of one variable, widened by the sums below
  t += y * z;
  t -= sin(z) / (y + 2.0);
  t += atan2(x, z + 3.0);
  s = s * (a + b) + exp(a * b - c / a) + sin(c) + t * x;  // exp(...) and sin(c) are constants
  Derivatives d;
  d.value = s.value();
  for (int i = 0; i < n; ++i) {
    d.gradient(i) = s.gradient(index[static_cast<std::size_t>(i)]);
    for (int j = 0; j < n; ++j) {
      d.hessian(i, j) = s.hessian(index[static_cast<std::size_t>(i)], index[static_cast<std::size_t>(j)]);
    }
  }
  for (int i = 0; i < N; ++i) {
    const bool is_variable = std::find(index.begin(), index.end(), i) != index.end();
    if (!is_variable) {
      EXPECT_EQ(s.gradient(i), 0.0) << i;
    }
    for (int j = 0; j < N; ++j) {
      if (!is_variable || std::find(index.begin(), index.end(), j) == index.end()) {
        EXPECT_EQ(s.hessian(i, j), 0.0) << i << ", " << j;
      }
    }
  }
  return d;
}

TEST(SecondOrderScalar, BandsAndConstantsGiveTheDenseFormulasNumbers) {
  static_assert(!expr::SecondOrderScalar<3>::kBanded && expr::SecondOrderScalar<8>::kBanded);
  static_assert(sizeof(expr::SecondOrderScalar<3>) == (1 + 3 + 6) * sizeof(double), "no bands below 8 variables");
  const auto function = [](auto x, auto y, auto z) -> decltype(x) {
    using S = decltype(x);
    const S a = S(1.7), b = S(-0.6), c = S(2.5);
    S s = a * x + y * b - z / c + c / (x + 3.0) + (a - x) * (y + b) + exp(b) * z;
    s += a;
    s -= b * c;
    S t = x * x;
    t += y * z;
    t -= sin(z) / (y + 2.0);
    t += atan2(x, z + 3.0);
    return s * (a + b) + exp(a * b - c / a) + sin(c) + t * x;
  };
  expect_matches_reference(function);
  for (const Eigen::Vector3d& at : {Eigen::Vector3d(0.3, -0.7, 0.45), Eigen::Vector3d(-0.2, 0.55, 0.8)}) {
    const Derivatives dense = with_constants_at<3>(at, {0, 1, 2});
    expect_near(dense, reference(function, at), 1e-14, 1e-8);
    for (const std::array<int, 3>& index : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{9, 2, 5},
                                            std::array<int, 3>{3, 11, 0}, std::array<int, 3>{7, 6, 8}}) {
      SCOPED_TRACE(::testing::Message() << "variables at " << index[0] << ", " << index[1] << ", " << index[2]);
      const Derivatives banded = with_constants_at<12>(at, index);
      EXPECT_EQ(banded.value, dense.value);
      EXPECT_EQ(banded.gradient, dense.gradient);
      EXPECT_EQ(banded.hessian, dense.hessian);
    }
  }
}

TEST(SecondOrderScalar, ElementaryFunctionsMatchTheReference) {
  using std::abs, std::acos, std::asin, std::cos, std::cosh, std::exp, std::log, std::pow, std::sin, std::sinh,
      std::sqrt, std::tan, std::tanh;
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return exp(x * y - z); });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return log(2.0 + x * y + z * z); });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return sqrt(1.0 + x * x + y * z); });
  for (const double c : {2.5, 2.0, 1.0, -1.5, 0.5}) {
    expect_matches_reference([c](auto x, auto y, auto z) -> decltype(x) { return pow(1.5 + x * y + z, c); });
  }
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return sin(x * y) * cos(y + z); });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return tan(x + y * z); });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return asin(0.5 * x * y + 0.3 * z); });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return acos(0.5 * x * y - 0.3 * z); });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return sinh(x * z) + cosh(y - z); });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return tanh(x + 2.0 * y * z); });
  expect_matches_reference([](auto x, auto y, auto z) -> decltype(x) { return abs(x * y - z) + abs(y * z); });
}

// min and max are checked against the branch they must pick, exactly.
TEST(SecondOrderScalar, MinAndMaxPickTheBranchAutoDiffPicks) {
  using std::max, std::min;
  const Eigen::Vector3d at(-0.2, 0.55, 0.8);  // x y = −0.11 < z y = 0.44 < z = 0.8
  // (Only SecondOrderScalar here, whose operations return values.)
  const auto branch = [&](const auto& f, const auto& picked) { expect_near(jet(f, at), jet(picked, at), 0.0); };
  branch([](auto x, auto y, auto z) { return min(x * y, z); }, [](auto x, auto y, auto) { return x * y; });
  branch([](auto x, auto y, auto z) { return max(x * y, y * z); }, [](auto, auto y, auto z) { return y * z; });
  branch([](auto x, auto y, auto) { return min(x * y, 0.1); }, [](auto x, auto y, auto) { return x * y; });
  branch([](auto, auto y, auto z) { return max(y * z, 0.1); }, [](auto, auto y, auto z) { return y * z; });
  branch([](auto, auto y, auto z) { return min(0.1, y * z); }, [](auto, auto, auto) { return 0.1; });
  branch([](auto x, auto y, auto) { return max(0.1, x * y); }, [](auto, auto, auto) { return 0.1; });
  // Ties: the branch of Eigen's AutoDiff in every form.
  const Jet a = Jet::variable(1.0, 0), b = Jet::variable(1.0, 1);
  EXPECT_EQ(min(a, b).gradient(1), 1.0);
  EXPECT_EQ(max(a, b).gradient(0), 1.0);
  EXPECT_EQ(min(a, 1.0).gradient(0), 1.0);
  EXPECT_EQ(max(a, 1.0).gradient(0), 1.0);
  EXPECT_EQ(min(1.0, a).gradient(0), 1.0);
  EXPECT_EQ(max(1.0, a).gradient(0), 1.0);
}

// Eigen's AutoDiff has no atan, and its atan2 changes the derivative type:
// these, abs2 and pow are checked against identities in functions checked
// above, to rounding.
TEST(SecondOrderScalar, PowAtanAndAtan2MatchTheirIdentities) {
  using std::asin, std::atan, std::atan2, std::exp, std::log, std::pow, std::sqrt;
  const auto compare = [](const auto& f, const auto& identity) {
    for (const Eigen::Vector3d& at : {Eigen::Vector3d(0.3, -0.7, 0.45), Eigen::Vector3d(-0.2, 0.55, 0.8)}) {
      expect_near(jet(f, at), jet(identity, at), 1e-14);
    }
  };
  for (const double c : {2.5, 2.0, 1.0, -1.5, 0.5}) {
    compare([c](auto x, auto y, auto z) -> decltype(x) { return pow(1.5 + x * y + z, c); },
            [c](auto x, auto y, auto z) -> decltype(x) { return exp(c * log(1.5 + x * y + z)); });
  }
  compare([](auto x, auto y, auto z) -> decltype(x) { return abs2(x * y + z); },
          [](auto x, auto y, auto z) -> decltype(x) { return (x * y + z) * (x * y + z); });
  compare([](auto x, auto y, auto z) -> decltype(x) { return atan(x * y + z); },
          [](auto x, auto y, auto z) -> decltype(x) {
            const auto t = x * y + z;
            return asin(t / sqrt(1.0 + t * t));
          });
  // x > 0: atan2(y, x) = atan(y/x); x < 0 < y: atan(y/x) + π.
  compare([](auto x, auto y, auto z) -> decltype(x) { return atan2(y * z, 1.0 + x * x); },
          [](auto x, auto y, auto z) -> decltype(x) { return atan(y * z / (1.0 + x * x)); });
  compare([](auto x, auto y, auto z) -> decltype(x) { return atan2(1.0 + y * y, -(1.0 + x * z)); },
          [](auto x, auto y, auto z) -> decltype(x) {
            return atan((1.0 + y * y) / (-(1.0 + x * z))) + std::numbers::pi;
          });
}

TEST(SecondOrderScalar, ClosedForms) {
  // f = x² y: ∇f = (2xy, x²), ∇²f = [[2y, 2x], [2x, 0]].
  using Pair = expr::SecondOrderScalar<2>;
  const Pair x = Pair::variable(1.5, 0), y = Pair::variable(-2.0, 1);
  const Pair f = x * x * y;
  EXPECT_EQ(f.value(), -4.5);
  EXPECT_EQ(f.gradient(0), -6.0);
  EXPECT_EQ(f.gradient(1), 2.25);
  EXPECT_EQ(f.hessian(0, 0), -4.0);
  EXPECT_EQ(f.hessian(0, 1), 3.0);
  EXPECT_EQ(f.hessian(1, 0), 3.0);
  EXPECT_EQ(f.hessian(1, 1), 0.0);
  // c/x: ∂/∂x = −c/x², ∂²/∂x² = 2c/x³.
  const Pair g = 3.0 / x;
  EXPECT_DOUBLE_EQ(g.value(), 2.0);
  EXPECT_DOUBLE_EQ(g.gradient(0), -3.0 / 2.25);
  EXPECT_DOUBLE_EQ(g.hessian(0, 0), 6.0 / 3.375);
  EXPECT_EQ(g.gradient(1), 0.0);
  // pow at 0: x² has curvature 2, x¹ none, x⁰ is a constant (no 0 · ∞).
  const Pair zero = Pair::variable(0.0, 0);
  EXPECT_EQ(pow(zero, 2.0).hessian(0, 0), 2.0);
  EXPECT_EQ(pow(zero, 1.0).gradient(0), 1.0);
  EXPECT_EQ(pow(zero, 1.0).hessian(0, 0), 0.0);
  EXPECT_EQ(pow(zero, 0.0).gradient(0), 0.0);
  EXPECT_EQ(pow(zero, 0.0).hessian(0, 0), 0.0);
  // Comparisons read values only.
  EXPECT_TRUE(x > y && x >= 1.5 && 1.5 <= x && x == 1.5 && -2.0 == y && y != x && y < 0.0 && 0.0 > y);
}

// What a model writes with Eigen: vectors, products with double matrices,
// reductions, casts.
TEST(SecondOrderScalar, WorksInEigenExpressions) {
  using Pair = expr::SecondOrderScalar<2>;
  Eigen::Vector<Pair, 2> v(Pair::variable(3.0, 0), Pair::variable(4.0, 1));
  const Eigen::Matrix2d m{{1.0, 2.0}, {0.0, -1.0}};
  const Eigen::Vector<Pair, 2> w = m.cast<Pair>() * v * 2.0 + Eigen::Vector2d(1.0, 1.0).cast<Pair>();
  EXPECT_EQ(w(0).value(), 23.0);
  EXPECT_EQ(w(0).gradient(1), 4.0);
  const Pair norm = v.norm();  // √(x² + y²): ∂²/∂x² = y²/r³
  EXPECT_DOUBLE_EQ(norm.value(), 5.0);
  EXPECT_DOUBLE_EQ(norm.gradient(0), 0.6);
  EXPECT_DOUBLE_EQ(norm.hessian(0, 0), 16.0 / 125.0);
  EXPECT_DOUBLE_EQ(norm.hessian(0, 1), -12.0 / 125.0);
  EXPECT_EQ(v.dot(v).hessian(1, 1), 2.0);
  EXPECT_EQ(v.squaredNorm().value(), 25.0);
  EXPECT_EQ(v.sum().gradient(0), 1.0);
}

// A model with curvature in states, inputs and their products.
struct Curved {
  static constexpr int nx = 2, nu = 1, ntheta = 1;
  mpc::ModelInfo info() const { return {}; }
  template <class S>
  mpc::Vec<S, 2> dynamics(const mpc::Vec<S, 2>& x, const mpc::Vec<S, 1>& u, const mpc::Vec<S, 1>& theta) const {
    using std::exp, std::sin;
    mpc::Vec<S, 2> f;
    f(0) = theta(0) * exp(-2.0 / x(1)) * x(0) + u(0);
    f(1) = sin(x(0) * u(0)) - x(1) / (1.0 + u(0) * u(0));
    return f;
  }
};

// The model's weighted Hessian (one run in SecondOrderScalar) against the
// reference for the same model, μ-weighted.
TEST(SecondOrderScalar, WeightedHessianOfAModelMatchesTheReference) {
  const mpc::AutoDiffModel<Curved> model;
  const Eigen::Vector2d x(0.6, 1.3), mu(0.3, -1.7);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.4), theta = Eigen::VectorXd::Constant(1, 2.5);
  Eigen::MatrixXd h(3, 3);
  model.weighted_hessian(x, u, theta, mu, h);
  const auto weighted = [&](auto a, auto b, auto c) -> decltype(a) {
    using S = decltype(a);
    const mpc::Vec<S, 2> f =
        Curved{}.dynamics<S>(mpc::Vec<S, 2>(a, b), mpc::Vec<S, 1>(c), mpc::Vec<S, 1>(S(theta(0))));
    return mu(0) * f(0) + mu(1) * f(1);
  };
  const Derivatives expected = reference(weighted, Eigen::Vector3d(x(0), x(1), u(0)));
  EXPECT_LE((h - expected.hessian).cwiseAbs().maxCoeff(), 1e-8 * expected.hessian.cwiseAbs().maxCoeff());
  EXPECT_EQ(h, h.transpose());
}

}  // namespace
}  // namespace hps
