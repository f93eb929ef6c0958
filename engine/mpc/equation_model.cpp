#include "hps/mpc/equation_model.hpp"

#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace hps::mpc {
namespace {

// Register files are arrays on the stack; most models fit the small one.
// A SecondOrderScalar<12> is 736 bytes: 24 kB for the small file, 94 kB for
// the large one.
constexpr int kSmallRegisterFile = 32;

// Constructs a symbol in its register (the scalars are large enough for a
// copy to show): states and inputs are the differentiation variables (unit
// directions), parameters are constants (zero derivatives), as in
// AutoDiffModel. `direction` is the variable's index, or -1.
void construct_symbol(double* s, double value, int, int) { ::new (static_cast<void*>(s)) double(value); }

template <int N>
void construct_symbol(expr::FirstOrder<N>* s, double value, int direction, int) {
  using S = expr::FirstOrder<N>;
  if (direction >= 0) {
    ::new (static_cast<void*>(s)) S(value, N, direction);
  } else {
    ::new (static_cast<void*>(s)) S(value);
  }
}

// The seeds of AutoDiffModel::weighted_hessian.
template <int N>
void construct_symbol(expr::SecondOrderScalar<N>* s, double value, int direction, int) {
  using S = expr::SecondOrderScalar<N>;
  if (direction >= 0) {
    ::new (static_cast<void*>(s)) S(S::variable(value, direction));
  } else {
    ::new (static_cast<void*>(s)) S(value);
  }
}

// Calls f(std::integral_constant<int, nz>{}) for nz in [1, kMaxEquationVariables].
template <class F>
void with_variable_count(int nz, F&& f) {
  [&]<int... K>(std::integer_sequence<int, K...>) {
    ((nz == K + 1 ? (f(std::integral_constant<int, K + 1>{}), true) : false) || ...);
  }(std::make_integer_sequence<int, expr::kMaxEquationVariables>{});
}

// Stack storage for `Capacity` registers of which only the program's are
// constructed: the symbols (states, inputs, parameters) from their values,
// the rest by default. A default-constructed SecondOrderScalar zeroes its
// derivatives, and a program often uses a small part of the large file.
template <class S, int Capacity>
class RegisterFile {
 public:
  RegisterFile(int used, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
               const Eigen::Ref<const Eigen::VectorXd>& theta)
      : used_(used) {
    const int nx = static_cast<int>(x.size()), nu = static_cast<int>(u.size()), nz = nx + nu;
    const int symbols = nz + static_cast<int>(theta.size());
    S* r = data();
    for (int i = 0; i < nx; ++i) construct_symbol(r + i, x(i), i, nz);
    for (int i = 0; i < nu; ++i) construct_symbol(r + nx + i, u(i), nx + i, nz);
    for (int i = 0; i < theta.size(); ++i) construct_symbol(r + nz + i, theta(i), -1, nz);
    std::uninitialized_default_construct_n(r + symbols, used_ - symbols);
  }
  ~RegisterFile() { std::destroy_n(data(), used_); }
  RegisterFile(const RegisterFile&) = delete;
  RegisterFile& operator=(const RegisterFile&) = delete;

  S* data() { return std::launder(reinterpret_cast<S*>(storage_)); }
  const S& operator[](std::size_t i) { return data()[i]; }

 private:
  alignas(S) std::byte storage_[sizeof(S) * Capacity];
  int used_;
};

}  // namespace

EquationModel::EquationModel(EquationSystem system) : system_(std::move(system)), info_(system_.info) {
  const int nx = info_.nx(), nu = info_.nu(), ntheta = info_.ntheta();
  if (static_cast<int>(system_.equations.size()) != nx) {
    throw std::invalid_argument("an equation model needs one equation per state");
  }
  if (nx + nu > expr::kMaxEquationVariables) {
    throw std::invalid_argument("an equation model may have at most " + std::to_string(expr::kMaxEquationVariables) +
                                " states and inputs together, got " + std::to_string(nx + nu));
  }
  if (!system_.steady_inputs.empty() && static_cast<int>(system_.steady_inputs.size()) != nu) {
    throw std::invalid_argument("a closed-form steady input needs one expression per input");
  }
  const int symbols = nx + nu + ntheta;
  dynamics_program_ = expr::ExpressionProgram(symbols, system_.intermediates, system_.equations);
  if (!system_.steady_inputs.empty()) {
    steady_program_ = expr::ExpressionProgram(symbols, system_.intermediates, system_.steady_inputs);
  }
}

EquationModel EquationModel::with_target(const Eigen::VectorXd& target) const {
  EquationSystem s = system_;
  s.info.target_state = target;
  return EquationModel(std::move(s));
}

