#pragma once

#include <memory>
#include <string>

#include <Eigen/Dense>

#include "hps/mpc/mpc_controller.hpp"
#include "hps/mpc/plant.hpp"
#include "hps/mpc/terminal.hpp"

namespace hps::mpc {

// One receding-horizon closed loop for one θ: x and u at every sample
// instant t_k = kΔt, k = 0..K (u(t_K) is the control that would be applied
// there), the terminal design and every solve's statistics.
struct ClosedLoopResult {
  Eigen::VectorXd times;   // K + 1
  Eigen::MatrixXd states;  // nx × (K + 1), deviation coordinates
  Eigen::MatrixXd inputs;  // nu × (K + 1), absolute
  TerminalIngredients terminal;
  MpcSummary summary;

  // With MpcOptions::plant_watch: entry k > 0 is the watched state's
  // extremum over [t_{k−1}, t_k] inside the watch's time range (NaN when
  // none of the interval is in it, and from a failed step on), with its loop
  // time; entry 0 is x(t_0) when t_0 is in the range. Empty without a watch.
  Eigen::VectorXd watched, watched_times;

  // A failed sample keeps what it had: values from failed_step on are NaN.
  bool failed = false;
  int failed_step = -1;
  std::string failure;
};

// The plant in closed loop with the MPC. Holds one controller (with its
// optimizer) and one plant integrator, reused by every run: one per worker.
class ClosedLoop {
 public:
  ClosedLoop(std::shared_ptr<const Model> model, const MpcProblem& problem, const MpcOptions& options);

  // Never throws for a failure of this θ (a design, solver, model or plant
  // failure is recorded in the result); throws only for programming errors.
  ClosedLoopResult run(const Eigen::VectorXd& theta);

  const MpcProblem& problem() const { return problem_; }
  const Model& model() const { return *model_; }
  MpcController& controller() { return controller_; }
  const PlantWatch& watch() const { return watch_; }

 private:
  std::shared_ptr<const Model> model_;
  MpcProblem problem_;
  MpcController controller_;
  Plant plant_;
  PlantWatch watch_;
};

}  // namespace hps::mpc
