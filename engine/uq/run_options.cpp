#include "engine/uq/run_options.hpp"

namespace hps::uq {

const char* method_name(Method method) { return method == Method::Gpc ? "gpc" : "mc"; }
const char* grid_name(GridKind grid) { return grid == GridKind::Tensor ? "tensor" : "smolyak"; }
const char* basis_name(BasisKind basis) {
  switch (basis) {
    case BasisKind::Tensor: return "tensor";
    case BasisKind::Hyperbolic: return "hyperbolic";
    default: return "total";
  }
}
const char* sampling_name(Sampling sampling) {
  switch (sampling) {
    case Sampling::LatinHypercube: return "lhs";
    case Sampling::Sobol: return "sobol";
    default: return "random";
  }
}

}  // namespace hps::uq
