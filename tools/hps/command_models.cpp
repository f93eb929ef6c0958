#include <cstdio>

#include "tools/hps/cli_common.hpp"

namespace hps::cli {
namespace {

void print_names(const char* what, const std::vector<std::string>& names, const std::vector<std::string>& units) {
  std::printf("    %-11s", what);
  for (std::size_t i = 0; i < names.size(); ++i) std::printf(" %s [%s]", names[i].c_str(), units[i].c_str());
  std::printf("\n");
}

int list_models(const mpc::ModelRegistry& registry) {
  for (const std::string& name : registry.names()) {
    const auto model = registry.make(name);
    const mpc::ModelInfo& info = model->info();
    std::printf("%s: %s (time unit %s)\n", info.name.c_str(), info.description.c_str(), info.time_unit.c_str());
    print_names("states", info.state_names, info.state_units);
    print_names("inputs", info.input_names, info.input_units);
    print_names("parameters", info.parameter_names, info.parameter_units);
    std::printf("    %-11s", "nominal");
    for (int i = 0; i < info.ntheta(); ++i) {
      std::printf(" %s=%g", info.parameter_names[i].c_str(), info.nominal_parameters(i));
    }
    std::printf("\n");
  }
  return kSuccess;
}

}  // namespace

void add_models_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("models", "List the models (states, inputs, parameters, units) scenarios can name");
  cmd->callback([&registry, &exit_code] { exit_code = list_models(registry); });
}

}  // namespace hps::cli
