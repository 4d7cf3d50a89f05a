#include "indexer/motion_source.h"

#include <cmath>

#include "core/error.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"
#include "storage/smpl_pickle.h"

namespace choreo::indexer {
namespace {

bool IsPickle(const std::string& path) {
  return storage::LowerExtension(path) == "pkl";
}

storage::SmplPickle ReadCheckedPickle(const std::string& path) {
  storage::SmplPickle pickle = storage::ReadSmplPickle(path);
  Require(pickle.frames > 0, ErrorKind::kInvalidInput, path + ": the motion has no frames");
  bool finite = true;
  for (double v : pickle.poses) finite = finite && std::isfinite(v);
  for (double v : pickle.trans) finite = finite && std::isfinite(v);
  Require(finite, ErrorKind::kInvalidInput,
          path + ": smpl_poses or smpl_trans hold NaN or infinity");
  return pickle;
}

}  // namespace

MotionInfo ProbeMotionFile(const std::string& path, double fps) {
  if (IsPickle(path)) return {ReadCheckedPickle(path).frames, fps};
  storage::MotionReadOptions options;
  options.fps = fps;
  const motion::Motion m = storage::ReadMotion(path, options);
  return {m.FrameCount(), m.fps};
}

motion::Motion LoadMotionFile(const std::string& path, double fps) {
  if (IsPickle(path)) {
    try {
      return storage::MotionFromSmpl(ReadCheckedPickle(path), fps);
    } catch (const Error& e) {
      throw Error(e.kind(), std::string(e.what()).find(path) == std::string::npos
                                ? path + ": " + e.what()
                                : e.what());
    }
  }
  storage::MotionReadOptions options;
  options.fps = fps;
  return storage::ReadMotion(path, options);
}

}  // namespace choreo::indexer
