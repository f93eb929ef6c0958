#include "tools/hps/cli_common.hpp"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "hps/io/scenario_file.hpp"
#include "hps/io/surrogate_files.hpp"
#include "hps/io/text_file.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/mpc/terminal.hpp"
#include "hps/uq/study/memory_budget.hpp"
#include "hps/uq/study/validate_run_options.hpp"
#include "tools/hps/option_checks.hpp"

namespace hps::cli {

void CheckpointSignals::after_checkpoint() {
  ++written_;
  if (kill_after_ > 0 && written_ == kill_after_) std::raise(SIGKILL);
  if (interrupt_after_ > 0 && written_ == interrupt_after_) std::raise(SIGINT);
}

uq::Scenario load(const std::string& path, const mpc::ModelRegistry& registry) {
  uq::Scenario scenario = io::load_scenario(path, registry);
  for (const std::string& warning : scenario.warnings) std::fprintf(stderr, "hps: warning: %s\n", warning.c_str());
  return scenario;
}

Eigen::VectorXd apply_theta_overrides(const uq::Scenario& scenario, Eigen::VectorXd theta,
                                      const std::vector<std::string>& overrides) {
  const mpc::ModelInfo& info = scenario.model->info();
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--theta " + o + ": expected name=value");
    const std::string name = o.substr(0, eq);
    const int index = info.parameter_index(name);
    if (index < 0) {
      std::string known;
      for (const auto& p : info.parameter_names) known += " " + p;
      throw std::invalid_argument("--theta " + o + ": model '" + info.name + "' has no parameter '" + name +
                                  "' (its parameters:" + known + ")");
    }
    try {
      std::size_t used = 0;
      theta(index) = std::stod(o.substr(eq + 1), &used);
      if (used != o.size() - eq - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw std::invalid_argument("--theta " + o + ": expected a number after '='");
    }
  }
  return theta;
}

void add_solver_option(CLI::App& command, std::optional<mpc::SolverKind>& solver) {
  command.add_option("--solver", solver, "MPC solver: slsqp or sqp (default: the scenario's)")
      ->transform(named(mpc::parse_solver, mpc::solver_name, {mpc::SolverKind::Slsqp, mpc::SolverKind::Sqp}));
}

void apply_solver(uq::Scenario& scenario, std::optional<mpc::SolverKind> solver) {
  if (solver) scenario.mpc.solver = *solver;
}

const OptionNames& study_option_names() {
  static const OptionNames names = {
      {"study.method", "--method"},          {"study.gpc.order", "--order"},
      {"study.gpc.grid", "--grid"},          {"study.gpc.points", "--points"},
      {"study.gpc.level", "--level"},        {"study.gpc.tolerance", "--tolerance"},
      {"study.gpc.max_runs", "--max-runs"},  {"study.gpc.algorithm", "--algorithm"},
      {"study.gpc.design", "--design"},      {"study.gpc.max_degree", "--max-degree"},
      {"study.gpc.points_along", "--points-along"}, {"study.gpc.points_across", "--points-across"},
      {"study.mc.samples", "--samples"},     {"study.mc.seed", "--seed"},
      {"study.mc.sampling", "--sampling"},   {"study.mc.control_variate", "--control-variate"},
      {"study.mc.sobol", "--sobol"},         {"study.mc.sobol_bootstrap", "--bootstrap"},
      {"study.gpc.algorithm = kinks", "--kinks"}, {"study.gpc.algorithm = regression", "--regression"},
      {"threads", "--threads"},              {"block_samples", "--block-samples"},
      {"shard", "--shard"},                  {"checkpoint.seconds", "--checkpoint-seconds"},
  };
  return names;
}

OptionNames with_option_names(OptionNames names, const OptionNames& changed) {
  for (const auto& [key, option] : changed) {
    bool found = false;
    for (auto& [k, o] : names) {
      if (k == key) o = option, found = true;
    }
    if (!found) names.emplace_back(key, option);
  }
  return names;
}

OptionNames keyword_option_names() {
  OptionNames names = study_option_names();
  for (auto& [key, option] : names) {
    option = option.substr(2);
    for (char& c : option) c = c == '-' ? '_' : c;
  }
  return names;
}

std::string option_and_key(const std::string& key, const OptionNames& names) {
  for (const auto& [k, option] : names) {
    if (k == key) return option + " (" + key + ")";
  }
  return key;
}

void validate_study(const uq::Scenario& scenario, const uq::RunOptions& options, const OptionNames& names,
                    std::vector<SettingProblem> problems) {
  // The ranges are the engine's: its problems, each named by the option
  // that sets the key as well.
  for (SettingProblem& p : uq::validate(options, scenario.dimension())) problems.push_back(std::move(p));
  if (problems.empty()) {
    try {
      uq::check_study_memory(scenario, options);
    } catch (const InvalidSetting& e) {
      problems = e.problems();
    }
  }
  if (!problems.empty()) {
    std::string text;
    for (const SettingProblem& p : problems) {
      if (!text.empty()) text += "\n";
      text += scenario.source + " with the command line's study options: " + option_and_key(p.key, names) + ": " +
              p.message;
    }
    throw std::invalid_argument(text);
  }
  // A closed-form steady input that does not hold is the file's error, said
  // before a study runs on it (each sample checks its own θ again).
  try {
    mpc::find_steady_input(*scenario.model, scenario.nominal_theta);
  } catch (const std::exception& e) {
    throw std::invalid_argument(scenario.source + ": at the nominal parameters: " + e.what());
  }
}

void check_surrogate_samples(const uq::Scenario& scenario, const uq::RunOptions& options, std::int64_t samples) {
  // The basis' largest degree per parameter is the order for the usual
  // bases; what the run chooses beyond it analyze_surrogate checks again.
  const int dimension = scenario.dimension();
  try {
    uq::check_surrogate_memory("--surrogate-samples", dimension, dimension * (options.gpc.order + 1),
                               static_cast<int>(scenario.quantity_names().size()), samples);
  } catch (const InvalidSetting& e) {
    throw std::invalid_argument(e.what());
  }
}

std::string output_folder(const std::string& requested, const std::string& scenario_path, const std::string& command) {
  const std::filesystem::path folder =
      requested.empty() ? std::filesystem::path("out") / std::filesystem::path(scenario_path).stem() / command
                        : std::filesystem::path(requested);
  return folder.string();
}

void write_text(const std::string& path, const std::string& text) {
  io::write_text_file(path, text + "\n");
}

uq::SurrogateAnalysis write_surrogate_analysis(const std::string& folder, const uq::Scenario& scenario,
                                               const uq::Result& result, std::int64_t samples, int threads) {
  uq::SurrogateOptions options;
  options.samples = samples;
  options.threads = threads;
  const uq::SurrogateAnalysis analysis = uq::analyze_surrogate(scenario, result, options);
  io::write_surrogate_files(folder, result, analysis);
  return analysis;
}

void run_plot_script(const std::string& folder) {
  // matplotlib comes from Debian's python3-matplotlib, which only the system
  // interpreter sees (a pyenv python3 earlier on PATH would not).
  const char* override_script = std::getenv("HPS_PLOT_SCRIPT");
  const std::string script = override_script                                ? override_script
                             : std::filesystem::exists(HPS_PLOT_SCRIPT) ? HPS_PLOT_SCRIPT
                                                                           : HPS_INSTALLED_PLOT_SCRIPT;
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " '" + script + "' '" + folder + "'";
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "hps: plotting failed (%s); the data files are written\n", command.c_str());
  }
}

}  // namespace hps::cli
