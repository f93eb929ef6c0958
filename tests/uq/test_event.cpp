#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hps/uq/study/event.hpp"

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

}  // namespace
