#include <cstdio>
#include <memory>

#include "tools/hps/cli_common.hpp"

namespace hps::cli {
namespace {

void print_names(const char* what, const std::vector<std::string>& names, const std::vector<std::string>& units) {
  std::printf("    %-11s", what);
  for (std::size_t i = 0; i < names.size(); ++i) std::printf(" %s [%s]", names[i].c_str(), units[i].c_str());
  std::printf("\n");
}

// "name in [lower, upper]" per entry, on one line after the label.
void print_bounds(const char* what, const std::vector<std::string>& names, const char* suffix,
                  const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  std::printf("    %-11s", what);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    std::printf("%s %s%s in [%g, %g]", i == 0 ? "" : ",", names[i].c_str(), suffix, lower(k), upper(k));
  }
  std::printf("\n");
}

// The model's names, units, nominal θ and target, and the bounds: the
// model's defaults, or those a scenario file sets.
void describe(const mpc::ModelInfo& info, const Eigen::VectorXd& state_lower, const Eigen::VectorXd& state_upper,
              const Eigen::VectorXd& input_lower, const Eigen::VectorXd& input_upper) {
  std::printf("%s: %s (time unit %s)\n", info.name.c_str(), info.description.c_str(), info.time_unit.c_str());
  print_names("states", info.state_names, info.state_units);
  print_names("inputs", info.input_names, info.input_units);
  print_names("parameters", info.parameter_names, info.parameter_units);
  std::printf("    %-11s", "nominal");
  for (int i = 0; i < info.ntheta(); ++i) std::printf(" %s=%g", info.parameter_names[i].c_str(), info.nominal_parameters(i));
  std::printf("\n    %-11s", "target");
  for (int i = 0; i < info.nx(); ++i) std::printf(" %s=%.10g", info.state_names[i].c_str(), info.target_state(i));
  std::printf("\n");
  print_bounds("bounds", info.state_names, " - target", state_lower, state_upper);
  print_bounds("", info.input_names, "", input_lower, input_upper);
}

void describe(const mpc::ModelInfo& info) {
  describe(info, info.state_lower, info.state_upper, info.input_lower, info.input_upper);
}

// Every model of the registry with its default bounds, or the model a
// scenario file defines (or names) with the bounds the file sets.
int list_models(const std::string& scenario, const mpc::ModelRegistry& registry) {
  if (!scenario.empty()) {
    const uq::Scenario s = load(scenario, registry);
    const mpc::MpcProblem& p = s.problem;
    describe(s.model->info(), p.state_lower, p.state_upper, p.input_lower, p.input_upper);
    return kSuccess;
  }
  for (const std::string& name : registry.names()) describe(registry.make(name)->info());
  return kSuccess;
}

}  // namespace

void add_models_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto scenario = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "models", "List the models scenarios can name, or a scenario file's model, with states, inputs, parameters, units and bounds");
  cmd->add_option("scenario", *scenario, "Scenario file whose model to describe (e.g. one defined by equations)");
  cmd->callback([scenario, &registry, &exit_code] { exit_code = list_models(*scenario, registry); });
}

}  // namespace hps::cli
