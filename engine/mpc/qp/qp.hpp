#pragma once
// The QP subproblem solver of the SQP: everything a caller needs.

#include "hps/mpc/qp/interior_point_solver.hpp"
#include "hps/mpc/qp/qp_kkt_residuals.hpp"
#include "hps/mpc/qp/qp_options.hpp"
#include "hps/mpc/qp/qp_problem.hpp"
#include "hps/mpc/qp/qp_solution.hpp"
#include "hps/mpc/qp/qp_summary.hpp"
