#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hps/mpc/autodiff_model.hpp"
#include "hps/mpc/model_registry.hpp"
#include "tests/support/test_folder.hpp"
#include "tests/support/test_models.hpp"
#include "hps/cli.hpp"

// hps::cli::main as a user program calls it: with a registry of its own
// models, which every command must use instead of the built-in ones.

namespace hps::cli {
namespace {

struct Output {
  int exit_code;
  std::string out, err;
};

Output call(const mpc::ModelRegistry& registry, std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), "hps");
  std::vector<char*> argv;
  for (std::string& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = main(static_cast<int>(arguments.size()), argv.data(), registry);
  std::string out = ::testing::internal::GetCapturedStdout();
  return {code, out, ::testing::internal::GetCapturedStderr()};
}

mpc::ModelRegistry shifted_linear_only() {
  mpc::ModelRegistry registry;
  registry.add(mpc::make_model(testing::ShiftedLinear{}));  // named by its info()
  return registry;
}

TEST(CliLibrary, RegistryNamesAModelByItsInfoAndRefusesNull) {
  const mpc::ModelRegistry registry = shifted_linear_only();
  EXPECT_EQ(registry.names(), std::vector<std::string>{"shifted_linear"});
  EXPECT_EQ(registry.make("shifted_linear"), registry.make("shifted_linear"));  // one shared instance
  mpc::ModelRegistry empty;
  EXPECT_THROW(empty.add(std::shared_ptr<const mpc::Model>{}), std::invalid_argument);
}

TEST(CliLibrary, CommandsUseTheGivenRegistry) {
  const mpc::ModelRegistry registry = shifted_linear_only();
  const Output models = call(registry, {"models"});
  EXPECT_EQ(models.exit_code, 0) << models.err;
  EXPECT_NE(models.out.find("shifted_linear: linear plant with an additive parametric offset"), std::string::npos)
      << models.out;
  EXPECT_EQ(models.out.find("cstr"), std::string::npos) << models.out;

  const testing::TestFolder folder;
  const std::filesystem::path file = folder / "shifted.toml";
  std::ofstream(file) << R"([model]
name = "shifted_linear"
[parameters.offset]
distribution = "normal"
mean = 0.3
std = 0.1
[mpc]
nodes = 6
horizon = 1.0
sample_time = 0.1
final_time = 1.0
Q = [1.0, 1.0]
R = [1.0, 1.0]
x0 = [1.0, 0.0]
[mpc.terminal]
poles = [-1.0, -2.0]
level = 10.0
[study.gpc]
points = 4
order = 3
)";
  const std::filesystem::path out = folder / "run";
  const Output run = call(registry, {"run", file.string(), "--threads", "1", "--no-progress", "--out", out.string()});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_TRUE(std::filesystem::exists(out / "moments.csv"));
  EXPECT_NE(run.out.find("gPC on shifted_linear"), std::string::npos) << run.out;

  const Output cstr = call(registry, {"check", std::string(HPS_SOURCE_DIR) + "/models/cstr_paper.toml"});
  EXPECT_EQ(cstr.exit_code, 2);
  EXPECT_NE(cstr.err.find("model.name"), std::string::npos) << cstr.err;
  EXPECT_NE(cstr.err.find("shifted_linear"), std::string::npos) << cstr.err;  // the known models
}

}  // namespace
}  // namespace hps::cli
