#pragma once

// The hps command-line program as a library entry point: a program of your
// own can register its models beside (or instead of) the built-in ones and
// offer every hps command on them:
//
//   int main(int argc, char** argv) {
//     hps::mpc::ModelRegistry models = hps::models::builtin_models();
//     models.add("my_plant", [] { return hps::mpc::make_model(MyPlant{}); });
//     return hps::cli::main(argc, argv, models);
//   }

#include "hps/mpc/model_registry.hpp"

namespace hps::cli {

// Parses the command line, runs one command with the models of `registry`
// (scenario files name them; `hps models` lists them) and returns the exit
// code: 0 success, 1 failed samples or loop, 2 bad input, 3 internal error.
// Prints the command's report on stdout and errors on stderr.
int main(int argc, char** argv, const mpc::ModelRegistry& registry);

}  // namespace hps::cli
