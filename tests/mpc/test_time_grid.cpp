#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "hps/io/number_format.hpp"
#include "hps/mpc/mpc_problem.hpp"

// t_k = k·Δt prints as the decimal a user writes (k·Δt to 12 significant
// digits), in every file: the printed text is printf's "%.12g" of k·Δt, and
// reads back as the same double.
namespace {

std::string twelve_digits(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", t);
  return text;
}

TEST(TimeGrid, EveryInstantPrintsAsItsTwelveDigitDecimal) {
  for (const double dt : {0.1, 0.05, 0.025, 0.01, 0.001, 0.2, 0.5, 1.0 / 3.0, 7.0}) {
    hps::mpc::MpcProblem p;
    p.sample_time = dt;
    for (int k = 0; k <= 20000; ++k) {
      const double t = p.time_of_step(k);
      const std::string printed = hps::io::format_number(t);
      ASSERT_EQ(printed, twelve_digits(k * dt)) << "dt = " << dt << ", k = " << k;
      ASSERT_EQ(std::stod(printed), t);
    }
  }
  hps::mpc::MpcProblem p;
  p.sample_time = 0.1;
  EXPECT_EQ(hps::io::format_number(p.time_of_step(1)), "0.1");
  EXPECT_EQ(hps::io::format_number(p.time_of_step(1150)), "115");
  EXPECT_EQ(p.time_of_step(0), 0.0);
}

}  // namespace
