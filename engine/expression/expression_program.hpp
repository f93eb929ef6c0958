#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "hps/expression/expression.hpp"
#include "hps/expression/second_order_scalar.hpp"

namespace hps::expr {

// The scalar types an equation model is evaluated in, as
// engine/mpc/autodiff_model.hpp evaluates compiled models: values, first
// derivatives by Eigen's forward-mode AutoDiff, FirstOrder<nz>, and second
// derivatives by SecondOrderScalar<nz>, each with one instantiation per
// number nz of states + inputs, so the derivatives live inside the scalar,
// of a size known to the compiler, and no evaluation allocates.
inline constexpr int kMaxEquationVariables = 12;  // states + inputs of an equation model
template <int N>
using FirstOrder = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

// How many registers (symbols, intermediates, outputs and temporaries
// together) one program may use: the register file is an array on the C++
// stack of the evaluating thread.
inline constexpr int kMaxEquationRegisters = 128;

// Operand of a program's result: a register, or a number.
struct ProgramValue {
  int slot = -1;  // register, or -1 for `constant`
  double constant = 0.0;
};

// Postfix expressions compiled once into three-address code over a register
// file. Registers [0, symbols) are the caller's (states, inputs, parameters);
// assignment k (an intermediate) writes register symbols + k, so expressions
// refer to it as symbol `symbols + k`; each output then gets a register of
// its own, and the temporaries come last, allocated like a stack. A result
// never shares a register with its operands, because the AutoDiff scalars'
// lazy derivative expressions must not read what they are writing.
class ExpressionProgram {
 public:
  ExpressionProgram() = default;
  // Throws std::invalid_argument if more than kMaxEquationRegisters are needed.
  ExpressionProgram(int symbols, std::span<const Expression> assignments, std::span<const Expression> outputs);

  int register_count() const { return registers_; }
  int output_count() const { return static_cast<int>(outputs_.size()); }
  const ProgramValue& output(int i) const { return outputs_[static_cast<std::size_t>(i)]; }

  // Runs the code on `registers` (register_count() of them, the first
  // `symbols` set by the caller). Instantiated for double, and FirstOrder<N>
  // and SecondOrderScalar<N> for N = 1 … kMaxEquationVariables.
  template <class S>
  void run(S* registers) const;

 private:
  struct Instruction {
    Operation operation;
    Operands operands;
    std::int32_t result, left, right;  // registers; left/right unused for a constant operand
    double constant;
  };

  ProgramValue compile(const Expression& e, int result, int temporaries_base, int& temporaries_used);

  std::vector<Instruction> code_;
  std::vector<ProgramValue> outputs_;
  int registers_ = 0;
};

extern template void ExpressionProgram::run<double>(double*) const;
// Applies F to each number of derivative directions an equation model may need.
#define HPS_EQUATION_JET_SIZES(F) F(1) F(2) F(3) F(4) F(5) F(6) F(7) F(8) F(9) F(10) F(11) F(12)
#define HPS_EXTERN_EQUATION_JET(N)                                                                  \
  extern template void ExpressionProgram::run<FirstOrder<N>>(FirstOrder<N>*) const;                  \
  extern template void ExpressionProgram::run<SecondOrderScalar<N>>(SecondOrderScalar<N>*) const;
HPS_EQUATION_JET_SIZES(HPS_EXTERN_EQUATION_JET)
#undef HPS_EXTERN_EQUATION_JET
static_assert(kMaxEquationVariables == 12, "HPS_EQUATION_JET_SIZES lists 1 … kMaxEquationVariables");

}  // namespace hps::expr
