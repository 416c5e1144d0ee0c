#include "released_call.h"

#include <covariant/renderer/render_cancelled.h>

#include <chrono>
#include <exception>
#include <future>
#include <thread>

#include "errors.h"

namespace py = pybind11;

namespace covariant::python {

namespace {

// How often the waiting thread looks at signals and progress: Ctrl-C is seen within this.
constexpr auto kSlice = std::chrono::milliseconds(20);

// The largest fraction reported so far (tiles finish out of order on many threads).
void raiseTo(std::atomic<double>& fraction, double value) {
  double seen = fraction.load();
  while (value > seen && !fraction.compare_exchange_weak(seen, value)) {
  }
}

}  // namespace

void runReleased(const std::function<void(const WorkControl&)>& work, const py::object& progress) {
  std::atomic<bool> cancel{false};
  std::atomic<double> fraction{0.0};
  WorkControl control{&cancel, [&fraction](double f) { raiseTo(fraction, f); }};
  std::promise<void> finished;
  std::future<void> done = finished.get_future();
  std::thread worker([&] {
    try {
      work(control);
      finished.set_value();
    } catch (...) {
      finished.set_exception(std::current_exception());
    }
  });
  bool interrupted = false, declined = false;
  double reported = -1.0;
  for (;;) {
    bool ready = false;
    {
      py::gil_scoped_release release;
      ready = done.wait_for(kSlice) == std::future_status::ready;
    }
    if (ready) break;
    if (cancel.load()) continue;  // stopping: wait for the work to notice
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;  // the KeyboardInterrupt stays pending until we return
      cancel = true;
      continue;
    }
    const double now = fraction.load();
    if (!progress.is_none() && now > reported) {
      reported = now;
      try {
        const py::object answer = progress(now);
        declined = !answer.is_none() && !py::bool_(answer);
      } catch (py::error_already_set&) {
        cancel = true;
        worker.join();
        throw;
      }
      if (declined) cancel = true;
    }
  }
  worker.join();
  if (interrupted) throw py::error_already_set();
  try {
    done.get();
  } catch (const RenderCancelled&) {
    if (declined) throw Cancelled();
    throw;
  }
  if (!progress.is_none() && reported < 1.0) progress(1.0);
}

}  // namespace covariant::python
