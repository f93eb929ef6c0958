#pragma once

// A closed-loop event: one quantity (a state, in deviation coordinates, or an
// input) above or below a level at some recorded instant of a time window,
// or, checked on the integration grid, at any time of the window the plant's
// integrator sees (event_between_instants.hpp). Plain data, so that the
// Scenario can carry its events.

#include <limits>
#include <string>

#include <Eigen/Core>

namespace hps::uq {

enum class EventDirection { Above, Below };

// Where the quantity is compared with the level: at the sample instants t_k
// only, or also between them on the plant integrator's grid (its accepted
// steps and the extremum of its dense output between them). An input is held
// between instants: both are the same for it.
enum class EventCheck { Instants, Integration };

struct Event {
  std::string name;
  std::string quantity;     // a state or input name of the model
  int quantity_index = -1;  // its row in a closed loop's values: states, then inputs
  EventDirection direction = EventDirection::Above;
  double level = 0.0;
  // The closed loop's instants t_k with window_start ≤ t_k ≤ window_end
  // count; the default is the whole loop.
  double window_start = -std::numeric_limits<double>::infinity();
  double window_end = std::numeric_limits<double>::infinity();
  EventCheck check = EventCheck::Instants;
};

// The event's worst margin over its window and where it is: margin > 0 ⇔ the
// event happens (quantity − level above, level − quantity below, maximised
// over the window's instants). Non-finite values (a failed loop, from its
// failed instant on) do not count; with no finite value in the window the
// margin is −∞ and the instant NaN.
struct EventMargin {
  double margin = -std::numeric_limits<double>::infinity();
  double time = std::numeric_limits<double>::quiet_NaN();
};

// `values`: quantities × instants (a SampleResult's); `times`: the instants.
EventMargin worst_margin(const Event& event, const Eigen::Ref<const Eigen::MatrixXd>& values,
                         const Eigen::Ref<const Eigen::VectorXd>& times);

// The same on a flattened trajectory (quantity q at instant k in entry
// q + quantities·k, the gPC expansion's outputs).
EventMargin worst_margin_flat(const Event& event, const Eigen::Ref<const Eigen::VectorXd>& flat, int quantities,
                              const Eigen::Ref<const Eigen::VectorXd>& times);

// Whether instant t lies in the event's window.
inline bool in_window(const Event& event, double t) { return t >= event.window_start && t <= event.window_end; }

const char* direction_name(EventDirection direction);
const char* check_name(EventCheck check);

}  // namespace hps::uq
