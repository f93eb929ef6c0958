#include "tools/hps/progress_bar.hpp"

#include <string>

#include <unistd.h>

namespace hps::cli {

ProgressBar::ProgressBar(std::FILE* out) : ProgressBar(out, isatty(fileno(out)) != 0) {}

void ProgressBar::on_sample(const uq::RunProgress& progress) {
  if (progress.elapsed_seconds - printed_at_ < (terminal_ ? 0.1 : 5.0)) return;
  print(progress, false);
}

void ProgressBar::on_finish(const uq::RunProgress& progress) {
  // A log line for the last state is enough once; a live bar needs its newline.
  if (terminal_ || progress.done != printed_done_) print(progress, true);
  printed_at_ = 0.0;  // the next study starts from its own clock
  printed_done_ = -1;
}

void ProgressBar::print(const uq::RunProgress& p, bool final_line) {
  printed_at_ = p.elapsed_seconds;
  printed_done_ = p.done;
  const double rate = p.elapsed_seconds > 0 ? static_cast<double>(p.done) / p.elapsed_seconds : 0.0;
  const double eta = rate > 0 ? static_cast<double>(p.total - p.done) / rate : 0.0;
  const auto done = static_cast<long long>(p.done), total = static_cast<long long>(p.total),
             failed = static_cast<long long>(p.failed);
  if (terminal_) {
    const int width = 30;
    const int filled = p.total > 0 ? static_cast<int>(width * p.done / p.total) : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '-');
    std::fprintf(out_, "\r[%s] %lld/%lld %s  %.1f/s  ETA %.0f s  %lld failed%s", bar.c_str(), done, total,
                 unit_.c_str(), rate, eta, failed, final_line ? "\n" : "");
  } else {
    std::fprintf(out_, "progress: %lld/%lld %s, %.1f %s/s, ETA %.0f s, %lld failed\n", done, total, unit_.c_str(), rate,
                 unit_.c_str(), eta, failed);
  }
  std::fflush(out_);
}

}  // namespace hps::cli
