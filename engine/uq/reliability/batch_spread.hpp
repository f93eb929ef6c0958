#pragma once

// A batch of closed loops shared among processes (MPI ranks): each runs its
// share of the batch's columns and every process gets the values of all, so
// that every process's estimator goes on with the same numbers. The engine
// knows nothing of how processes talk; the program supplies the gathering
// (tools/hps_mpi/). A closed loop's value does not depend on the process
// that ran it, so the estimate has the bits of one process.

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "hps/uq/reliability/limit_state.hpp"

namespace hps::uq::reliability {

class BatchSpread {
 public:
  virtual ~BatchSpread() = default;
  virtual int index() const = 0;  // this process, 0 ≤ index < count
  virtual int count() const = 0;
  // Collective (every process calls it, batch after batch): each passes the
  // values of its share; returns every share's, concatenated in process
  // order, with failed_runs summed.
  virtual LimitStateValues gather(const LimitStateValues& share) = 0;
};

// Process `index` of `count` runs the columns [first, end) of a batch of n
// (contiguous shares, as even as they can be).
std::pair<Eigen::Index, Eigen::Index> batch_share(Eigen::Index n, int index, int count);

// The inner events' limit states on this process's share of each batch,
// the rest from the others through `spread` (one gather per event, in event
// order, on every process).
class SpreadEventLimitStates final : public EventLimitStates {
 public:
  SpreadEventLimitStates(EventLimitStates& inner, BatchSpread& spread) : inner_(inner), spread_(spread) {}
  int dimension() const override { return inner_.dimension(); }
  int events() const override { return inner_.events(); }
  std::vector<LimitStateValues> evaluate(const Eigen::MatrixXd& z) override;
  Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const override { return inner_.parameters(z); }

 private:
  EventLimitStates& inner_;
  BatchSpread& spread_;
};

}  // namespace hps::uq::reliability
