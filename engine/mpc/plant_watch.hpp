#pragma once

// What the plant watches between sample instants: the extremum of one state
// over each sample interval, on the integrator's own grid. Off by default, so
// a plant that nobody asks to watch does no work per step.

#include <limits>

namespace hps::mpc {

struct PlantWatch {
  int state = -1;        // the watched state's index (deviation coordinates); -1: nothing watched
  bool maximum = true;   // its largest value over the interval, else its smallest
  // Only loop times from ≤ t ≤ to count.
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
  // Between the integrator's accepted steps too: the extremum of the
  // Dormand–Prince dense-output interpolant of each step (Brent's method where
  // the step holds one); else the accepted steps' end points only.
  bool interpolate = true;

  bool active() const { return state >= 0; }
};

// The extremum over one interval and where it is (NaN when no time of the
// interval is in the watched part).
struct WatchedExtremum {
  double value = std::numeric_limits<double>::quiet_NaN();
  double time = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace hps::mpc