template <int Capacity>
void EquationModel::dynamics_in(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                                const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f) const {
  RegisterFile<double, Capacity> r(dynamics_program_.register_count(), x, u, theta);
  dynamics_program_.run(r.data());
  for (int i = 0; i < dynamics_program_.output_count(); ++i) {
    const expr::ProgramValue& out = dynamics_program_.output(i);
    f(i) = out.slot < 0 ? out.constant : r[static_cast<std::size_t>(out.slot)];
  }
}

template <int Capacity>
void EquationModel::linearize_in(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& u,
                                 const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f,
                                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const {
  const int nx = info_.nx(), nu = info_.nu();
  with_variable_count(nx + nu, [&](auto nz_) {
    constexpr int nz = decltype(nz_)::value;
    RegisterFile<expr::FirstOrder<nz>, Capacity> r(dynamics_program_.register_count(), x, u, theta);
    dynamics_program_.run(r.data());
    for (int i = 0; i < nx; ++i) {
      const expr::ProgramValue& out = dynamics_program_.output(i);
      if (out.slot < 0) {
        f(i) = out.constant;
        fx.row(i).setZero();
        fu.row(i).setZero();
        continue;
      }
      const expr::FirstOrder<nz>& v = r[static_cast<std::size_t>(out.slot)];
      f(i) = v.value();
      fx.row(i) = v.derivatives().head(nx).transpose();
      fu.row(i) = v.derivatives().tail(nu).transpose();
    }
  });
}

template <int Capacity>
void EquationModel::hessian_in(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                               const Eigen::Ref<const Eigen::VectorXd>& theta,
                               const Eigen::Ref<const Eigen::VectorXd>& mu, Eigen::Ref<Eigen::MatrixXd> hessian) const {
  with_variable_count(info_.nx() + info_.nu(), [&](auto nz_) {
    constexpr int nz = decltype(nz_)::value;
    RegisterFile<expr::SecondOrderScalar<nz>, Capacity> r(dynamics_program_.register_count(), x, u, theta);
    const expr::SecondOrderScalar<nz>* registers = r.data();
    dynamics_program_.run(r.data());
    expr::write_weighted_hessian<nz>(
        dynamics_program_.output_count(), mu,
        [&](int k) -> const expr::SecondOrderScalar<nz>* {
          const expr::ProgramValue& out = dynamics_program_.output(k);
          return out.slot < 0 ? nullptr : registers + out.slot;  // a constant: no curvature
        },
        hessian);
  });
}

void EquationModel::dynamics(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                             const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f) const {
  if (dynamics_program_.register_count() <= kSmallRegisterFile) {
    dynamics_in<kSmallRegisterFile>(x, u, theta, f);
  } else {
    dynamics_in<expr::kMaxEquationRegisters>(x, u, theta, f);
  }
}

void EquationModel::linearize(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                              const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f,
                              Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const {
  if (dynamics_program_.register_count() <= kSmallRegisterFile) {
    linearize_in<kSmallRegisterFile>(x, u, theta, f, fx, fu);
  } else {
    linearize_in<expr::kMaxEquationRegisters>(x, u, theta, f, fx, fu);
  }
}

void EquationModel::weighted_hessian(const Eigen::Ref<const Eigen::VectorXd>& x,
                                     const Eigen::Ref<const Eigen::VectorXd>& u,
                                     const Eigen::Ref<const Eigen::VectorXd>& theta,
                                     const Eigen::Ref<const Eigen::VectorXd>& mu,
                                     Eigen::Ref<Eigen::MatrixXd> hessian) const {
  if (dynamics_program_.register_count() <= kSmallRegisterFile) {
    hessian_in<kSmallRegisterFile>(x, u, theta, mu, hessian);
  } else {
    hessian_in<expr::kMaxEquationRegisters>(x, u, theta, mu, hessian);
  }
}

std::optional<Eigen::VectorXd> EquationModel::closed_form_steady_input(
    const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  if (!steady_program_) return std::nullopt;
  const int nx = info_.nx(), nu = info_.nu();
  // Inputs are NaN: the reader lets no steady-input expression depend on one,
  // and a mistake there would show as NaN rather than as a plausible number.
  std::array<double, expr::kMaxEquationRegisters> r{};
  for (int i = 0; i < nx; ++i) r[static_cast<std::size_t>(i)] = info_.target_state(i);
  for (int i = 0; i < nu; ++i) r[static_cast<std::size_t>(nx + i)] = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < theta.size(); ++i) r[static_cast<std::size_t>(nx + nu + i)] = theta(i);
  steady_program_->run(r.data());
  Eigen::VectorXd us(nu);
  for (int i = 0; i < nu; ++i) {
    const expr::ProgramValue& out = steady_program_->output(i);
    us(i) = out.slot < 0 ? out.constant : r[static_cast<std::size_t>(out.slot)];
  }
  return us;
}

}  // namespace hps::mpc
