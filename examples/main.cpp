// A program of your own with the whole hps command line: the built-in
// models plus ArmJoint. `arm_hps run arm_joint.toml` runs its study;
// `arm_hps models` lists it beside the built-in ones.

#include <hps/cli.hpp>
#include <hps/models/registry.hpp>
#include <hps/mpc/autodiff_model.hpp>

#include "arm_joint.hpp"

int main(int argc, char** argv) {
  hps::mpc::ModelRegistry models = hps::models::builtin_models();
  models.add(hps::mpc::make_model(ArmJoint{}));  // registered as "arm_joint", its info().name
  return hps::cli::main(argc, argv, models);
}
