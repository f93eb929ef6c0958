#include "tools/hps_mpi/mpi_batch_spread.hpp"

#include <stdexcept>
#include <vector>

namespace hps::mpi {

MpiBatchSpread::MpiBatchSpread(MPI_Comm comm, bool& open) : comm_(comm), open_(open) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  open_ = true;
}

MpiBatchSpread::~MpiBatchSpread() { open_ = false; }

uq::reliability::LimitStateValues MpiBatchSpread::gather(const uq::reliability::LimitStateValues& share) {
  if (share.g.size() > (1 << 30)) throw std::invalid_argument("a batch share of more than 2^30 closed loops");
  const int mine = static_cast<int>(share.g.size());
  std::vector<int> counts(static_cast<std::size_t>(ranks_)), offsets(static_cast<std::size_t>(ranks_));
  MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
  long long total = 0;
  for (int r = 0; r < ranks_; ++r) {
    offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
    total += counts[static_cast<std::size_t>(r)];
    if (total > (1 << 30)) throw std::invalid_argument("a batch of more than 2^30 closed loops");
  }
  uq::reliability::LimitStateValues all;
  all.g.resize(static_cast<Eigen::Index>(total));
  all.time.resize(static_cast<Eigen::Index>(total));
  MPI_Allgatherv(share.g.data(), mine, MPI_DOUBLE, all.g.data(), counts.data(), offsets.data(), MPI_DOUBLE, comm_);
  MPI_Allgatherv(share.time.data(), mine, MPI_DOUBLE, all.time.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                 comm_);
  long long failed = share.failed_runs, failed_all = 0;
  MPI_Allreduce(&failed, &failed_all, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  all.failed_runs = failed_all;
  return all;
}

}  // namespace hps::mpi
