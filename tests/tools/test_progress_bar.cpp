#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tools/hps/progress_bar.hpp"

// The program's progress report, fed by hand: when it writes and what.

namespace hps::cli {
namespace {

// What has been written to a stream so far.
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) text.push_back(static_cast<char>(c));
  return text;
}

uq::RunProgress at(std::int64_t done, double seconds, std::int64_t failed = 0) { return {done, 10, failed, seconds}; }

TEST(ProgressBar, LogsALineEveryFiveSecondsAndTheEndOnce) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressBar bar(f, false);
  bar.on_sample(at(1, 1.0));
  bar.on_sample(at(4, 6.0, 1));
  bar.on_sample(at(5, 9.0, 1));
  bar.on_sample(at(8, 11.0, 2));
  bar.on_sample(at(10, 12.0, 2));
  bar.on_finish(at(10, 12.0, 2));
  EXPECT_EQ(contents(f),
            "progress: 4/10 samples, 0.7 samples/s, ETA 9 s, 1 failed\n"
            "progress: 8/10 samples, 0.7 samples/s, ETA 3 s, 2 failed\n"
            "progress: 10/10 samples, 0.8 samples/s, ETA 0 s, 2 failed\n");
  // The last state was just logged: the end adds nothing; the next study
  // starts on its own clock.
  bar.on_sample(at(10, 15.0, 2));
  bar.on_finish(at(10, 15.0, 2));
  const std::string before = contents(f);
  bar.on_sample(at(5, 5.0));
  bar.on_finish(at(5, 5.0));
  EXPECT_EQ(contents(f).substr(before.size()), "progress: 5/10 samples, 1.0 samples/s, ETA 5 s, 0 failed\n");
  std::fclose(f);
}

TEST(ProgressBar, RedrawsALiveBarOnATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressBar bar(f, true);
  bar.on_sample(at(5, 0.05));  // too soon to redraw
  bar.on_sample(at(5, 2.0));
  bar.on_finish(at(10, 4.0));
  EXPECT_EQ(contents(f),
            "\r[###############---------------] 5/10 samples  2.5/s  ETA 2 s  0 failed"
            "\r[##############################] 10/10 samples  2.5/s  ETA 0 s  0 failed\n");
  std::fclose(f);
}

// `hps risk` counts closed loops, in batches: the unit is said.
TEST(ProgressBar, SaysWhatItCounts) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressBar bar(f, false);
  bar.set_unit("closed loops");
  bar.on_sample(at(4, 2.0));
  bar.on_finish(at(10, 5.0));
  EXPECT_EQ(contents(f), "progress: 10/10 closed loops, 2.0 closed loops/s, ETA 0 s, 0 failed\n");
  std::fclose(f);
}

}  // namespace
}  // namespace hps::cli
