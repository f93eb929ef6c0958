#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "hps/io/published_folder.hpp"
#include "hps/io/scenario_json.hpp"
#include "hps/io/trajectory_csv.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "tools/hps/cli_common.hpp"

namespace hps::cli {
namespace {

struct SimulateArguments {
  std::string scenario;
  std::vector<std::string> theta;
  std::string out;
  std::optional<mpc::SolverKind> solver;
  bool report = false;
};

void print_matrix(const char* name, const Eigen::MatrixXd& m) {
  std::printf("  %-3s", name);
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::printf(i == 0 ? "[" : "       ");
    for (Eigen::Index j = 0; j < m.cols(); ++j) std::printf(" %12.6g", m(i, j));
    std::printf(i + 1 == m.rows() ? " ]\n" : "\n");
  }
}

int simulate(const SimulateArguments& args, const mpc::ModelRegistry& registry) {
  uq::Scenario scenario = load(args.scenario, registry);
  apply_solver(scenario, args.solver);
  const Eigen::VectorXd theta = apply_theta_overrides(scenario, scenario.nominal_theta, args.theta);
  const mpc::ModelInfo& info = scenario.model->info();
  const std::string folder = output_folder(args.out, args.scenario, "simulate");
  io::PublishedFolder published(folder);

  const auto start = std::chrono::steady_clock::now();
  mpc::ClosedLoop loop(scenario.model, scenario.problem, scenario.mpc);
  const mpc::ClosedLoopResult result = loop.run(theta);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  io::write_trajectory_csv(published.file("trajectory.csv"), result, scenario.quantity_names());
  nlohmann::json summary;
  summary["theta"] = nlohmann::json::object();
  for (int i = 0; i < info.ntheta(); ++i) summary["theta"][info.parameter_names[i]] = theta(i);
  const mpc::TerminalIngredients& t = result.terminal;
  if (t.p.size() > 0) summary["terminal"] = io::terminal_json(t);
  summary["failed"] = result.failed;
  if (result.failed) summary["failure"] = {{"step", result.failed_step}, {"reason", result.failure}};
  summary["solves"] = result.summary.solves();
  summary["mean_sqp_iterations"] = result.summary.mean_iterations();
  summary["max_sqp_iterations"] = result.summary.max_iterations();
  summary["retries"] = result.summary.retries();
  summary["fallbacks"] = result.summary.fallbacks();
  summary["wall_seconds"] = wall;
  summary["scenario"] = io::scenario_json(scenario);
  write_text(published.file("simulate.json"), summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  published.publish();

  std::printf("hps simulate: %s, one closed loop at", info.name.c_str());
  for (int i = 0; i < info.ntheta(); ++i) std::printf(" %s=%g", info.parameter_names[i].c_str(), theta(i));
  std::printf(" (solver %s)\n", mpc::solver_name(scenario.mpc.solver));
  if (t.p.size() > 0) {
    std::printf("terminal ingredients:\n");
    print_matrix("A", t.a);
    print_matrix("B", t.b);
    print_matrix("K", t.k);
    print_matrix("P", t.p);
    std::printf("  poles of A-BK:");
    for (Eigen::Index i = 0; i < t.closed_loop_poles.size(); ++i) {
      std::printf(" %.6g%+.6gi", t.closed_loop_poles(i).real(), t.closed_loop_poles(i).imag());
    }
    std::printf("\n  level a = %.6g, a_max = %.6g%s\n", t.level, t.max_level,
                t.level_exceeds_max() ? "  (warning: a > a_max, K*Xf leaves the input box)" : "");
  }
  std::printf("%s\n", args.report ? result.summary.full_report().c_str() : result.summary.brief_report().c_str());
  std::printf("wall time %.3f s; wrote %s/trajectory.csv and %s/simulate.json\n", wall, folder.c_str(), folder.c_str());
  if (result.failed) {
    std::fprintf(stderr, "hps simulate: the closed loop failed at step %d: %s\n", result.failed_step,
                 result.failure.c_str());
    return kStudyIncomplete;
  }
  return kSuccess;
}

}  // namespace

void add_simulate_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto args = std::make_shared<SimulateArguments>();
  CLI::App* cmd = app.add_subcommand("simulate", "One closed loop at the nominal (or given) parameters");
  cmd->add_option("scenario", args->scenario, "Scenario file (TOML)")->required();
  cmd->add_option("--theta", args->theta, "Parameter value, name=value (repeatable); default: the means");
  cmd->add_option("--out", args->out, "Output folder (default out/<scenario>/simulate)");
  add_solver_option(*cmd, args->solver);
  cmd->add_flag("--report", args->report, "Print every MPC step");
  cmd->callback([args, &registry, &exit_code] { exit_code = simulate(*args, registry); });
}

}  // namespace hps::cli
