#pragma once

// Engine work run from Python so that Python stays in charge: the work runs
// on a thread of its own with the GIL released; the calling thread wakes
// every poll interval to let Python handle signals (Ctrl-C) and to report
// progress, and asks the work to stop (RunObserver::stop_requested) when
// Python raised. hps.run and hps.risk both run this way.

#include <atomic>
#include <cstdint>
#include <functional>

#include "hps/uq/study/run_observer.hpp"
#include "tools/python/bindings.hpp"

namespace hps::python {

// Progress for the waiting thread, and its request to stop.
class PythonObserver : public uq::RunObserver {
 public:
  void on_sample(const uq::RunProgress& p) override {
    done_.store(p.done);
    total_.store(p.total);
    failed_.store(p.failed);
    ++reports_;
  }
  bool stop_requested() override { return stop_.load(); }
  void stop() { stop_.store(true); }
  // (done, total, failed) of the last report.
  py::tuple progress() const { return py::make_tuple(done_.load(), total_.load(), failed_.load()); }
  // Reports so far: a new one is a change to tell, even when `done` is the
  // same (the next estimate of hps.risk starts again from zero).
  std::int64_t reports() const { return reports_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> done_{0}, total_{0}, failed_{0}, reports_{0};
};

// Runs `work` (which must tell `observer` how it advances and ask it
// whether to stop) as above: `progress` (None or a callable) is called with
// observer.progress() on the calling thread after each poll that saw a new
// report, and once more when the work has ended well. When Python raised
// (a signal's handler, or `progress`), the observer is told to stop, the
// work is waited for and that exception is raised (it wins over what the
// work threw, typically StudyStopped); else what the work threw is thrown.
// poll_seconds must be positive and finite (std::invalid_argument).
void run_interruptibly(PythonObserver& observer, const py::object& progress, double poll_seconds,
                       const std::function<void()>& work);

}  // namespace hps::python
