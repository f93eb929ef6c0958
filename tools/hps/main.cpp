// hps: uncertainty quantification of nonlinear MPC by the hybrid
// pseudo-spectral method, on the built-in models.

#include "hps/models/registry.hpp"
#include "hps/cli.hpp"

int main(int argc, char** argv) { return hps::cli::main(argc, argv, hps::models::builtin_models()); }
