#include "hps/uq/study/noise_floor.hpp"

#include <algorithm>
#include <cstdio>

namespace hps::uq {

mpc::MpcOptions noise_reference_options(const mpc::MpcOptions& configured) {
  mpc::MpcOptions reference = configured;
  reference.solver = mpc::SolverKind::Sqp;
  // A failed reference step must fail the probe, not be solved by the
  // solver whose error the probe measures.
  reference.sqp.fall_back_to_slsqp = false;
  reference.sqp.max_iterations = std::max(configured.sqp.max_iterations, 100);
  const auto tighter = [](double tolerance) { return std::max(1e-2 * tolerance, 1e-13); };
  reference.sqp.stationarity_tolerance = tighter(configured.sqp.stationarity_tolerance);
  reference.sqp.feasibility_tolerance = tighter(configured.sqp.feasibility_tolerance);
  reference.sqp.complementarity_tolerance = tighter(configured.sqp.complementarity_tolerance);
  return reference;
}

NoiseFloor noise_floor(const Scenario& scenario, const Eigen::VectorXd& measured, int probes) {
  const mpc::MpcProblem& p = scenario.problem;
  // A watched state (an event checked between instants) is one more output
  // row, on its state's scale.
  const mpc::PlantWatch& watch = scenario.mpc.plant_watch;
  Eigen::VectorXd scale(p.state_scale.size() + p.input_scale.size() + (watch.active() ? 1 : 0));
  if (watch.active()) {
    scale << p.state_scale, p.input_scale, p.state_scale(watch.state);
  } else {
    scale << p.state_scale, p.input_scale;
  }
  NoiseFloor floor;
  if (probes > 0 && measured.size() == scale.size()) {
    floor.resolution = (kNoiseSafetyFactor * measured).cwiseMax(kRoundingResolution * scale);
    char text[160];
    std::snprintf(text, sizeof text, "%d sample%s re-solved by the SQP at 100x tighter tolerances (x%g)", probes,
                  probes == 1 ? "" : "s", kNoiseSafetyFactor);
    floor.source = text;
  } else {
    const bool sqp = scenario.mpc.solver == mpc::SolverKind::Sqp;
    floor.resolution = (sqp ? 1e-6 : 1e-4) * scale;
    floor.source = sqp ? "no probe: 1e-6 of each scale (the SQP's typical accuracy)"
                       : "no probe: 1e-4 of each scale (SLSQP's typical accuracy)";
  }
  return floor;
}

void apply_noise_floor(const NoiseFloor& floor, Result& result, RunSummary& s) {
  result.resolution = floor.resolution;
  s.unresolved_instants = result.mask_unresolved();
  result.include_resolution_in_errors();
  s.noise_floor_source = floor.source;
  s.quantities = result.quantities;
  s.noise_floor.assign(floor.resolution.data(), floor.resolution.data() + floor.resolution.size());
  s.instants = static_cast<int>(result.times.size());
}

}  // namespace hps::uq
