// `import choreo`: the choreo libraries from Python on numpy arrays (docs/python.md).
#include <pybind11/pybind11.h>

#include "choreo/build_info.h"
#include "core/error.h"
#include "python/bindings.h"

namespace choreo::python {

ThreadScope::ThreadScope(const std::optional<int>& threads) {
  const int n = threads.value_or(0);
  Require(n >= 0, ErrorKind::kUsage, "threads must be >= 0 (0 = all hardware threads)");
  if (n > 0) limit_ = std::make_unique<ThreadLimit>(n);
}

std::string PathString(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

py::object JsonToPython(const std::string& dumped) {
  return py::module_::import("json").attr("loads")(dumped);
}

PythonProgress::PythonProgress(py::object callback) : callback_(std::move(callback)) {}

PythonProgress::~PythonProgress() {
  py::gil_scoped_acquire gil;
  callback_ = py::object();
  error_.reset();
}

void PythonProgress::Begin(const std::string& phase, std::size_t total) {
  std::lock_guard<std::mutex> lock(mutex_);
  phase_ = phase;
  total_ = total;
  Call(0);
}

void PythonProgress::Advance(std::size_t done) {
  std::lock_guard<std::mutex> lock(mutex_);
  Call(done);
}

void PythonProgress::Call(std::size_t done) {
  if (callback_.is_none() || error_) return;
  py::gil_scoped_acquire gil;
  try {
    callback_(phase_, done, total_);
  } catch (py::error_already_set& e) {
    error_.emplace(std::move(e));
  }
}

void PythonProgress::RethrowCallbackError() {
  if (!error_) return;
  py::error_already_set error = std::move(*error_);
  error_.reset();
  throw error;
}

}  // namespace choreo::python

PYBIND11_MODULE(choreo, m) {
  using namespace choreo::python;
  m.doc() =
      "choreo: music-driven choreography by retrieval, from Python.\n\n"
      "Music features as librosa computes them (analyze, music_features), motion files\n"
      "(load_motion, save_motion, Motion), dance databases (index, Database) and the AIST++\n"
      "metrics (choreo.metrics). Arrays are numpy arrays; long calls release the GIL.\n"
      "See docs/python.md.";
  m.attr("__version__") = CHOREO_VERSION_STRING;
  BindErrors(m);
  BindAudio(m);
  BindMotion(m);
  BindDatabase(m);
  BindMetrics(m);
}
