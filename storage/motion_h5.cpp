#include "storage/motion_h5.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"

namespace choreo::storage {
namespace {

using motion::kJointCount;

// Reserved attribute names the writer sets itself.
bool Reserved(const std::string& name) {
  for (const char* r : {"format", "format_version", "fps", "frames", "joint_order",
                        "rotation_convention", "units"}) {
    if (name == r) return true;
  }
  return false;
}

std::vector<double> ReadShaped(const H5File& file, const std::string& name, const Dims& expected) {
  const Dims shape = file.Shape(name);
  bool ok = shape.size() == expected.size();
  for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = shape[i] == expected[i];
  if (!ok) {
    std::string want, got;
    for (auto d : expected) want += (want.empty() ? "" : ", ") + std::to_string(d);
    for (auto d : shape) got += (got.empty() ? "" : ", ") + std::to_string(d);
    throw Error(ErrorKind::kFormat,
                file.path() + ": " + name + " has shape (" + got + "), expected (" + want + ")");
  }
  return file.Read<double>(name);
}

}  // namespace

MotionH5 ReadMotionH5(const std::string& path) {
  const H5File file = H5File::OpenReadOnly(path);
  Require(
      file.HasAttribute("/", "format") && file.AttributeString("/", "format") == "choreo motion",
      ErrorKind::kFormat, path + ": not a choreo motion file (no format = \"choreo motion\")");
  const std::int64_t version = file.AttributeInt("/", "format_version");
  Require(version >= 1 && version <= kMotionH5Version, ErrorKind::kSchemaMismatch,
          path + ": motion file format version " + std::to_string(version) +
              ", this choreo reads up to " + std::to_string(kMotionH5Version));
  Require(file.Exists("/root_positions") && file.Exists("/quaternions"), ErrorKind::kFormat,
          path + ": needs /root_positions and /quaternions");
  const Dims root_shape = file.Shape("/root_positions");
  Require(root_shape.size() == 2 && root_shape[1] == 3 && root_shape[0] < (1u << 30),
          ErrorKind::kFormat, path + ": /root_positions must be (frames, 3)");
  const std::uint64_t frames = root_shape[0];
  // A hostile file can declare huge datasets that hold nothing (unwritten chunks): refuse more
  // than deflate could have packed into the file's bytes before allocating for them.
  const std::uint64_t raw_bytes = frames * (3 + kJointCount * 7) * sizeof(double);
  const std::uint64_t file_bytes = std::filesystem::file_size(path);
  Require(raw_bytes <= 1032 * file_bytes + (std::uint64_t{1} << 20), ErrorKind::kFormat,
          path + ": declares " + std::to_string(frames) + " frames, more than the file can hold");
  MotionH5 out;
  const std::vector<double> root = file.Read<double>("/root_positions");
  const std::vector<double> quaternions =
      ReadShaped(file, "/quaternions", {frames, kJointCount, 4});
  motion::Motion& m = out.motion;
  m.fps = file.AttributeDouble("/", "fps");
  m.Resize(static_cast<int>(frames));
  for (std::size_t f = 0; f < frames; ++f) {
    m.root_positions[f] = Eigen::Vector3d(root[3 * f], root[3 * f + 1], root[3 * f + 2]);
    for (int j = 0; j < kJointCount; ++j) {
      const double* q = &quaternions[(f * kJointCount + j) * 4];
      m.Rotation(static_cast<int>(f), j) = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    }
  }
  if (file.Exists("/joints")) out.joints = ReadShaped(file, "/joints", {frames, kJointCount, 3});
  for (const std::string& name : file.AttributeNames("/")) {
    if (Reserved(name)) continue;
    try {
      out.attributes[name] = file.AttributeString("/", name);
    } catch (const Error&) {
      // a numeric attribute (fps, frames, ...): not provenance text
    }
  }
  return out;
}

void WriteMotionH5(const std::string& path, const motion::Motion& m,
                   const std::map<std::string, std::string>& attributes, bool compress) {
  EnsureParentFolder(path);
  TemporaryFile temporary(path, TemporaryFile::Open::kNameOnly);
  const std::uint64_t n = static_cast<std::uint64_t>(m.FrameCount());
  std::vector<double> root(n * 3), quaternions(n * kJointCount * 4);
  for (std::uint64_t f = 0; f < n; ++f) {
    for (int k = 0; k < 3; ++k) root[3 * f + k] = m.root_positions[f][k];
    for (int j = 0; j < kJointCount; ++j) {
      const Eigen::Quaterniond& q = m.Rotation(static_cast<int>(f), j);
      double* out = &quaternions[(f * kJointCount + j) * 4];
      out[0] = q.w(), out[1] = q.x(), out[2] = q.y(), out[3] = q.z();
    }
  }
  const motion::JointPositions joints = motion::ForwardKinematics(m);
  std::vector<double> offsets;
  std::vector<std::int64_t> parents;
  std::vector<std::string> names;
  for (int j = 0; j < kJointCount; ++j) {
    for (int k = 0; k < 3; ++k) offsets.push_back(motion::RestOffsets()[j][k]);
    parents.push_back(motion::JointParents()[j]);
    names.emplace_back(motion::JointNames()[j]);
  }
  {
    H5File file = H5File::Create(temporary.path(), path);
    DatasetOptions compressed;
    compressed.gzip_level = compress ? 4 : 0;
    file.Write("/root_positions", root, {n, 3}, compressed);
    file.Write("/quaternions", quaternions, {n, kJointCount, 4}, compressed);
    file.Write("/joints", joints.xyz, {n, kJointCount, 3}, compressed);
    file.WriteStrings("/skeleton/names", names);
    file.Write("/skeleton/parents", parents);
    file.Write("/skeleton/offsets", offsets, {kJointCount, 3});
    file.SetAttribute("/", "format", "choreo motion");
    file.SetAttribute("/", "format_version", std::int64_t{kMotionH5Version});
    file.SetAttribute("/", "fps", m.fps);
    file.SetAttribute("/", "frames", static_cast<std::int64_t>(n));
    file.SetAttribute("/", "joint_order", "SMPL 24 joints, AIST++ order (see /skeleton/names)");
    file.SetAttribute("/", "rotation_convention",
                      "unit quaternions (w, x, y, z), Hamilton product, active rotation of column "
                      "vectors, local to the parent joint; joint 0 is the global orientation");
    file.SetAttribute("/", "units", "metres, y up, seconds = frame / fps");
    for (const auto& [name, value] : attributes) {
      Require(!Reserved(name), ErrorKind::kInvalidInput,
              path + ": attribute '" + name + "' is reserved by the motion file format");
      file.SetAttribute("/", name, value);
    }
    file.Close();
  }
  temporary.Commit();
}

}  // namespace choreo::storage
