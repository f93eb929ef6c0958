#pragma once

#include <mpi.h>

#include <memory>

#include "hps/cli.hpp"

namespace hps::mpi {

// True when this process was started by an MPI launcher: Open MPI's mpirun
// sets OMPI_COMM_WORLD_SIZE, a PMIx launcher (srun --mpi=pmix) PMIX_RANK.
// A plain `hps run` never initializes MPI.
bool launched_by_mpi();

// MPI from MPI_Init_thread (MPI_THREAD_SERIALIZED: rank 0 talks on a thread
// of its own, workers from their flow graph's threads, one at a time) to
// MPI_Finalize, as the program's cli::Distribution. Throws
// std::runtime_error when MPI cannot give that thread level.
class MpiSession : public cli::Distribution {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession() override;
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const override { return rank_; }
  int ranks() const override { return ranks_; }
  Agreement agree(bool ok) override;
  std::unique_ptr<uq::BlockExchange> exchange() override;
  std::unique_ptr<uq::reliability::BatchSpread> batch_spread() override;
  void failed(int exit_code) override;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;  // our own, so no library's messages mix with ours
  int rank_ = 0, ranks_ = 1;
  bool open_ = false;  // a study is under way (MpiExchange)
};

}  // namespace hps::mpi
