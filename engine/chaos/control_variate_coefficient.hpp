#pragma once

// The coefficient β of a control variate g (mean zero at every run) for an
// estimand y, per output (row): the least-squares slope of y on g over the
// runs, Cov(y, g) / Var(g), which minimizes the variance of y − β g, clipped
// to [0, 1]: in a few dozen runs a slope above 1 or below 0 is mostly one
// run far out, not the surrogate's quality. 0 where g does not vary.

#include <Eigen/Core>

namespace hps::chaos {

Eigen::VectorXd control_variate_coefficient(const Eigen::MatrixXd& y, const Eigen::MatrixXd& g);

}  // namespace hps::chaos
