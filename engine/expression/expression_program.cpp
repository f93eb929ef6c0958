#include "hps/expression/expression_program.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hps::expr {
namespace {

// Powers and the constant branch of min/max for every scalar type (Eigen's
// own pow takes only a constant exponent).
double power(double x, double y) { return std::pow(x, y); }

template <class D>
Eigen::AutoDiffScalar<D> power(const Eigen::AutoDiffScalar<D>& x, double c) {
  using V = typename Eigen::AutoDiffScalar<D>::Scalar;
  const V slope = V(c * power(x.value(), c - 1.0));
  return Eigen::AutoDiffScalar<D>(power(x.value(), c), D(x.derivatives() * slope));
}

template <class D>
Eigen::AutoDiffScalar<D> power(double c, const Eigen::AutoDiffScalar<D>& y) {
  using V = typename Eigen::AutoDiffScalar<D>::Scalar;
  const V value = power(c, y.value());
  const V slope = V(std::log(c) * value);
  return Eigen::AutoDiffScalar<D>(value, D(y.derivatives() * slope));
}

template <class D>
Eigen::AutoDiffScalar<D> power(const Eigen::AutoDiffScalar<D>& x, const Eigen::AutoDiffScalar<D>& y) {
  using std::log;
  using V = typename Eigen::AutoDiffScalar<D>::Scalar;
  const V value = power(x.value(), y.value());
  const V base_slope = V(y.value() * power(x.value(), V(y.value() - 1.0)));
  const V exponent_slope = V(log(x.value()) * value);
  return Eigen::AutoDiffScalar<D>(value, D(x.derivatives() * base_slope + y.derivatives() * exponent_slope));
}

// x^y of SecondOrderScalar: pow with a number exponent is its own; a
// variable exponent goes through the two-argument chain rule, with the
// partial derivatives of the FirstOrder power above.
template <int N>
SecondOrderScalar<N> power(const SecondOrderScalar<N>& x, double c) {
  return pow(x, c);
}

template <int N>
SecondOrderScalar<N> power(double c, const SecondOrderScalar<N>& y) {
  const double value = std::pow(c, y.value()), log_c = std::log(c);
  return SecondOrderScalar<N>::chain(y, value, log_c * value, log_c * log_c * value);
}

template <int N>
SecondOrderScalar<N> power(const SecondOrderScalar<N>& x, const SecondOrderScalar<N>& y) {
  const double b = x.value(), e = y.value();
  const double value = std::pow(b, e), below = std::pow(b, e - 1.0), log_b = std::log(b);
  // ∂/∂x = e b^(e−1), ∂/∂y = log b · b^e, ∂²/∂x² = e (e−1) b^(e−2),
  // ∂²/∂x∂y = b^(e−1) (1 + e log b), ∂²/∂y² = log² b · b^e.
  return SecondOrderScalar<N>::chain(x, y, value, e * below, log_b * value, e * (e - 1.0) * std::pow(b, e - 2.0),
                                     below * (1.0 + e * log_b), log_b * log_b * value);
}

double value_of(double v) { return v; }
template <class D>
double value_of(const Eigen::AutoDiffScalar<D>& v) {
  return value_of(v.value());
}
template <int N>
double value_of(const SecondOrderScalar<N>& v) {
  return v.value();
}

// |x| with Eigen's derivative convention (slope +1 at 0), as
// SecondOrderScalar's abs has it.
double absolute(double x) { return std::abs(x); }
template <class D>
Eigen::AutoDiffScalar<D> absolute(const Eigen::AutoDiffScalar<D>& x) {
  return value_of(x) < 0.0 ? Eigen::AutoDiffScalar<D>(-x) : x;
}
template <int N>
SecondOrderScalar<N> absolute(const SecondOrderScalar<N>& x) {
  return abs(x);
}

// s becomes the number c with all derivatives zero, keeping every
// derivative vector's size (a plain conversion from double would leave them
// empty, which the result extraction could not read).
void set_constant(double& s, double c) { s = c; }
template <class D>
void set_constant(Eigen::AutoDiffScalar<D>& s, double c) {
  set_constant(s.value(), c);
  for (Eigen::Index i = 0; i < s.derivatives().size(); ++i) set_constant(s.derivatives()(i), 0.0);
}
template <int N>
void set_constant(SecondOrderScalar<N>& s, double c) {
  s = SecondOrderScalar<N>(c);
}

template <class S>
void min_or_max(bool take_min, const S& a, const S& b, S& result) {
  const bool first = take_min ? value_of(a) < value_of(b) : value_of(a) >= value_of(b);
  result = first ? a : b;
}
template <class S>
void min_or_max_constant(bool take_min, const S& a, double c, bool constant_first, S& result) {
  const double x = constant_first ? c : value_of(a), y = constant_first ? value_of(a) : c;
  const bool first = take_min ? x < y : x >= y;
  result = a;
  if (first == constant_first) set_constant(result, c);
}

}  // namespace

