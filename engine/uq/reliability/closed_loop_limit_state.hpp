#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "hps/chaos/germ.hpp"
#include "hps/uq/study/event.hpp"
#include "hps/uq/study/event_between_instants.hpp"
#include "hps/uq/reliability/limit_state.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq::reliability {

// The events' worst margins over their windows in the closed loop at
// θ(ξ(z)), every event on the same loop (at the instants, or on the
// integration grid too: event_between_instants.hpp). A batch of points runs
// on a TBB arena of `threads` workers, each with its own closed loop (a
// closed loop does not depend on what its worker ran before), so the values
// are the same for any thread count.
//
// A loop watches at most one state between instants (mpc::PlantWatch), so
// the events may ask for one watch at most (closed_loop_groups); a watch
// only observes the plant's integrator, so an event checked at the instants
// gets the very bits it gets from loops that watch nothing.
class ClosedLoopEvents final : public EventLimitStates {
 public:
  // threads ≥ 1; events of one closed_loop_groups group, else std::invalid_argument.
  ClosedLoopEvents(const Scenario& scenario, std::vector<Event> events, int threads);
  ~ClosedLoopEvents() override;

  int dimension() const override { return scenario_.dimension(); }
  int events() const override { return static_cast<int>(events_.size()); }
  std::vector<LimitStateValues> evaluate(const Eigen::MatrixXd& z) override;
  Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const override;

  // Closed loops run so far.
  std::int64_t runs() const { return runs_; }

  // Asked before each closed loop of a batch is started, one call at a time
  // (from the batch's workers): true lets the loops under way finish, starts
  // no other and makes evaluate() throw StudyStopped, the batch's values
  // dropped (runs() does not count them). Empty: never asked.
  void stop_when(std::function<bool()> stop_requested) { stop_requested_ = std::move(stop_requested); }

 private:
  struct Workers;
  Scenario scenario_;  // with the events' watch, if any
  std::vector<Event> events_;
  std::vector<char> watched_;  // per event: its margin takes the watched row too
  std::vector<chaos::Germ> germs_;
  Eigen::VectorXd times_;
  int quantities_;
  std::unique_ptr<Workers> workers_;
  std::function<bool()> stop_requested_;
  std::int64_t runs_ = 0;
};

// The events split into groups that one set of closed loops answers each:
// the events checked on the integration grid by the state they watch, its
// direction and window (one group per distinct watch, in the order of each
// group's first event), the others with the first group (one group when no
// event needs a watch). Indices into `events`, ascending in each group.
std::vector<std::vector<std::size_t>> closed_loop_groups(const Scenario& scenario, const std::vector<const Event*>& events);

// g(z) = one event's worst margin: ClosedLoopEvents of that event alone.
class ClosedLoopLimitState final : public LimitState {
 public:
  // threads ≥ 1.
  ClosedLoopLimitState(const Scenario& scenario, const Event& event, int threads)
      : loops_(scenario, {event}, threads) {}

  int dimension() const override { return loops_.dimension(); }
  LimitStateValues evaluate(const Eigen::MatrixXd& z) override { return std::move(loops_.evaluate(z).front()); }
  Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const override { return loops_.parameters(z); }

  // Closed loops run so far.
  std::int64_t runs() const { return loops_.runs(); }

 private:
  ClosedLoopEvents loops_;
};

}  // namespace hps::uq::reliability
