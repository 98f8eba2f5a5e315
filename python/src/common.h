// What every binding file of the teachbench Python package shares: pybind11,
// the conversions between NumPy and Eigen that check what they are given, the
// JSON the engine returns as Python objects, and LongCall, which runs a long
// engine call with the GIL released, reports its progress to a Python
// callable and stops it on Ctrl-C. pybind11's headers are included here and
// in python/src/*.cc alone.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace tbpy {

namespace py = pybind11;

// Thrown on the worker side of a LongCall once it is cancelled (Ctrl-C or the
// progress callable raised): unwinds the engine call; the caller re-raises
// the Python exception instead.
struct Cancelled {};

// The state a long call's work shares with the waiting Python thread.
class LongCallState {
 public:
  // The fraction done (0..1), for the progress callable.
  void report(double fraction) { fraction_.store(fraction, std::memory_order_relaxed); }
  // Throws Cancelled once the call is cancelled.
  void checkpoint() const {
    if (cancelled()) throw Cancelled{};
  }
  bool cancelled() const { return cancel_.load(std::memory_order_relaxed); }
  // For engine calls that take a cancel flag.
  const std::atomic<bool>* cancelFlag() const { return &cancel_; }
  double fraction() const { return fraction_.load(std::memory_order_relaxed); }
  void cancel() { cancel_.store(true, std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancel_{false};
  std::atomic<double> fraction_{-1.0};
};

// Runs `work` on a worker thread while the calling thread waits with the GIL
// released, waking every 10 ms to run Python's signal handlers (Ctrl-C raises
// KeyboardInterrupt there) and to call `progress(fraction)` when the fraction
// changed. When either raises, the work is cancelled (state.cancel()), joined,
// and the Python exception propagates; otherwise the work's exception
// (UserError -> teachbench.Error) or its result. `progress` may be None.
void RunLongCall(const py::object& progress, const std::function<void(LongCallState&)>& work);

// Raises KeyboardInterrupt (or what the signal handler raised) when a signal
// is pending; call with the GIL held.
void CheckSignals();

// json.loads(text): the engine's JSON as dicts, lists, floats (bit for bit:
// the engine writes round-trip digits and Python reads them exactly).
py::object JsonToPy(const std::string& text);
// json.dumps(obj) (for dicts of joint values and the like).
std::string PyToJson(const py::handle& obj);

// A float64 vector from a NumPy array or a sequence of numbers. Throws
// UserError "WHAT: expected N numbers (NAMES), got shape (..)" for another
// shape (`expected` < 0: any length), "WHAT: expected numbers, got dtype X" for
// strings or objects, "WHAT: element K is not a finite number" for NaN/inf.
Eigen::VectorXd ToVector(const py::handle& obj, const std::string& what, Eigen::Index expected = -1,
                         const std::string& names = "");
// A float64 matrix (rows x cols) from a 2-D array (a 1-D one is one column when
// `column_ok`). Same messages; `cols` < 0: any.
Eigen::MatrixXd ToMatrix(const py::handle& obj, const std::string& what, Eigen::Index cols = -1,
                         bool column_ok = false);
// True for str and os.PathLike (a file), false for data.
bool IsPath(const py::handle& obj);
std::string PathString(const py::handle& obj);

// A copy of `v` as a new NumPy array (n,).
py::array_t<double> ToNumpy(const Eigen::VectorXd& v);
py::array_t<double> ToNumpy(const Eigen::MatrixXd& m);

// The binding files' registration functions (module.cc calls them in order).
void BindSimulation(py::module_& m);
void BindDmp(py::module_& m);
void BindWorkflows(py::module_& m);  // bed_bathing, replay, teachme, skeleton
void BindAmi(py::module_& m);
void BindRecording(py::module_& m);

}  // namespace tbpy
