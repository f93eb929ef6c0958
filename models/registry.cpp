#include "hps/models/registry.hpp"

#include "hps/mpc/autodiff_model.hpp"
#include "hps/models/cart_pole.hpp"
#include "hps/models/cstr.hpp"
#include "hps/models/long_oscillator_chain.hpp"
#include "hps/models/oscillator_chain.hpp"
#include "hps/models/van_der_pol.hpp"

namespace hps::models {

const mpc::ModelRegistry& builtin_models() {
  static const mpc::ModelRegistry registry = [] {
    mpc::ModelRegistry r;
    r.add("cstr", [] { return mpc::make_model(Cstr{}); });
    r.add("van_der_pol", [] { return mpc::make_model(VanDerPol{}); });
    r.add("cart_pole", [] { return mpc::make_model(CartPole{}); });
    r.add("oscillator_chain", [] { return mpc::make_model(OscillatorChain{}); });
    r.add("oscillator_chain_10", [] { return mpc::make_model(LongOscillatorChain{}); });
    return r;
  }();
  return registry;
}

}  // namespace hps::models
