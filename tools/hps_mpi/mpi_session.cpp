#include "tools/hps_mpi/mpi_session.hpp"

#include <cstdlib>
#include <stdexcept>

#include "tools/hps_mpi/mpi_batch_spread.hpp"
#include "tools/hps_mpi/mpi_exchange.hpp"

namespace hps::mpi {

bool launched_by_mpi() { return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr; }

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw std::runtime_error("MPI gives no MPI_THREAD_SERIALIZED (threads taking turns), which hps needs");
  }
  MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
}

MpiSession::~MpiSession() {
  MPI_Comm_free(&comm_);
  MPI_Finalize();
}

cli::Distribution::Agreement MpiSession::agree(bool ok) {
  const int mine[2] = {ok ? 1 : 0, rank_ == 0 && !ok ? 0 : 1};
  int least[2] = {0, 0};
  MPI_Allreduce(mine, least, 2, MPI_INT, MPI_MIN, comm_);
  return {least[0] != 0, least[1] != 0};
}

std::unique_ptr<uq::BlockExchange> MpiSession::exchange() { return std::make_unique<MpiExchange>(comm_, open_); }

std::unique_ptr<uq::reliability::BatchSpread> MpiSession::batch_spread() {
  return std::make_unique<MpiBatchSpread>(comm_, open_);
}

void MpiSession::failed(int exit_code) {
  // The others may be waiting for this rank: end them all (mpirun reports
  // which rank called MPI_Abort and returns its code).
  if (open_ && ranks_ > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
}

}  // namespace hps::mpi
