// What the binding files of the `choreo` Python module share (docs/python.md): each Bind*
// function adds one area's functions to the module; ToArray hands a C++ buffer to numpy
// without a copy; ThreadScope is the CLI's -j for a call's `threads=` keyword.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/motion/motion.h"
#include "core/parallel.h"
#include "core/progress.h"

namespace choreo::python {

namespace py = pybind11;

void BindErrors(py::module_& m);
void BindAudio(py::module_& m);
void BindMotion(py::module_& m);
void BindDatabase(py::module_& m);
void BindMetrics(py::module_& m);

// A numpy array of `shape` (C order) that owns `values`: moved to the heap, freed with the array.
template <typename T>
py::array_t<T> ToArray(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), owned->data(), free_when_done);
}

template <typename T>
py::array_t<T> ToArray(std::vector<T>&& values) {
  const auto n = static_cast<py::ssize_t>(values.size());
  return ToArray(std::move(values), {n});
}

// A copy of `values` converted to `To` (e.g. the int beat frames as int64, numpy's index type).
template <typename To, typename From>
py::array_t<To> CopyToArray(const std::vector<From>& values) {
  return ToArray(std::vector<To>(values.begin(), values.end()));
}

// `threads=N` of a call: the TBB limit `-j N` sets for a command (core/parallel.h), for as long
// as the call runs. None or 0 leaves TBB at every hardware thread.
class ThreadScope {
 public:
  explicit ThreadScope(const std::optional<int>& threads);

 private:
  std::unique_ptr<ThreadLimit> limit_;
};

// (N, 24, 3) float64 joint positions that own the buffer.
py::array_t<double> JointArray(motion::JointPositions&& joints);

// Progress of a long call as calls of a Python callable(phase, done, total) (None: no calls),
// from whichever thread advances, with the GIL. The first exception the callable raises is kept
// (later calls are skipped) and RethrowCallbackError raises it once the call is over.
class PythonProgress final : public ProgressSink {
 public:
  explicit PythonProgress(py::object callback);
  ~PythonProgress() override;
  void Begin(const std::string& phase, std::size_t total) override;
  void Advance(std::size_t done) override;
  void End() override {}
  void RethrowCallbackError();

 private:
  void Call(std::size_t done);

  py::object callback_;
  std::mutex mutex_;
  std::string phase_;
  std::size_t total_ = 0;
  std::optional<py::error_already_set> error_;
};

// A path argument: str or os.PathLike, as a string.
std::string PathString(const py::handle& path);

// A JSON value of nlohmann::json as the Python object json.loads would make of it.
py::object JsonToPython(const std::string& dumped);

}  // namespace choreo::python
