#include "tools/hps/interrupt_stop.hpp"

#include <atomic>
#include <stdexcept>

namespace hps::cli {
namespace {

// Set by the signal handler, read by the study's threads.
std::atomic<bool> interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch a lock-free atomic");
std::atomic<bool> installed{false};

extern "C" void on_interrupt(int) { interrupted.store(true); }

}  // namespace

InterruptStop::InterruptStop(uq::RunObserver* next) : next_(next) {
  if (installed.exchange(true)) throw std::logic_error("InterruptStop: one at a time");
  interrupted.store(false);
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;  // the second Ctrl-C: the default, the end
  sigaction(SIGINT, &action, &previous_);
}

InterruptStop::~InterruptStop() {
  sigaction(SIGINT, &previous_, nullptr);
  installed.store(false);
}

void InterruptStop::on_sample(const uq::RunProgress& progress) {
  if (next_) next_->on_sample(progress);
}

void InterruptStop::on_finish(const uq::RunProgress& progress) {
  if (next_) next_->on_finish(progress);
}

void InterruptStop::on_checkpoint(std::int64_t done, std::int64_t total) {
  if (next_) next_->on_checkpoint(done, total);
}

bool InterruptStop::stop_requested() { return interrupted.load() || (next_ && next_->stop_requested()); }

}  // namespace hps::cli