ExpressionProgram::ExpressionProgram(int symbols, std::span<const Expression> assignments,
                                     std::span<const Expression> outputs) {
  int output_registers = 0;
  for (const Expression& e : outputs) {
    if (!e.constant() && !e.alias()) ++output_registers;
  }
  const int temporaries_base = symbols + static_cast<int>(assignments.size()) + output_registers;
  int temporaries_used = 0;
  for (std::size_t k = 0; k < assignments.size(); ++k) {
    if (assignments[k].constant() || assignments[k].alias()) {
      throw std::invalid_argument("an intermediate that is a number or another symbol needs no register");
    }
    compile(assignments[k], symbols + static_cast<int>(k), temporaries_base, temporaries_used);
  }
  int next_output = symbols + static_cast<int>(assignments.size());
  for (const Expression& e : outputs) {
    if (const auto c = e.constant()) {
      outputs_.push_back({-1, *c});
    } else if (const auto a = e.alias()) {
      outputs_.push_back({*a, 0.0});
    } else {
      outputs_.push_back(compile(e, next_output++, temporaries_base, temporaries_used));
    }
  }
  registers_ = temporaries_base + temporaries_used;
  if (registers_ > kMaxEquationRegisters) {
    throw std::invalid_argument("the equations need " + std::to_string(registers_) + " evaluation registers, more than " +
                                std::to_string(kMaxEquationRegisters) +
                                " (fewer intermediates or less deeply nested expressions)");
  }
}

ProgramValue ExpressionProgram::compile(const Expression& e, int result, int temporaries_base,
                                        int& temporaries_used) {
  struct Slot {
    int index;
    bool temporary;
  };
  std::vector<Slot> stack;
  std::vector<bool> busy;  // temporaries in use
  const auto allocate = [&]() {
    const auto free = std::find(busy.begin(), busy.end(), false);
    const int t = static_cast<int>(free - busy.begin());
    if (free == busy.end()) {
      busy.push_back(true);
    } else {
      *free = true;
    }
    temporaries_used = std::max(temporaries_used, t + 1);
    return temporaries_base + t;
  };
  const auto release = [&](const Slot& s) {
    if (s.temporary) busy[static_cast<std::size_t>(s.index - temporaries_base)] = false;
  };
  const auto pop = [&]() {
    const Slot s = stack.back();
    stack.pop_back();
    return s;
  };
  for (std::size_t i = 0; i < e.steps.size(); ++i) {
    const ExpressionStep& step = e.steps[i];
    if (step.operation == Operation::Push) {
      stack.push_back({step.symbol, false});
      continue;
    }
    if (step.operation == Operation::Constant) throw std::invalid_argument("a constant step inside an expression");
    // The last step writes the expression's own register; a result register
    // is taken before the operands' are released, so it is never one of them.
    const bool last = i + 1 == e.steps.size();
    Instruction in{step.operation, step.operands, 0, -1, -1, step.constant};
    Slot left{-1, false}, right{-1, false};
    if (is_binary(step.operation) && step.operands == Operands::Both) {
      right = pop();
      left = pop();
    } else if (is_binary(step.operation) && step.operands == Operands::ConstantLeft) {
      right = pop();
    } else {
      left = pop();
    }
    in.result = last ? result : allocate();
    in.left = left.index;
    in.right = right.index;
    if (left.index >= 0) release(left);
    if (right.index >= 0) release(right);
    stack.push_back({in.result, !last});
    code_.push_back(in);
  }
  return {result, 0.0};
}

