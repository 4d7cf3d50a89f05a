// choreo.metrics: core/metrics' AIST++ / Bailando motion metrics on joint positions, and the
// whole `choreo eval` run (eval/).
#include <pybind11/stl.h>

#include <Eigen/Core>

#include "core/error.h"
#include "core/metrics/beat_align.h"
#include "core/metrics/evaluation.h"
#include "core/metrics/fid.h"
#include "core/metrics/geometric_features.h"
#include "core/metrics/kinematic_beats.h"
#include "core/metrics/kinetic_features.h"
#include "core/motion/forward_kinematics.h"
#include "eval/evaluation_run.h"
#include "python/bindings.h"

namespace choreo::python {
namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A metric's joints: a choreo.Motion (its forward kinematics) or an (N, 24, 3) array.
motion::JointPositions Joints(const py::object& value) {
  if (py::isinstance<motion::Motion>(value)) {
    const auto& m = value.cast<const motion::Motion&>();
    py::gil_scoped_release release;
    return motion::ForwardKinematics(m);
  }
  const Doubles array = Doubles::ensure(value);
  Require(static_cast<bool>(array) && array.ndim() == 3 && array.shape(1) == motion::kJointCount &&
              array.shape(2) == 3,
          ErrorKind::kUsage, "joints must be a choreo.Motion or an (N, 24, 3) array");
  motion::JointPositions joints;
  joints.frames = static_cast<int>(array.shape(0));
  joints.xyz.assign(array.data(), array.data() + array.size());
  return joints;
}

std::vector<int> Beats(const py::object& value, const std::string& name) {
  const auto array =
      py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(value);
  Require(static_cast<bool>(array) && array.ndim() == 1, ErrorKind::kUsage,
          name + " must be a 1-D array of frame indices");
  return std::vector<int>(array.data(), array.data() + array.size());
}

Eigen::MatrixXd Rows(const py::object& value, const std::string& name) {
  const Doubles array = Doubles::ensure(value);
  Require(static_cast<bool>(array) && array.ndim() == 2, ErrorKind::kUsage,
          name + " must be a 2-D array (one row per motion)");
  Eigen::MatrixXd rows(array.shape(0), array.shape(1));
  for (py::ssize_t r = 0; r < array.shape(0); ++r)
    for (py::ssize_t c = 0; c < array.shape(1); ++c) rows(r, c) = *array.data(r, c);
  return rows;
}

template <std::size_t N>
py::array_t<double> Vector(const std::array<double, N>& values) {
  return ToArray(std::vector<double>(values.begin(), values.end()));
}

py::array_t<double> KineticFeatures(const py::object& joints, const std::string& mode, double fps) {
  metrics::EvaluationSettings settings;
  settings.mode = metrics::ParseMetricsMode(mode);
  settings.fps = fps;
  const metrics::KineticSettings kinetic = settings.Kinetic();
  kinetic.Validate();
  const motion::JointPositions positions = Joints(joints);
  metrics::KineticFeatureVector features;
  {
    py::gil_scoped_release release;
    features = metrics::KineticFeatures(positions, kinetic);
  }
  return Vector(features);
}

py::array_t<double> GeometricFeatures(const py::object& joints) {
  const motion::JointPositions positions = Joints(joints);
  metrics::GeometricFeatureVector features;
  {
    py::gil_scoped_release release;
    features = metrics::GeometricFeatures(positions);
  }
  return Vector(features);
}

py::array_t<std::int64_t> KinematicBeats(const py::object& joints) {
  const motion::JointPositions positions = Joints(joints);
  metrics::KinematicBeats beats;
  {
    py::gil_scoped_release release;
    beats = metrics::DetectKinematicBeats(positions);
  }
  return CopyToArray<std::int64_t>(beats.beats);
}

double BeatAlign(const py::object& music_beats, const py::object& dance_beats, double sigma) {
  metrics::BeatAlignSettings settings;
  settings.sigma_frames = sigma;
  settings.Validate();
  return metrics::BeatAlignScore(Beats(music_beats, "music_beats"),
                                 Beats(dance_beats, "dance_beats"), settings);
}

double Fid(const py::object& pred, const py::object& gt) {
  const Eigen::MatrixXd p = Rows(pred, "pred"), g = Rows(gt, "gt");
  py::gil_scoped_release release;
  return metrics::FrechetDistance(p, g).fid;
}

std::vector<std::string> Paths(const py::object& value) {
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__"))
    return {PathString(value)};
  std::vector<std::string> paths;
  for (const py::handle item : value) paths.push_back(PathString(item));
  return paths;
}

py::object Evaluate(const py::object& pred, const py::object& gt, const std::string& mode,
                    const py::object& music, int crop, const py::object& progress,
                    const std::optional<int>& threads) {
  eval::EvaluationRequest request;
  request.pred = Paths(pred);
  request.gt = Paths(gt);
  request.music_dir = music.is_none() ? std::string() : PathString(music);
  request.settings.mode = metrics::ParseMetricsMode(mode);
  request.settings.crop_frames = crop;
  eval::ValidateRequest(request);
  PythonProgress sink(progress);
  std::string report;
  {
    const ThreadScope scope(threads);
    py::gil_scoped_release release;
    const eval::EvaluationRun run = eval::RunEvaluation(request, sink);
    report = eval::ReportJson(run, request).dump();
  }
  sink.RethrowCallbackError();
  return JsonToPython(report);
}

}  // namespace

