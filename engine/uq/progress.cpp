#include "engine/uq/progress.hpp"

#include <cstdio>
#include <string>

#include <unistd.h>

namespace hps::uq {

Progress::Progress(std::int64_t total, bool enabled)
    : total_(total),
      enabled_(enabled),
      terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(std::int64_t done, std::int64_t failed) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (terminal_ ? 0.1 : 5.0)) return;
  last_ = now;
  print(done, failed, false);
}

void Progress::finish(std::int64_t done, std::int64_t failed) {
  // A log line for the last state is enough once; a live bar needs its newline.
  if (enabled_ && (terminal_ || done != printed_done_)) print(done, failed, true);
}

void Progress::print(std::int64_t done, std::int64_t failed, bool final_line) {
  printed_done_ = done;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
  char text[200];
  if (terminal_) {
    const int width = 30;
    const int filled = total_ > 0 ? static_cast<int>(width * done / total_) : width;
    std::string bar(filled, '#');
    bar.resize(width, '-');
    std::snprintf(text, sizeof text, "\r[%s] %lld/%lld samples  %.1f/s  ETA %.0f s  %lld failed%s", bar.c_str(),
                  static_cast<long long>(done), static_cast<long long>(total_), rate, eta,
                  static_cast<long long>(failed), final_line ? "\n" : "");
  } else {
    std::snprintf(text, sizeof text, "progress: %lld/%lld samples, %.1f samples/s, ETA %.0f s, %lld failed\n",
                  static_cast<long long>(done), static_cast<long long>(total_), rate, eta,
                  static_cast<long long>(failed));
  }
  std::fputs(text, stderr);
  std::fflush(stderr);
}

}  // namespace hps::uq