template <class S>
void ExpressionProgram::run(S* r) const {
  using std::cos;
  using std::exp;
  using std::log;
  using std::sin;
  using std::sqrt;
  using std::tan;
  using std::tanh;
  for (const Instruction& in : code_) {
    S& out = r[in.result];
    const double c = in.constant;
    switch (in.operation) {
      case Operation::Add:
        switch (in.operands) {
          case Operands::Both: out = r[in.left] + r[in.right]; break;
          case Operands::ConstantLeft: out = c + r[in.right]; break;
          case Operands::ConstantRight: out = r[in.left] + c; break;
        }
        break;
      case Operation::Subtract:
        switch (in.operands) {
          case Operands::Both: out = r[in.left] - r[in.right]; break;
          case Operands::ConstantLeft: out = c - r[in.right]; break;
          case Operands::ConstantRight: out = r[in.left] - c; break;
        }
        break;
      case Operation::Multiply:
        switch (in.operands) {
          case Operands::Both: out = r[in.left] * r[in.right]; break;
          case Operands::ConstantLeft: out = c * r[in.right]; break;
          case Operands::ConstantRight: out = r[in.left] * c; break;
        }
        break;
      case Operation::Divide:
        switch (in.operands) {
          case Operands::Both: out = r[in.left] / r[in.right]; break;
          case Operands::ConstantLeft: out = c / r[in.right]; break;
          case Operands::ConstantRight: out = r[in.left] / c; break;
        }
        break;
      case Operation::Power:
        switch (in.operands) {
          case Operands::Both: out = power(r[in.left], r[in.right]); break;
          case Operands::ConstantLeft: out = power(c, r[in.right]); break;
          case Operands::ConstantRight: out = power(r[in.left], c); break;
        }
        break;
      case Operation::Min:
      case Operation::Max: {
        const bool take_min = in.operation == Operation::Min;
        switch (in.operands) {
          case Operands::Both: min_or_max(take_min, r[in.left], r[in.right], out); break;
          case Operands::ConstantLeft: min_or_max_constant(take_min, r[in.right], c, true, out); break;
          case Operands::ConstantRight: min_or_max_constant(take_min, r[in.left], c, false, out); break;
        }
        break;
      }
      case Operation::Negate: out = -r[in.left]; break;
      case Operation::Exp: out = exp(r[in.left]); break;
      case Operation::Log: out = log(r[in.left]); break;
      case Operation::Sqrt: out = sqrt(r[in.left]); break;
      case Operation::Sin: out = sin(r[in.left]); break;
      case Operation::Cos: out = cos(r[in.left]); break;
      case Operation::Tan: out = tan(r[in.left]); break;
      case Operation::Tanh: out = tanh(r[in.left]); break;
      case Operation::Abs: out = absolute(r[in.left]); break;
      case Operation::Constant:
      case Operation::Push: break;
    }
  }
}

template void ExpressionProgram::run<double>(double*) const;
#define HPS_EQUATION_JET(N)                                                     \
  template void ExpressionProgram::run<FirstOrder<N>>(FirstOrder<N>*) const; \
  template void ExpressionProgram::run<SecondOrderScalar<N>>(SecondOrderScalar<N>*) const;
HPS_EQUATION_JET_SIZES(HPS_EQUATION_JET)
#undef HPS_EQUATION_JET

}  // namespace hps::expr
