#include "hps/io/scenario_json.hpp"

#include "hps/mpc/mpc_options.hpp"

namespace hps::io {

nlohmann::json to_json(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(to_json(Eigen::VectorXd(m.row(i).transpose())));
  return out;
}

nlohmann::json terminal_json(const mpc::TerminalIngredients& t) {
  nlohmann::json poles = nlohmann::json::array();
  for (Eigen::Index i = 0; i < t.closed_loop_poles.size(); ++i) {
    poles.push_back({t.closed_loop_poles(i).real(), t.closed_loop_poles(i).imag()});
  }
  return {{"steady_input", to_json(t.steady_input)}, {"A", to_json(t.a)}, {"B", to_json(t.b)},
          {"K", to_json(t.k)}, {"P", to_json(t.p)}, {"closed_loop_poles", poles},
          {"level", t.level}, {"max_level", t.max_level}, {"level_exceeds_max", t.level_exceeds_max()}};
}

nlohmann::json scenario_json(const uq::Scenario& scenario) { return scenario_json(scenario, scenario.study); }

nlohmann::json scenario_json(const uq::Scenario& scenario, const uq::RunOptions& study) {
  const mpc::ModelInfo& info = scenario.model->info();
  nlohmann::json j;
  j["source"] = scenario.source;
  j["model"] = {{"name", info.name}, {"description", info.description}, {"time_unit", info.time_unit},
                {"states", info.state_names}, {"state_units", info.state_units}, {"inputs", info.input_names},
                {"input_units", info.input_units}, {"parameters", info.parameter_names},
                {"parameter_units", info.parameter_units}, {"target_state", to_json(info.target_state)}};
  nlohmann::json parameters = nlohmann::json::object();
  for (int i = 0; i < info.ntheta(); ++i) {
    parameters[info.parameter_names[i]] = {{"value", scenario.nominal_theta(i)}, {"unit", info.parameter_units[i]}};
  }
  for (const auto& u : scenario.uncertain) {
    nlohmann::json d = {{"distribution", u.distribution.kind_name()},
                        {"germ", u.distribution.germ().name()},
                        {"mean", u.distribution.mean()},
                        {"std", u.distribution.std()},
                        {"unit", info.parameter_units[u.index]}};
    for (const auto& [name, value] : u.distribution.parameters()) d["parameters"][name] = value;
    parameters[u.name] = d;
  }
  j["parameters"] = parameters;
  const mpc::MpcProblem& p = scenario.problem;
  nlohmann::json terminal = {
      {"gain", p.terminal.gain == mpc::TerminalGain::Lqr ? "lqr" : "poles"},
      {"level", p.terminal.level_rule == mpc::TerminalLevel::Maximal ? nlohmann::json("max") : nlohmann::json(p.terminal.level)}};
  if (p.terminal.gain == mpc::TerminalGain::PolePlacement) terminal["poles"] = to_json(p.terminal.poles);
  if (p.terminal.level_rule == mpc::TerminalLevel::Maximal) terminal["level_fraction"] = p.terminal.level_fraction;
  j["mpc"] = {{"nodes", p.nodes},
              {"horizon", p.horizon},
              {"sample_time", p.sample_time},
              {"final_time", p.final_time},
              {"Q", to_json(p.state_weight)},
              {"R", to_json(p.input_weight)},
              {"x0", to_json(p.initial_state)},
              {"state_lower", to_json(p.state_lower)},
              {"state_upper", to_json(p.state_upper)},
              {"input_lower", to_json(p.input_lower)},
              {"input_upper", to_json(p.input_upper)},
              {"state_scale", to_json(p.state_scale)},
              {"input_scale", to_json(p.input_scale)},
              {"terminal_scale", p.terminal_scale},
              {"terminal", terminal}};
  const mpc::MpcOptions& o = scenario.mpc;
  j["solver"] = {{"name", mpc::solver_name(o.solver)},
                 {"relative_cost_tolerance", o.relative_cost_tolerance},
                 {"relative_step_tolerance", o.relative_step_tolerance},
                 {"constraint_tolerance", o.constraint_tolerance},
                 {"stall_step_tolerance", o.stall_step_tolerance},
                 {"max_iterations", o.max_iterations},
                 {"feasibility_tolerance", o.feasibility_tolerance},
                 {"warm_start", o.warm_start},
                 {"retry_cold_start", o.retry_cold_start},
                 {"plant_tolerance", o.plant_tolerance},
                 {"sqp",
                  {{"max_iterations", o.sqp.max_iterations},
                   {"stationarity_tolerance", o.sqp.stationarity_tolerance},
                   {"feasibility_tolerance", o.sqp.feasibility_tolerance},
                   {"complementarity_tolerance", o.sqp.complementarity_tolerance},
                   {"eigenvalue_floor", o.sqp.eigenvalue_floor},
                   {"fall_back_to_slsqp", o.sqp.fall_back_to_slsqp},
                   {"qp_solver", mpc::sqp_qp_solver_name(o.sqp.qp_solver)}}}};
  const uq::RunOptions& r = study;
  j["study"] = {{"method", uq::method_name(r.method)},
                {"gpc",
                 {{"algorithm", uq::algorithm_name(r.gpc.algorithm)},
                  {"grid", uq::grid_name(r.gpc.grid)},
                  {"points", r.gpc.points},
                  {"level", r.gpc.level},
                  {"order", r.gpc.order},
                  {"basis", uq::basis_name(r.gpc.basis)},
                  {"q", r.gpc.q},
                  {"pilot", uq::pilot_name(r.gpc.pilot)},
                  {"pilot_points", r.gpc.pilot_points},
                  {"points_along", r.gpc.points_along},
                  {"points_across", r.gpc.points_across},
                  {"kink_reach", r.gpc.kink_reach},
                  {"tolerance", r.gpc.tolerance},
                  {"max_runs", r.gpc.max_runs},
                  {"design", uq::sampling_name(r.gpc.design)},
                  {"max_degree", r.gpc.max_degree}}},
                {"mc",
                 {{"samples", r.mc.samples},
                  {"seed", r.mc.seed},
                  {"sampling", uq::sampling_name(r.mc.sampling)},
                  {"control_variate", r.mc.control_variate}}}};
  if (r.mc.stratified) j["mc"]["stratified"] = true;
  if (r.mc.sobol) {
    j["mc"]["sobol"] = true;
    j["mc"]["sobol_bootstrap"] = r.mc.sobol_bootstrap;
    j["mc"]["sobol_confidence"] = r.mc.sobol_confidence;
  }
  return j;
}

}  // namespace hps::io
