#pragma once

#include <csignal>
#include <cstdint>

#include "hps/uq/study/run_observer.hpp"

namespace hps::cli {

// Ctrl-C as a request to stop, for a study or risk estimate that can stop
// and keep what it has run in its checkpoint: while an InterruptStop lives,
// the first SIGINT only sets a flag, which stop_requested() reports, and
// the study ends with uq::StudyStopped after the closed loops under way;
// the handler is then the default one again, so that a second Ctrl-C ends
// the process at once. Everything else is forwarded to `next` (may be
// null). One at a time.
class InterruptStop : public uq::RunObserver {
 public:
  explicit InterruptStop(uq::RunObserver* next);
  ~InterruptStop() override;
  InterruptStop(const InterruptStop&) = delete;
  InterruptStop& operator=(const InterruptStop&) = delete;

  void on_sample(const uq::RunProgress& progress) override;
  void on_finish(const uq::RunProgress& progress) override;
  void on_checkpoint(std::int64_t done, std::int64_t total) override;
  bool stop_requested() override;

 private:
  uq::RunObserver* next_;
  struct sigaction previous_ {};
};

}  // namespace hps::cli
