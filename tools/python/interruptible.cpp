#include "tools/python/interruptible.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace hps::python {
namespace {

// A Python exception taken while the work winds down, raised again after.
class PendingError {
 public:
  PendingError() = default;
  PendingError(const PendingError&) = delete;
  PendingError& operator=(const PendingError&) = delete;
  ~PendingError() {
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(trace_);
  }
  bool set() const { return type_ != nullptr; }
  void take() { PyErr_Fetch(&type_, &value_, &trace_); }
  [[noreturn]] void raise() {
    PyErr_Restore(type_, value_, trace_);
    type_ = value_ = trace_ = nullptr;
    throw py::error_already_set();
  }

 private:
  PyObject *type_ = nullptr, *value_ = nullptr, *trace_ = nullptr;
};

}  // namespace

void run_interruptibly(PythonObserver& observer, const py::object& progress, double poll_seconds,
                       const std::function<void()>& work) {
  if (!(poll_seconds > 0.0) || !std::isfinite(poll_seconds)) {
    throw std::invalid_argument("poll_seconds: expected a positive number of seconds");
  }
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  std::exception_ptr failure, callback_failure;  // the work's; progress's when not a Python error
  PendingError pending;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard lock(mutex);
      done = true;
      finished.notify_all();
    });
    const auto poll = std::chrono::duration<double>(poll_seconds);
    std::int64_t reported = 0;
    for (;;) {
      {
        std::unique_lock lock(mutex);
        if (finished.wait_for(lock, poll, [&] { return done; })) break;
      }
      py::gil_scoped_acquire acquire;
      if (pending.set()) continue;
      if (PyErr_CheckSignals() != 0) {
        pending.take();
        observer.stop();
        continue;
      }
      if (!progress.is_none() && observer.reports() != reported) {
        reported = observer.reports();
        try {
          progress(observer.progress());
        } catch (py::error_already_set& e) {
          e.restore();
          pending.take();
          observer.stop();
        } catch (...) {
          // Not a Python error (a C++ exception of a cast): the same stop,
          // raised after the join (the worker must not be abandoned).
          callback_failure = std::current_exception();
          observer.stop();
          break;
        }
      }
    }
    worker.join();
  }
  if (pending.set()) pending.raise();
  if (callback_failure) std::rethrow_exception(callback_failure);
  if (failure) std::rethrow_exception(failure);
  if (!progress.is_none()) progress(observer.progress());
}

}  // namespace hps::python
