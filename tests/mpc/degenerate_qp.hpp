#pragma once

#include <Eigen/Dense>

#include "hps/qp/qp.hpp"

namespace hps::testing {

// A QP whose solution is degenerate twice over: z0 sits on its lower bound
// with a zero multiplier and the row z1 ≤ 3/4 is active with a zero
// multiplier. min ½‖z − c‖², c = (−1, ½, 2, 0), −1 ≤ z ≤ 1, z1 + z3 = 1:
// z = (−1, ¾, 1, ¼), y = −¼, ν_u(z2) = 1, everything else 0.
inline qp::QpProblem degenerate_qp() {
  qp::QpProblem p(qp::QpDimensions{4, 1, 1, {}});
  p.H.setIdentity();
  p.g = -Eigen::Vector4d(-1.0, 0.5, 2.0, 0.0);
  p.A << 0.0, 1.0, 0.0, 1.0;
  p.b << 1.0;
  p.C << 0.0, 1.0, 0.0, 0.0;
  p.d << 0.75;
  p.lower.setConstant(-1.0);
  p.upper.setConstant(1.0);
  return p;
}

}  // namespace hps::testing
