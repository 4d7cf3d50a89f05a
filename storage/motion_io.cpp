// ReadMotion / WriteMotion: the format follows the file's extension.
#include "storage/motion_io.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/log.h"
#include "storage/bvh.h"
#include "storage/file_util.h"
#include "storage/gltf.h"
#include "storage/motion_h5.h"
#include "storage/npz.h"
#include "storage/smpl_pickle.h"

namespace choreo::storage {
namespace {

double AssumedFps(const MotionReadOptions& options) {
  Require(std::isfinite(options.fps) && options.fps >= 0, ErrorKind::kUsage,
          "frame rate must be positive, got " + std::to_string(options.fps));
  return options.fps > 0 ? options.fps : 60.0;
}

[[noreturn]] void Unsupported(const std::string& path) {
  const std::string extension = LowerExtension(path);
  if (extension == "gltf" || extension == "glb") {
    throw Error(ErrorKind::kFormat, path +
                                        ": choreo writes glTF but does not read it; read the "
                                        ".bvh, .h5, .pkl or .npz the dance came from");
  }
  throw Error(ErrorKind::kFormat, path + ": unsupported motion file extension '." +
                                      LowerExtension(path) + "' (use .pkl, .npz, .bvh or .h5)");
}

void FromSmpl(const SmplPickle& smpl, const MotionReadOptions& options, MotionFileDetails* out) {
  out->fps_from_file = smpl.fps.has_value();
  out->motion = MotionFromSmpl(smpl, smpl.fps ? *smpl.fps : AssumedFps(options));
  if (!smpl.scaling) out->notes.push_back("no smpl_scaling: smpl_trans is taken as metres");
}

// Mean bone lengths of stored joint positions (frames x 24 x 3), over the frames that are finite.
std::vector<double> MeanBoneLengths(const std::vector<double>& joints, int frames) {
  std::vector<double> lengths(motion::kJointCount, 0.0);
  int used = 0;
  for (int f = 0; f < frames; ++f) {
    const double* p = &joints[std::size_t(f) * motion::kJointCount * 3];
    if (!std::all_of(p, p + motion::kJointCount * 3, [](double v) { return std::isfinite(v); })) {
      continue;
    }
    ++used;
    for (int j = 1; j < motion::kJointCount; ++j) {
      const int parent = motion::JointParents()[j];
      lengths[j] += std::hypot(p[3 * j] - p[3 * parent], p[3 * j + 1] - p[3 * parent + 1],
                               p[3 * j + 2] - p[3 * parent + 2]);
    }
  }
  if (used == 0) return {};
  for (double& l : lengths) l /= used;
  return lengths;
}

}  // namespace

bool IsMotionFile(const std::string& path) {
  const std::string extension = LowerExtension(path);
  return extension == "pkl" || extension == "npz" || extension == "bvh" || extension == "h5";
}

const std::vector<std::string>& MotionOutputExtensions() {
  static const std::vector<std::string> extensions = {"bvh", "pkl", "npz", "h5", "gltf", "glb"};
  return extensions;
}

bool IsMotionOutputFile(const std::string& path) {
  const auto& extensions = MotionOutputExtensions();
  return std::find(extensions.begin(), extensions.end(), LowerExtension(path)) != extensions.end();
}

MotionFileDetails InspectMotionFile(const std::string& path, const MotionReadOptions& options) {
  const std::string extension = LowerExtension(path);
  MotionFileDetails out;
  if (extension == "pkl") {
    out.format = "AIST++ SMPL pickle";
    FromSmpl(ReadSmplPickle(path), options, &out);
  } else if (extension == "npz") {
    out.format = "SMPL NPZ";
    FromSmpl(ReadSmplNpz(path), options, &out);
  } else if (extension == "bvh") {
    out.format = "BVH";
    BvhFile bvh = ReadBvhFile(path);
    out.motion = std::move(bvh.motion);
    out.fps_from_file = true;
    out.bone_lengths.assign(motion::kJointCount, 0.0);
    for (int j = 1; j < motion::kJointCount; ++j) {
      out.bone_lengths[j] = bvh.offsets[j].norm() / bvh.unit_scale;
    }
    if (bvh.unit_scale != 1.0) {
      out.notes.push_back("bones are " + std::to_string(bvh.unit_scale) +
                          " x choreo's: root positions divided by that");
    }
    out.notes.insert(out.notes.end(), bvh.warnings.begin(), bvh.warnings.end());
  } else if (extension == "h5") {
    out.format = "choreo motion HDF5";
    MotionH5 h5 = ReadMotionH5(path);
    out.motion = std::move(h5.motion);
    out.fps_from_file = true;
    out.bone_lengths = MeanBoneLengths(h5.joints, h5.joints.empty() ? 0 : out.motion.FrameCount());
    out.attributes = std::move(h5.attributes);
  } else {
    Unsupported(path);
  }
  return out;
}

motion::Motion ReadMotion(const std::string& path, const MotionReadOptions& options) {
  MotionFileDetails details = InspectMotionFile(path, options);
  motion::Motion& motion = details.motion;
  Require(motion.FrameCount() > 0, ErrorKind::kInvalidInput, path + ": the motion has no frames");
  motion.Validate(path);
  for (auto& q : motion.local_rotations) q.normalize();
  return std::move(motion);
}

void WriteMotion(const std::string& path, const motion::Motion& motion,
                 const MotionWriteOptions& options) {
  motion.Validate(path + " (to be written)");
  const std::string extension = LowerExtension(path);
  if (extension == "pkl") {
    if (motion.fps != 60.0) {
      log::Warn(path +
                ": AIST++ pickles do not store a frame rate; readers will assume 60 fps, "
                "this motion has " +
                std::to_string(motion.fps));
    }
    WriteSmplPickle(path, SmplFromMotion(motion));
  } else if (extension == "npz") {
    WriteSmplNpz(path, SmplFromMotion(motion), motion.fps);
  } else if (extension == "bvh") {
    WriteBvh(path, motion);
  } else if (extension == "h5") {
    WriteMotionH5(path, motion, options.attributes, options.compress);
  } else if (extension == "gltf" || extension == "glb") {
    WriteGltf(path, motion, {options.attributes, options.provenance_json});
  } else {
    throw Error(ErrorKind::kFormat, path + ": unsupported motion file extension '." + extension +
                                        "' (use .bvh, .pkl, .npz, .h5, .gltf or .glb)");
  }
}

}  // namespace choreo::storage
