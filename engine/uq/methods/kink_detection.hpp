#pragma once

// Where a closed loop's response is not smooth in θ, from what the solver
// did on a few pilot runs. An input that sits on a bound for the first steps
// and then leaves it (or reaches one) does so at a θ-dependent step; at step
// k the applied input is, to first order, max(bound, v_k(θ)) with v_k smooth,
// so it has a kink where v_k(θ) crosses the bound, and every state after
// inherits it. Each pilot run gives its switch time τ (in steps, with the
// fraction from extrapolating the input's distance to the bound linearly to
// zero); τ(ξ) fitted linearly over the pilot runs gives the direction n of
// its gradient, along which all those kinks lie one after another, and the
// kink of step k sits where the fit crosses τ = k. The multi-element grid
// (engine/chaos/element_grid.hpp) cuts the germ there.
//
// It sees what the pilot runs show: an input whose switch is in every pilot
// run (at a bound at step 0 in all of them, off it later, or the other way
// round). The switch whose time varies most over the pilot wins; other
// switches are not cut (the report says which one was used).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hps/mpc/model.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/sample_result.hpp"

namespace hps::uq {

struct KinkSplit {
  bool found = false;
  int input = -1;          // index among the inputs
  bool upper = false;      // the upper bound (else the lower)
  Eigen::VectorXd offset_and_gradient;  // τ ≈ τ_0 + g·ξ: (τ_0, g)
  Eigen::VectorXd direction;            // g/|g|
  std::vector<double> cuts;             // n·ξ where τ crosses an integer, |n·ξ| < reach
  double bound = 0.0;                   // the bound's value
  double tolerance = 0.0;               // "on the bound": distance ≤ tolerance
};

// pilot: closed loops at germ points (non-failed; their values rows are the
// states then the inputs); states: how many rows are states; input_lower,
// input_upper: the bounds. Cuts are kept within |n·ξ| < reach.
KinkSplit detect_kinks(const std::vector<SampleResult>& pilot, int states, const Eigen::VectorXd& input_lower,
                       const Eigen::VectorXd& input_upper, double reach);

// The first step whose activity (distance d_k ≤ tolerance, d_k ≥ 0 the
// distance to the bound at step k) differs from step 0's; −1 if the
// activity never changes.
int switch_step(const Eigen::VectorXd& distance, double tolerance);

// The switch time of one input trajectory: its switch_step moved back by the
// fraction at which d, extrapolated linearly, is zero; NaN if the activity
// never changes.
double switch_time(const Eigen::VectorXd& distance, double tolerance);

// A closed loop's switch step (as switch_step) of the split's input and
// bound, from that input's trajectory over the instants; −1 without a switch.
int observed_switch_step(const KinkSplit& split, const Eigen::VectorXd& input);

// The step the pilot's fit predicts where n·ξ = along: the ceiling of
// τ_0 + |g|·along, the step that switch_step would give for a switch time
// τ (it changes at the cuts).
int predicted_switch_step(const KinkSplit& split, double along);

// The axial pilot of the split in many dimensions, in standard normal
// coordinates, dim × (2·dim + 1): z = 0 and z = ±√2 e_i.
Eigen::MatrixXd axial_pilot(int dim);

// The report's account of what the pilot found: used, found, and where
// found the input (by the model's names), the bound, the switch step and n.
void describe_split(const KinkSplit& split, const mpc::ModelInfo& info, RunSummary::KinkReport& report);

}  // namespace hps::uq
