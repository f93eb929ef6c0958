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

void describe(const mpc::ModelInfo& info) {
  std::printf("%s: %s (time unit %s)\n", info.name.c_str(), info.description.c_str(), info.time_unit.c_str());
  print_names("states", info.state_names, info.state_units);
  print_names("inputs", info.input_names, info.input_units);
  print_names("parameters", info.parameter_names, info.parameter_units);
  std::printf("    %-11s", "nominal");
  for (int i = 0; i < info.ntheta(); ++i) std::printf(" %s=%g", info.parameter_names[i].c_str(), info.nominal_parameters(i));
  std::printf("\n    %-11s", "target");
  for (int i = 0; i < info.nx(); ++i) std::printf(" %s=%.10g", info.state_names[i].c_str(), info.target_state(i));
  std::printf("\n");
}

// Every model of the registry, or the model a scenario file defines (or names).
int list_models(const std::string& scenario, const mpc::ModelRegistry& registry) {
  if (!scenario.empty()) {
    describe(load(scenario, registry).model->info());
    return kSuccess;
  }
  for (const std::string& name : registry.names()) describe(registry.make(name)->info());
  return kSuccess;
}

}  // namespace

void add_models_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto scenario = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "models", "List the models scenarios can name, or a scenario file's model, with states, inputs, parameters and units");
  cmd->add_option("scenario", *scenario, "Scenario file whose model to describe (e.g. one defined by equations)");
  cmd->callback([scenario, &registry, &exit_code] { exit_code = list_models(*scenario, registry); });
}

}  // namespace hps::cli
