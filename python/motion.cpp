// choreo.Motion, choreo.load_motion and choreo.save_motion: core/motion's Motion (SMPL rotations
// and root positions) and the motion files storage/motion_io reads and writes by extension.
#include <pybind11/stl.h>

#include <cmath>
#include <map>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/motion.h"
#include "core/motion/resample.h"
#include "python/bindings.h"
#include "storage/motion_io.h"
#include "storage/smpl_pickle.h"

namespace choreo::python {
namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The array `name` as rows of `columns` doubles: shape (N, columns), or (N, 24, 3) for the 72
// pose values of a frame.
std::vector<double> Matrix(const py::object& value, const std::string& name, py::ssize_t columns,
                           py::ssize_t* rows) {
  const Doubles array = Doubles::ensure(value);
  Require(static_cast<bool>(array), ErrorKind::kUsage, name + " must be a numeric array");
  const bool rows_of_columns = array.ndim() == 2 && array.shape(1) == columns;
  const bool joints = columns == 72 && array.ndim() == 3 && array.shape(1) == motion::kJointCount &&
                      array.shape(2) == 3;
  Require(rows_of_columns || joints, ErrorKind::kUsage,
          name + " must have shape (N, " + (columns == 72 ? "24, 3) or (N, 72" : "3") + ")");
  *rows = array.shape(0);
  return std::vector<double>(array.data(), array.data() + array.size());
}

motion::Motion MakeMotion(const py::object& poses, const py::object& trans, double fps) {
  storage::SmplPickle smpl;
  py::ssize_t frames = 0, trans_frames = 0;
  smpl.poses = Matrix(poses, "poses", 72, &frames);
  smpl.trans = Matrix(trans, "trans", 3, &trans_frames);
  Require(frames == trans_frames, ErrorKind::kUsage,
          "poses has " + std::to_string(frames) + " frames, trans " + std::to_string(trans_frames));
  smpl.frames = static_cast<int>(frames);
  motion::Motion m = storage::MotionFromSmpl(smpl, fps);
  m.Validate("Motion");
  return m;
}

storage::SmplPickle Smpl(const motion::Motion& m) {
  return storage::SmplFromMotion(m);
}

py::array_t<double> Quaternions(const motion::Motion& m) {
  std::vector<double> wxyz;
  wxyz.reserve(m.local_rotations.size() * 4);
  for (const Eigen::Quaterniond& q : m.local_rotations) {
    wxyz.insert(wxyz.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  return ToArray(std::move(wxyz), {m.FrameCount(), motion::kJointCount, 4});
}

std::string Repr(const motion::Motion& m) {
  return "<choreo.Motion " + std::to_string(m.FrameCount()) + " frames at " +
         py::str(py::float_(m.fps)).cast<std::string>() + " fps>";
}

// A motion frame rate given from Python (load, resample): finite and positive.
void RequirePositiveFps(double fps) {
  Require(fps > 0 && std::isfinite(fps), ErrorKind::kUsage, "fps must be positive");
}

motion::Motion Load(const py::object& path, const std::optional<double>& fps) {
  const std::string file = PathString(path);
  storage::MotionReadOptions options;
  if (fps) {
    RequirePositiveFps(*fps);
    options.fps = *fps;
  }
  py::gil_scoped_release release;
  return storage::ReadMotion(file, options);
}

void Save(const motion::Motion& m, const py::object& path,
          const std::map<std::string, std::string>& attributes) {
  const std::string file = PathString(path);
  Require(storage::IsMotionOutputFile(file), ErrorKind::kUsage,
          file + ": unsupported output extension (use .pkl, .npz, .bvh, .h5, .gltf or .glb)");
  storage::MotionWriteOptions options;
  options.attributes = attributes;
  py::gil_scoped_release release;
  storage::WriteMotion(file, m, options);
}

constexpr const char* kMotionDoc =
    R"(A dance: SMPL joint rotations and root positions at a frame rate.

Motion(poses, trans, fps=60): poses (N, 24, 3) or (N, 72) axis-angle (SMPL's smpl_poses), trans
(N, 3) root positions in metres (y up; AIST++'s smpl_trans / smpl_scaling). Raises ValueError
for mismatched shapes, NaN or a non-positive fps.)";

}  // namespace

py::array_t<double> JointArray(motion::JointPositions&& joints) {
  const py::ssize_t frames = joints.frames;
  return ToArray(std::move(joints.xyz), {frames, motion::kJointCount, 3});
}

void BindMotion(py::module_& m) {
  py::class_<motion::Motion>(m, "Motion", kMotionDoc)
      .def(py::init(&MakeMotion), py::arg("poses"), py::arg("trans"), py::arg("fps") = 60.0)
      .def_readonly("fps", &motion::Motion::fps, "Frames per second.")
      .def_property_readonly("frames", &motion::Motion::FrameCount, "Number of frames.")
      .def_property_readonly("duration", &motion::Motion::DurationSeconds, "Seconds.")
      .def("__len__", &motion::Motion::FrameCount)
      .def("__repr__", &Repr)
      .def_property_readonly(
          "poses",
          [](const motion::Motion& self) {
            return ToArray(std::move(Smpl(self).poses),
                           {self.FrameCount(), motion::kJointCount, 3});
          },
          "(N, 24, 3) float64 axis-angle rotations, as an AIST++ pickle's smpl_poses (a copy).")
      .def_property_readonly(
          "trans",
          [](const motion::Motion& self) {
            return ToArray(std::move(Smpl(self).trans), {self.FrameCount(), 3});
          },
          "(N, 3) float64 root positions, metres, y up (a copy).")
      .def_property_readonly("quaternions", &Quaternions,
                             "(N, 24, 4) float64 local rotations as unit quaternions (w, x, y, z).")
      .def(
          "joints",
          [](const motion::Motion& self) {
            motion::JointPositions joints;
            {
              py::gil_scoped_release release;
              joints = motion::ForwardKinematics(self);
            }
            return JointArray(std::move(joints));
          },
          "(N, 24, 3) float64 joint positions by forward kinematics on the SMPL rest skeleton "
          "(metres, y up, AIST++ joint order): what every metric takes.")
      .def(
          "resample",
          [](const motion::Motion& self, double fps) {
            RequirePositiveFps(fps);
            py::gil_scoped_release release;
            return motion::ResampleFrameRate(self, fps);
          },
          py::arg("fps"),
          "The motion at another frame rate, by the motion splines (`choreo convert --fps`).");

  m.def("load_motion", &Load, py::arg("path"), py::arg("fps") = py::none(),
        R"(Reads a motion file by its extension: .pkl (AIST++ SMPL pickle), .npz, .bvh, .h5.

fps: the frame rate of a file that does not state one (.pkl, .npz; default 60).
Raises FileNotFoundError (choreo.NotFoundError) for a missing file, ValueError
(choreo.FormatError, choreo.InvalidInputError) for a malformed one.)");
  m.def("save_motion", &Save, py::arg("motion"), py::arg("path"),
        py::arg("attributes") = std::map<std::string, std::string>{},
        R"(Writes `motion` atomically; the extension (.pkl, .npz, .bvh, .h5) picks the format.

attributes: provenance strings stored where the format has room (.h5 attributes).)");
}

}  // namespace choreo::python
