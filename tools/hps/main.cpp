// hps: uncertainty quantification of nonlinear MPC by the hybrid
// pseudo-spectral method, on the built-in models. Launched by mpirun (and
// built with MPI), `hps run` spreads its blocks over the ranks.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "hps/cli.hpp"
#include "hps/models/registry.hpp"
#ifdef HPS_WITH_MPI
#include "tools/hps_mpi/mpi_session.hpp"
#endif

int main(int argc, char** argv) {
#ifdef HPS_WITH_MPI
  if (hps::mpi::launched_by_mpi()) {
    try {
      hps::mpi::MpiSession session(argc, argv);
      return hps::cli::main(argc, argv, hps::models::builtin_models(), &session);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hps: error: %s\n", e.what());
      return 3;
    }
  }
#else
  // Each rank would run the whole study into the same folder.
  if (const char* size = std::getenv("OMPI_COMM_WORLD_SIZE"); size != nullptr && std::string(size) != "1") {
    std::fprintf(stderr, "hps: started as %s MPI ranks, but this hps was built without MPI (install "
                 "libopenmpi-dev, configure again); run it without mpirun\n", size);
    return 2;
  }
#endif
  return hps::cli::main(argc, argv, hps::models::builtin_models());
}
