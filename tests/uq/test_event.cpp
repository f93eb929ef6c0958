#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hps/uq/study/event.hpp"
#include "hps/uq/study/event_between_instants.hpp"

namespace {

namespace uq = hps::uq;


Eigen::VectorXd times() { return Eigen::VectorXd::LinSpaced(5, 0.0, 1.0); }

Eigen::MatrixXd values() {
  Eigen::MatrixXd v(2, 5);
  v << 0.0, 3.0, 1.0, 5.0, 2.0,  //
      -1.0, -4.0, 0.5, -2.0, 0.0;
  return v;
}

TEST(EventMargin, AboveTakesTheLargestExcess) {
  uq::Event e;
  e.quantity_index = 0;
  e.level = 4.0;
  const uq::EventMargin m = uq::worst_margin(e, values(), times());
  EXPECT_DOUBLE_EQ(m.margin, 1.0);
  EXPECT_DOUBLE_EQ(m.time, 0.75);
}

TEST(EventMargin, BelowTakesTheLargestShortfall) {
  uq::Event e;
  e.quantity_index = 1;
  e.direction = uq::EventDirection::Below;
  e.level = -3.0;
  const uq::EventMargin m = uq::worst_margin(e, values(), times());
  EXPECT_DOUBLE_EQ(m.margin, 1.0);  // −3 − (−4)
  EXPECT_DOUBLE_EQ(m.time, 0.25);
}

TEST(EventMargin, WindowKeepsItsInstantsOnly) {
  uq::Event e;
  e.quantity_index = 0;
  e.level = 4.0;
  e.window_start = 0.0;
  e.window_end = 0.5;  // instants 0, 0.25, 0.5: the 5 at 0.75 is outside
  const uq::EventMargin m = uq::worst_margin(e, values(), times());
  EXPECT_DOUBLE_EQ(m.margin, -1.0);
  EXPECT_DOUBLE_EQ(m.time, 0.25);
}

TEST(EventMargin, NonFiniteValuesDoNotCount) {
  uq::Event e;
  e.quantity_index = 0;
  e.level = 0.0;
  Eigen::MatrixXd v = values();
  v.row(0).tail(3).setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(uq::worst_margin(e, v, times()).margin, 3.0);
  v.row(0).setConstant(std::numeric_limits<double>::quiet_NaN());
  const uq::EventMargin none = uq::worst_margin(e, v, times());
  EXPECT_EQ(none.margin, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(none.time));
}

TEST(EventMargin, FlatLayoutAgrees) {
  uq::Event e;
  e.quantity_index = 1;
  e.level = 0.2;
  const Eigen::MatrixXd v = values();
  const Eigen::VectorXd flat = Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
  EXPECT_EQ(uq::worst_margin_flat(e, flat, 2, times()).margin, uq::worst_margin(e, v, times()).margin);
}

// The watched row (the last): instant k stands for [t_{k−1}, t_k], which
// counts when it meets the window; its time is the extremum's.
TEST(EventMargin, WatchedRowCountsTheIntervalsThatMeetTheWindow) {
  uq::Event e;
  e.quantity_index = 0;
  e.level = 4.0;
  e.window_start = 0.3;  // meets [0.25, 0.5] and the intervals after it
  e.window_end = 0.6;    // meets [0.5, 0.75], not [0.75, 1]
  Eigen::MatrixXd v(3, 5);
  v.topRows(2) = values();
  v.row(2) << 9.0, 3.5, 4.5, 6.0, 8.0;
  const Eigen::VectorXd watched_times = (Eigen::VectorXd(5) << 0.0, 0.2, 0.4, 0.55, 0.9).finished();
  const uq::EventMargin m = uq::loop_margin(e, true, v, times(), watched_times);
  EXPECT_EQ(m.margin, 2.0);
  EXPECT_EQ(m.time, 0.55);
  // Without the watch, the instants only: 5 at t = 0.75 is outside the window.
  EXPECT_EQ(uq::loop_margin(e, false, v.topRows(2), times(), Eigen::VectorXd()).margin, -3.0);
  // The flattened form gives the margin with the instant's time.
  const Eigen::VectorXd flat = Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
  const uq::EventMargin f = uq::loop_margin_flat(e, true, flat, 3, times());
  EXPECT_EQ(f.margin, 2.0);
  EXPECT_EQ(f.time, 0.75);
  // Below: the smallest, and a NaN (a failed interval) does not count.
  e.direction = uq::EventDirection::Below;
  e.level = 5.0;
  v(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(uq::loop_margin(e, true, v, times(), watched_times).margin, 4.0);  // the instants' 1 at t = 0.5
}

}  // namespace
