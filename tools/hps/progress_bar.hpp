#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "hps/uq/study/run_observer.hpp"

namespace hps::cli {

// The program's progress report of a study: samples (or closed loops:
// set_unit) done/total, per second, ETA and failures so far. A live bar when
// `out` is a terminal (redrawn at most every 0.1 s), otherwise a line every
// 5 s — a log stays readable. One bar can serve studies run one after
// another (compare, converge, the estimates of hps risk).
class ProgressBar : public uq::RunObserver {
 public:
  explicit ProgressBar(std::FILE* out = stderr);
  // For tests: the terminal decision without asking the stream.
  ProgressBar(std::FILE* out, bool terminal) : out_(out), terminal_(terminal) {}

  // What is counted ("samples" by default; `hps risk`: "closed loops").
  void set_unit(std::string unit) { unit_ = std::move(unit); }

  void on_sample(const uq::RunProgress& progress) override;
  void on_finish(const uq::RunProgress& progress) override;

 private:
  void print(const uq::RunProgress& progress, bool final_line);

  std::FILE* out_;
  bool terminal_;
  std::string unit_ = "samples";
  double printed_at_ = 0.0;  // elapsed seconds of the last report
  std::int64_t printed_done_ = -1;
};

}  // namespace hps::cli
