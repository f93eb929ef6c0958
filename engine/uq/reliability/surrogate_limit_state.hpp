#pragma once

#include <vector>

#include "hps/chaos/expansion.hpp"
#include "hps/chaos/germ.hpp"
#include "hps/uq/study/event.hpp"
#include "hps/uq/study/event_between_instants.hpp"
#include "hps/uq/reliability/limit_state.hpp"

namespace hps::uq::reliability {

// g̃(z): the event's worst margin on the gPC surrogate's trajectory at ξ(z)
// (a polynomial per point: cheap enough to sample by the hundred thousand),
// the watched row between instants included when the expansion has one
// (fitted on loops of scenario_for_event: the same margin as the loops').
class SurrogateLimitState final : public LimitState {
 public:
  // `expansion`'s outputs: quantity q at instant k in output q + quantities·k;
  // watched: its last quantity is the watched row.
  SurrogateLimitState(chaos::Expansion expansion, std::vector<chaos::Germ> germs, const Event& event,
                      int quantities, Eigen::VectorXd times, bool watched = false);
  int dimension() const override { return static_cast<int>(germs_.size()); }
  LimitStateValues evaluate(const Eigen::MatrixXd& z) override;

 private:
  chaos::Expansion expansion_;
  std::vector<chaos::Germ> germs_;
  Event event_;
  int quantities_;
  Eigen::VectorXd times_;
  bool watched_;
};

}  // namespace hps::uq::reliability
