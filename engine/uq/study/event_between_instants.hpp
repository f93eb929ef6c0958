#pragma once

// An event checked on the plant's integration grid (EventCheck::Integration)
// on a state: its closed loops run with the plant watching that state
// (mpc::PlantWatch), which adds one row to each loop's values, the state's
// extremum over every sample interval [t_{k−1}, t_k] inside the window, and
// the event's worst margin is taken over the instants and that row. An event
// on an input, or checked at the instants, needs no watch.

#include <Eigen/Core>

#include "hps/mpc/plant_watch.hpp"
#include "hps/uq/study/event.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// Whether the event's closed loops must watch the plant between instants.
bool checks_between_instants(const Event& event, const Scenario& scenario);

// The scenario whose closed loops watch what the event needs (its MPC
// options' plant_watch set; its quantities one more), or the scenario itself.
Scenario scenario_for_event(const Scenario& scenario, const Event& event);

// The event's worst margin on a loop of scenario_for_event(…, event):
// values (quantities × instants, the watched row last when watched) and
// watched_times (SampleResult's; empty when not watched). Instant k of the
// watched row counts when [t_{k−1}, t_k] meets the window (k = 0: t_0 in it);
// its time is where the extremum is. Without a watch, worst_margin.
EventMargin loop_margin(const Event& event, bool watched, const Eigen::Ref<const Eigen::MatrixXd>& values,
                        const Eigen::Ref<const Eigen::VectorXd>& times, const Eigen::Ref<const Eigen::VectorXd>& watched_times);

// The same on a flattened trajectory (the gPC expansion's outputs, quantity
// q at instant k in entry q + quantities·k, the watched row included); the
// time of a watched instant's margin is the instant's.
EventMargin loop_margin_flat(const Event& event, bool watched, const Eigen::Ref<const Eigen::VectorXd>& flat,
                             int quantities, const Eigen::Ref<const Eigen::VectorXd>& times);

}  // namespace hps::uq
