#pragma once
// The QP subproblem solver of the SQP: everything a caller needs.

#include "hps/qp/active_set_solver.hpp"
#include "hps/qp/interior_point_solver.hpp"
#include "hps/qp/qp_kkt_residuals.hpp"
#include "hps/qp/qp_options.hpp"
#include "hps/qp/qp_problem.hpp"
#include "hps/qp/qp_solution.hpp"
#include "hps/qp/qp_summary.hpp"
