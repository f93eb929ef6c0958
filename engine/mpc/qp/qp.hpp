#pragma once
// The QP subproblem solver of the SQP: everything a caller needs.

#include "engine/mpc/qp/interior_point_solver.hpp"
#include "engine/mpc/qp/qp_kkt_residuals.hpp"
#include "engine/mpc/qp/qp_options.hpp"
#include "engine/mpc/qp/qp_problem.hpp"
#include "engine/mpc/qp/qp_solution.hpp"
#include "engine/mpc/qp/qp_summary.hpp"
