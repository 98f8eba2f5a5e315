// The extension module teachbench._core: errors, the version, the long-call
// machinery and the conversions (common.h); the bindings themselves are in
// py_*.cc. docs/python.md is the walk-through.
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "engine/core/error.h"
#include "engine/core/version.h"
#include "engine/workflows/workflows.h"
#include "python/src/common.h"

namespace tbpy {

namespace {

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// obj as a float64 C-contiguous array, refusing what is not numbers.
py::array_t<double, py::array::c_style> NumericArray(const py::handle& obj, const std::string& what) {
  if (obj.is_none()) tb::ThrowUserError(what, "", "expected numbers, got None");
  py::object o = py::reinterpret_borrow<py::object>(obj);
  if (!py::isinstance<py::array>(o)) {
    try {
      o = py::module_::import("numpy").attr("asarray")(o);
    } catch (py::error_already_set& e) {
      tb::ThrowUserError(what, "", std::string("expected numbers (") + e.what() + ")");
    }
  }
  py::array a = py::reinterpret_borrow<py::array>(o);
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    tb::ThrowUserError(what, "",
                       "expected numbers, got dtype " + py::str(a.dtype()).cast<std::string>() + " " + ShapeText(a));
  return py::array_t<double, py::array::c_style>::ensure(a);
}

}  // namespace

void CheckSignals() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

void RunLongCall(const py::object& progress, const std::function<void(LongCallState&)>& work) {
  LongCallState state;
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::exception_ptr error;
  std::thread worker([&] {
    try {
      work(state);
    } catch (const Cancelled&) {
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
    }
    cv.notify_all();
  });
  std::optional<py::error_already_set> raised;
  double reported = -1.0;
  for (;;) {
    bool finished = false;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex);
      finished = cv.wait_for(lock, std::chrono::milliseconds(10), [&] { return done; });
    }
    if (!raised) {
      try {
        CheckSignals();
        const double f = state.fraction();
        if (!progress.is_none() && f >= 0 && f != reported) {
          reported = f;
          progress(f);
        }
      } catch (py::error_already_set& e) {
        raised.emplace(std::move(e));
        state.cancel();
      }
    }
    if (finished) break;
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (raised) throw std::move(*raised);
  if (error) std::rethrow_exception(error);
}

py::object JsonToPy(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

std::string PyToJson(const py::handle& obj) {
  return py::module_::import("json").attr("dumps")(obj).cast<std::string>();
}

Eigen::VectorXd ToVector(const py::handle& obj, const std::string& what, Eigen::Index expected,
                         const std::string& names) {
  // the fast path: a float64 vector (a control loop's joint targets)
  if (py::isinstance<py::array_t<double>>(obj)) {
    py::array_t<double> a = py::reinterpret_borrow<py::array_t<double>>(obj);
    if (a.ndim() == 1 && (expected < 0 || a.shape(0) == expected)) {
      Eigen::VectorXd v(a.shape(0));
      auto r = a.unchecked<1>();
      for (py::ssize_t i = 0; i < a.shape(0); ++i) {
        v[i] = r(i);
        if (!std::isfinite(v[i]))
          tb::ThrowUserError(what, "", "element " + std::to_string(i) + " is not a finite number");
      }
      return v;
    }
  }
  py::array_t<double, py::array::c_style> a = NumericArray(obj, what);
  if (a.ndim() != 1 || (expected >= 0 && a.shape(0) != expected)) {
    std::string want = expected >= 0 ? "expected " + std::to_string(expected) + " numbers" : "expected a 1-D array";
    if (!names.empty()) want += " (" + names + ")";
    tb::ThrowUserError(what, "", want + ", got shape " + ShapeText(a));
  }
  Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) tb::ThrowUserError(what, "", "element " + std::to_string(i) + " is not a finite number");
  return v;
}

Eigen::MatrixXd ToMatrix(const py::handle& obj, const std::string& what, Eigen::Index cols, bool column_ok) {
  py::array_t<double, py::array::c_style> a = NumericArray(obj, what);
  if (a.ndim() == 1 && column_ok) {
    if (cols >= 0 && cols != 1) tb::ThrowUserError(what, "", "expected " + std::to_string(cols) + " columns, got shape " + ShapeText(a));
  } else if (a.ndim() != 2 || (cols >= 0 && a.shape(1) != cols)) {
    tb::ThrowUserError(what, "",
                       (cols >= 0 ? "expected shape (N, " + std::to_string(cols) + ")" : std::string("expected a 2-D array")) +
                           ", got shape " + ShapeText(a));
  }
  const Eigen::Index rows = a.shape(0), c = a.ndim() == 1 ? 1 : a.shape(1);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::MatrixXd m = Eigen::Map<const RowMajor>(a.data(), rows, c);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index k = 0; k < c; ++k)
      if (!std::isfinite(m(r, k)))
        tb::ThrowUserError(what, "", "row " + std::to_string(r) + ", column " + std::to_string(k) + " is not a finite number");
  return m;
}

bool IsPath(const py::handle& obj) {
  if (py::isinstance<py::str>(obj)) return true;
  static py::object path_like = py::module_::import("os").attr("PathLike");
  return py::isinstance(obj, path_like);
}

std::string PathString(const py::handle& obj) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  return py::module_::import("os").attr("fspath")(obj).cast<std::string>();
}

py::array_t<double> ToNumpy(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> ToNumpy(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) w(r, c) = m(r, c);
  return a;
}

}  // namespace tbpy

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() =
      "teachbench's engine as a Python library (the extension module behind `import teachbench`; "
      "see help(teachbench) and docs/python.md). Units are SI: metres, radians, seconds, newtons.";
  tb::RegisterWorkflows();  // every replay-script driver, as the CLI registers them before reading a script
  m.attr("__version__") = tb::ProgramVersion();
  static py::exception<tb::UserError> error(m, "Error", PyExc_ValueError);
  error.doc() =
      "Bad input to teachbench: a file, an option or an array it cannot use. A ValueError whose message is the "
      "one line the command line prints after 'teachbench: error: ' (FILE: PLACE: what to fix).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const tb::UserError& e) {
      error(e.what());
    } catch (const std::filesystem::filesystem_error& e) {
      // a path the system refuses (too long, not readable): the CLI's exit 2 too
      error(e.what());
    }
  });
  tbpy::BindSimulation(m);
  tbpy::BindDmp(m);
  tbpy::BindWorkflows(m);
  tbpy::BindAmi(m);
  tbpy::BindRecording(m);
}
