// The AIST++ pickle reader: a numpy dict (from storage/numpy_pickle.h or storage/npz.h)
// interpreted as SMPL motion. Accepts smpl_poses as (N,72) or (N,24,3) and smpl_scaling as a number
// or a 1-element array; everything else about the layout is checked and reported by key.
#include <cmath>

#include "core/error.h"
#include "storage/file_util.h"
#include "storage/numpy_pickle.h"
#include "storage/smpl_pickle.h"

namespace choreo::storage {
namespace {

// A pickle larger than this is not a motion file (AIST++'s longest is a few MB).
constexpr std::uint64_t kMaxPickleBytes = std::uint64_t{4} << 30;

const NumpyArray& Required(const NumpyDict& dict, const std::string& key, const std::string& name) {
  const auto it = dict.arrays.find(key);
  if (it == dict.arrays.end()) {
    for (const std::string& other : dict.other_keys) {
      Require(other != key, ErrorKind::kFormat, name + ": '" + key + "' is not a numeric array");
    }
    std::string keys;
    for (const auto& [k, v] : dict.arrays) keys += (keys.empty() ? "" : ", ") + k;
    throw Error(ErrorKind::kFormat, name + ": no '" + key + "' in the pickle (keys: " +
                                        (keys.empty() ? "none" : keys) + ")");
  }
  Require(it->second.dtype.kind == 'f', ErrorKind::kFormat,
          name + ": '" + key + "' is " + it->second.Describe() + ", expected floats");
  return it->second;
}

std::optional<double> OptionalNumber(const NumpyDict& dict, const std::string& key,
                                     const std::string& name) {
  const auto it = dict.arrays.find(key);
  if (it == dict.arrays.end()) return std::nullopt;
  Require(it->second.size() == 1, ErrorKind::kFormat,
          name + ": '" + key + "' is " + it->second.Describe() + ", expected one number");
  return it->second.values[0];
}

}  // namespace

SmplPickle SmplFromNumpy(const NumpyDict& dict, const std::string& name_for_errors) {
  const std::string& name = name_for_errors;
  const NumpyArray& poses = Required(dict, "smpl_poses", name);
  const NumpyArray& trans = Required(dict, "smpl_trans", name);

  const bool flat = poses.shape.size() == 2 && poses.shape[1] == 72;
  const bool nested = poses.shape.size() == 3 && poses.shape[1] == 24 && poses.shape[2] == 3;
  Require(flat || nested, ErrorKind::kFormat,
          name + ": smpl_poses is " + poses.Describe() +
              ", expected (frames, 72) axis-angle for the 24 SMPL joints");
  const std::int64_t frames = poses.shape[0];
  Require(trans.shape.size() == 2 && trans.shape[1] == 3, ErrorKind::kFormat,
          name + ": smpl_trans is " + trans.Describe() + ", expected (frames, 3)");
  Require(trans.shape[0] == frames, ErrorKind::kFormat,
          name + ": smpl_trans has " + std::to_string(trans.shape[0]) +
              " frames but smpl_poses has " + std::to_string(frames));
  Require(frames <= (std::int64_t{1} << 30), ErrorKind::kFormat, name + ": too many frames");

  SmplPickle pickle;
  pickle.frames = static_cast<int>(frames);
  pickle.poses = poses.values;
  pickle.trans = trans.values;
  pickle.scaling = OptionalNumber(dict, "smpl_scaling", name);
  pickle.loss = OptionalNumber(dict, "smpl_loss", name);
  pickle.fps = OptionalNumber(dict, "fps", name);
  if (!pickle.fps) pickle.fps = OptionalNumber(dict, "mocap_framerate", name);
  if (pickle.fps) {
    Require(std::isfinite(*pickle.fps) && *pickle.fps > 0, ErrorKind::kInvalidInput,
            name + ": frame rate must be positive, got " + std::to_string(*pickle.fps));
  }
  if (pickle.scaling) {
    Require(
        std::isfinite(*pickle.scaling) && *pickle.scaling > 0, ErrorKind::kInvalidInput,
        name + ": smpl_scaling must be a positive number, got " + std::to_string(*pickle.scaling));
  }
  return pickle;
}

SmplPickle ParseSmplPickle(const std::string& bytes, const std::string& name_for_errors) {
  return SmplFromNumpy(ParseNumpyPickle(bytes, name_for_errors), name_for_errors);
}

SmplPickle ReadSmplPickle(const std::string& path) {
  return ParseSmplPickle(ReadFile(path, kMaxPickleBytes), path);
}

}  // namespace choreo::storage
