// teachbench.Recording: a recording folder read by the engine's reader
// (engine/recording/recording.h), its streams as NumPy arrays that view the
// loaded data (no per-element copy), with the times the CSV export gives.
#include <memory>

#include "engine/core/error.h"
#include "engine/recording/export.h"
#include "engine/recording/recording.h"
#include "python/src/common.h"

namespace tbpy {

namespace {

class PyRecording {
 public:
  explicit PyRecording(const std::string& dir) : dir_(dir) {
    py::gil_scoped_release release;
    rec_ = std::make_shared<tb::Recording>(tb::Recording::Open(dir));
  }
  const tb::Recording& rec() const {
    if (!rec_) tb::ThrowUserError(dir_, "", "the recording is closed (Recording.close() was called); open it again");
    return *rec_;
  }
  std::shared_ptr<const tb::Recording> shared() const {
    rec();
    return rec_;
  }
  int stream(const std::string& name) const {
    const int i = rec().findStream(name);
    if (i < 0) rec().data(name);  // throws "DIR: no stream 'NAME' (streams: ...)"
    return i;
  }
  void close() { rec_.reset(); }
  bool closed() const { return !rec_; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::shared_ptr<const tb::Recording> rec_;
};

// A read-only view of columns [c0, c0 + n) of a stream's row-major data; the
// array keeps the loaded recording alive.
py::array View(const std::shared_ptr<const tb::Recording>& rec, int stream, Eigen::Index c0, Eigen::Index n, bool vector) {
  const tb::StreamData& d = rec->data(stream);
  auto* keep = new std::shared_ptr<const tb::Recording>(rec);
  py::capsule owner(keep, [](void* p) { delete static_cast<std::shared_ptr<const tb::Recording>*>(p); });
  const py::ssize_t row_stride = py::ssize_t(d.cols()) * py::ssize_t(sizeof(double));
  const double* data = d.rows() > 0 ? d.data() + c0 : nullptr;
  static const double kEmpty = 0.0;
  if (!data) data = &kEmpty;
  py::array a = vector ? py::array(py::dtype::of<double>(), {py::ssize_t(d.rows())}, {row_stride}, data, owner)
                       : py::array(py::dtype::of<double>(), {py::ssize_t(d.rows()), py::ssize_t(n)},
                                   {row_stride, py::ssize_t(sizeof(double))}, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::tuple StreamArrays(const PyRecording& r, const std::string& name) {
  const int i = r.stream(name);
  const auto rec = r.shared();
  const tb::StreamInfo& s = rec->stream(i);
  const Eigen::Index cols = rec->data(i).cols();
  if (tb::StartsWithTime(s) && cols >= 1)
    return py::make_tuple(View(rec, i, 0, 1, true), View(rec, i, 1, cols - 1, false));
  return py::make_tuple(ToNumpy(Eigen::VectorXd(tb::StreamRowTimes(*rec, i))), View(rec, i, 0, cols, false));
}

std::vector<std::string> ValueColumns(const PyRecording& r, const std::string& name) {
  const tb::StreamInfo& s = r.rec().stream(r.stream(name));
  return std::vector<std::string>(s.columns.begin() + (tb::StartsWithTime(s) && !s.columns.empty() ? 1 : 0),
                                  s.columns.end());
}

}  // namespace

void BindRecording(py::module_& m) {
  py::class_<PyRecording> c(m, "Recording", R"doc(
A recording folder (meta.json + one binary file per stream + markers), as
`dmp run --out`, `replay` and the GUI write it, read whole into memory.

Recording(path): raises teachbench.Error for broken metadata or files; a
row cut off by a killed writer is dropped and reported by `truncated`.
stream(name) returns NumPy arrays that view the loaded data (no copy per
element; read-only); close() lets the data go once no array views it.
Use it as a context manager to close it.)doc");
  c.def(py::init([](const py::object& path) { return std::make_unique<PyRecording>(PathString(path)); }),
        py::arg("path"));
  c.def_property_readonly("path", &PyRecording::dir, "The recording folder.");
  c.def_property_readonly("streams", [](const PyRecording& r) {
    std::vector<std::string> out;
    for (int i = 0; i < r.rec().streamCount(); ++i) out.push_back(r.rec().stream(i).name);
    return out;
  }, "The numeric streams' names in declaration order, e.g. \"time\", \"joint_positions.sawyer\".");
  c.def_property_readonly("meta", [](const PyRecording& r) { return JsonToPy(r.rec().metaText()); },
                          "meta.json as a dict (format, version, scene, seed, rates_hz, streams, attributes, ...).");
  c.def_property_readonly("markers", [](const PyRecording& r) {
    py::list out;
    for (const tb::Marker& k : r.rec().markers()) {
      py::dict d;
      d["t"] = k.t;
      d["text"] = k.text;
      out.append(d);
    }
    return out;
  }, "The event markers: a list of {\"t\": simulated s, \"text\": str}.");
  c.def_property_readonly("complete", [](const PyRecording& r) { return r.rec().isComplete(); },
                          "False when the writer never closed it (killed, crashed, still running).");
  c.def_property_readonly("truncated", [](const PyRecording& r) { return r.rec().truncated(); },
                          "True when a file ended in a cut-off row (dropped) or holds fewer rows than meta.json says.");
  c.def_property_readonly("truncation_message", [](const PyRecording& r) { return r.rec().truncationMessage(); },
                          "One line per damaged file (empty when not truncated).");
  c.def("columns", &ValueColumns, py::arg("name"), "The names of the value columns stream(name) returns.");
  c.def("units", [](const PyRecording& r, const std::string& name) {
    const tb::StreamInfo& s = r.rec().stream(r.stream(name));
    std::vector<std::string> units(s.units.begin() + (tb::StartsWithTime(s) && !s.units.empty() ? 1 : 0), s.units.end());
    return units;
  }, py::arg("name"), "The units of those columns (\"rad\", \"N\", \"\" for none).");
  c.def("info", [](const PyRecording& r, const std::string& name) {
    const tb::StreamInfo& s = r.rec().stream(r.stream(name));
    py::dict d;
    d["name"] = s.name;
    d["kind"] = tb::StreamKindName(s.kind);
    d["columns"] = s.columns;
    d["units"] = s.units;
    d["rate_hz"] = s.rate_hz;
    d["rows"] = r.rec().data(r.stream(name)).rows();
    return d;
  }, py::arg("name"), "A stream's description: name, kind, columns, units, rate_hz (0: events), rows.");
  c.def("stream", &StreamArrays, py::arg("name"), R"doc(
(t, values): t float64 (N,) in simulated s, values float64 (N, K) in the
columns' units. A stream whose column 0 is its time ("time", event streams)
gives that column as t and the others as values; any other gets the times
the CSV export writes beside it (the time stream's, row for row). values
(and such a t) are read-only views of the data loaded when the recording
was opened: no copy; np.array(values) makes a writable copy.)doc");
  c.def("dataframe", [](const PyRecording& r, const std::string& name) {
    const py::tuple tv = StreamArrays(r, name);
    py::object pd = py::module_::import("pandas");
    py::object index = pd.attr("Index")(tv[0], py::arg("name") = "t");
    return pd.attr("DataFrame")(tv[1], py::arg("index") = index, py::arg("columns") = ValueColumns(r, name));
  }, py::arg("name"), "stream(name) as a pandas DataFrame indexed by t (s), one column per value column.");
  c.def("close", &PyRecording::close, "Drops the loaded data (arrays from stream() keep theirs). Idempotent.");
  c.def_property_readonly("closed", &PyRecording::closed, "True after close().");
  c.def("__enter__", [](PyRecording& r) -> PyRecording& { return r; }, py::return_value_policy::reference);
  c.def("__exit__", [](PyRecording& r, const py::object&, const py::object&, const py::object&) {
    r.close();
    return false;
  });
  c.def("__repr__", [](const PyRecording& r) {
    return "<teachbench.Recording '" + r.dir() + "'" + (r.closed() ? " closed" : "") + ">";
  });
}

}  // namespace tbpy
