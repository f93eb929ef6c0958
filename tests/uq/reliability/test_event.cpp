#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hps/uq/reliability/event.hpp"

namespace {

namespace rel = hps::uq::reliability;

Eigen::VectorXd times() { return Eigen::VectorXd::LinSpaced(5, 0.0, 1.0); }

Eigen::MatrixXd values() {
  Eigen::MatrixXd v(2, 5);
  v << 0.0, 3.0, 1.0, 5.0, 2.0,  //
      -1.0, -4.0, 0.5, -2.0, 0.0;
  return v;
}

TEST(EventMargin, AboveTakesTheLargestExcess) {
  rel::Event e;
  e.quantity_index = 0;
  e.level = 4.0;
  const rel::EventMargin m = rel::worst_margin(e, values(), times());
  EXPECT_DOUBLE_EQ(m.margin, 1.0);
  EXPECT_DOUBLE_EQ(m.time, 0.75);
}

TEST(EventMargin, BelowTakesTheLargestShortfall) {
  rel::Event e;
  e.quantity_index = 1;
  e.direction = rel::EventDirection::Below;
  e.level = -3.0;
  const rel::EventMargin m = rel::worst_margin(e, values(), times());
  EXPECT_DOUBLE_EQ(m.margin, 1.0);  // −3 − (−4)
  EXPECT_DOUBLE_EQ(m.time, 0.25);
}

TEST(EventMargin, WindowKeepsItsInstantsOnly) {
  rel::Event e;
  e.quantity_index = 0;
  e.level = 4.0;
  e.window_start = 0.0;
  e.window_end = 0.5;  // instants 0, 0.25, 0.5: the 5 at 0.75 is outside
  const rel::EventMargin m = rel::worst_margin(e, values(), times());
  EXPECT_DOUBLE_EQ(m.margin, -1.0);
  EXPECT_DOUBLE_EQ(m.time, 0.25);
}

TEST(EventMargin, NonFiniteValuesDoNotCount) {
  rel::Event e;
  e.quantity_index = 0;
  e.level = 0.0;
  Eigen::MatrixXd v = values();
  v.row(0).tail(3).setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(rel::worst_margin(e, v, times()).margin, 3.0);
  v.row(0).setConstant(std::numeric_limits<double>::quiet_NaN());
  const rel::EventMargin none = rel::worst_margin(e, v, times());
  EXPECT_EQ(none.margin, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(none.time));
}

TEST(EventMargin, FlatLayoutAgrees) {
  rel::Event e;
  e.quantity_index = 1;
  e.level = 0.2;
  const Eigen::MatrixXd v = values();
  const Eigen::VectorXd flat = Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
  EXPECT_EQ(rel::worst_margin_flat(e, flat, 2, times()).margin, rel::worst_margin(e, v, times()).margin);
}

}  // namespace
