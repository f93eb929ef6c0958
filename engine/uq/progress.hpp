#pragma once

#include <chrono>
#include <cstdint>

namespace hps::uq {

// Progress of a long study on stderr: samples done/total, samples/s, ETA and
// failures so far. A live bar on a terminal; otherwise a log line every few
// seconds. Called from the (serial) reducer only.
class Progress {
 public:
  Progress(std::int64_t total, bool enabled);
  void update(std::int64_t done, std::int64_t failed);
  void finish(std::int64_t done, std::int64_t failed);

 private:
  void print(std::int64_t done, std::int64_t failed, bool final_line);

  std::int64_t total_;
  std::int64_t printed_done_ = -1;
  bool enabled_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace hps::uq
