#pragma once

// The smallest valid scenario file the tests edit: the Van der Pol model
// (states x1, x2; input u), one uniform parameter, a one-second loop and a
// 4-point gPC grid.

#include <string>

namespace hps::testing {

inline const std::string kMinimalScenario = R"(
[model]
name = "van_der_pol"
[parameters.A]
distribution = "uniform"
lower = -0.01
upper = 0.01
[mpc]
nodes = 4
horizon = 0.6
sample_time = 0.1
final_time = 1.0
Q = [1000.0, 1000.0]
R = [1e-4]
x0 = [3.0, 3.0]
[mpc.terminal]
poles = [-2.0, -1.0]
level = 10.0
[study.gpc]
points = 4
order = 3
)";

}  // namespace hps::testing
