#pragma once

#include <memory>
#include <vector>

#include "hps/chaos/germ.hpp"
#include "hps/uq/study/event.hpp"
#include "hps/uq/study/event_between_instants.hpp"
#include "hps/uq/reliability/limit_state.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq::reliability {

// g(z) = the event's worst margin over its window in the closed loop at
// θ(ξ(z)) (at the instants, or on the integration grid too:
// event_between_instants.hpp): a batch of points runs on a TBB arena of `threads` workers, each
// with its own closed loop (a closed loop does not depend on what its worker
// ran before), so the values are the same for any thread count.
class ClosedLoopLimitState final : public LimitState {
 public:
  // threads ≥ 1.
  ClosedLoopLimitState(const Scenario& scenario, const Event& event, int threads);
  ~ClosedLoopLimitState() override;

  int dimension() const override { return scenario_.dimension(); }
  LimitStateValues evaluate(const Eigen::MatrixXd& z) override;
  Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const override;

  // Closed loops run so far.
  std::int64_t runs() const { return runs_; }

 private:
  struct Workers;
  Scenario scenario_;  // scenario_for_event's
  Event event_;
  bool watched_;
  std::vector<chaos::Germ> germs_;
  Eigen::VectorXd times_;
  int quantities_;
  std::unique_ptr<Workers> workers_;
  std::int64_t runs_ = 0, failed_ = 0;
};

}  // namespace hps::uq::reliability