void BindMetrics(py::module_& m) {
  py::module_ metrics = m.def_submodule(
      "metrics",
      "The AIST++ / Bailando motion metrics as published (mode='published', bugs included) or "
      "corrected (mode='corrected': the kinetic acceleration term fixed); docs/eval.md.");
  // `import choreo.metrics` and `from choreo.metrics import fid` find the submodule.
  py::module_::import("sys").attr("modules")["choreo.metrics"] = metrics;
  metrics.def("kinetic_features", &KineticFeatures, py::arg("joints"),
              py::arg("mode") = "published", py::arg("fps") = 60.0,
              R"((72,) float64 kinetic features of a motion (aistplusplus_api kinetic.py).

joints: a choreo.Motion or (N, 24, 3) joint positions (metres, y up), N >= 3.
mode: 'published' (the acceleration term as published, operator-precedence bug included) or
'corrected'. Bailando's protocol first subtracts frame 0's root from every joint.)");
  metrics.def("geometric_features", &GeometricFeatures, py::arg("joints"),
              "(32,) float64 geometric (manual.py) feature firing rates of a motion, N >= 2.");
  metrics.def("kinematic_beats", &KinematicBeats, py::arg("joints"),
              "Kinematic beats of a motion (Bailando calc_db): int64 indices into its T-1 "
              "smoothed mean joint speeds.");
  metrics.def("beat_align", &BeatAlign, py::arg("music_beats"), py::arg("dance_beats"),
              py::arg("sigma") = 3.0,
              "Bailando's BeatAlign score: mean over the music beats of exp(-d^2 / (2 sigma^2)), "
              "d the distance (frames) to the nearest dance beat.");
  metrics.def("fid", &Fid, py::arg("pred"), py::arg("gt"),
              "Frechet distance between two feature sets (rows are motions, >= 2 each), as "
              "Bailando's calc_fid; normalise the features first for FID_k / FID_g.");
  metrics.def("evaluate", &Evaluate, py::arg("pred"), py::arg("gt"), py::kw_only(),
              py::arg("mode") = "published", py::arg("music") = py::none(), py::arg("crop") = 1200,
              py::arg("progress") = py::none(), py::arg("threads") = py::none(),
              R"(`choreo eval`: FID_k, FID_g, Dist_k, Dist_g, BeatAlign, PFC and seam metrics.

pred, gt: a path or a list of paths: motion files (.pkl .npz .bvh .h5), folders of them, or a
choreo database. music: folder of music for BeatAlign. crop: the predicted motions' FID/Dist
features use their first `crop` frames (0: whole). Returns the dict `choreo eval --json` writes.)");
}

}  // namespace choreo::python
