#pragma once

#include <mpi.h>

#include "hps/uq/reliability/batch_spread.hpp"

namespace hps::mpi {

// uq::reliability::BatchSpread over MPI ranks: each rank's share of a batch
// (margins, instants) gathered to every rank with MPI_Allgatherv, failed
// loops summed with MPI_Allreduce. Called from the estimator's thread only.
// While it exists, `open` is set: a rank that fails ends them all
// (MpiSession::failed), since the others would wait for it.
class MpiBatchSpread final : public uq::reliability::BatchSpread {
 public:
  MpiBatchSpread(MPI_Comm comm, bool& open);
  ~MpiBatchSpread() override;
  MpiBatchSpread(const MpiBatchSpread&) = delete;
  MpiBatchSpread& operator=(const MpiBatchSpread&) = delete;

  int index() const override { return rank_; }
  int count() const override { return ranks_; }
  uq::reliability::LimitStateValues gather(const uq::reliability::LimitStateValues& share) override;

 private:
  MPI_Comm comm_;
  bool& open_;
  int rank_ = 0, ranks_ = 1;
};

}  // namespace hps::mpi
