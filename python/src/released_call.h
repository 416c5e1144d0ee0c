#pragma once

// Long C++ work called from Python: it runs on a worker thread with the GIL released, while the
// calling thread keeps the GIL in short slices to see Ctrl-C and to report progress, so that
// Python's own signal handler and the caller's progress callback run where Python expects them.

#include <pybind11/pybind11.h>

#include <atomic>
#include <functional>

namespace covariant::python {

// What the work is handed: a flag to poll (RenderSettings::cancel) and a progress sink that any
// thread may call.
struct WorkControl {
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(double fractionDone)> progress;
};

// Runs work(control) to completion. Ctrl-C (a pending SIGINT) sets the cancel flag, waits for the
// work to stop and raises KeyboardInterrupt; `progress` (None or a callable taking the fraction
// done) is called on this thread, and when it returns False the work is cancelled and
// covariant.Cancelled is raised. Exceptions of the work are rethrown here.
void runReleased(const std::function<void(const WorkControl&)>& work,
                 const pybind11::object& progress);

}  // namespace covariant::python
