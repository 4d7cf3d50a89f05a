// ReadMotion / WriteMotion: the format follows the file's extension.
#include "storage/motion_io.h"

#include "core/error.h"
#include "storage/file_util.h"
#include "storage/smpl_pickle.h"

namespace choreo::storage {
namespace {

double FpsOrDefault(const MotionReadOptions& options) {
  Require(options.fps >= 0, ErrorKind::kUsage,
          "frame rate must be positive, got " + std::to_string(options.fps));
  return options.fps > 0 ? options.fps : 60.0;
}

[[noreturn]] void Unsupported(const std::string& path) {
  throw Error(ErrorKind::kFormat, path + ": unsupported motion file extension '." +
                                      LowerExtension(path) + "' (use .pkl, .npz, .bvh or .h5)");
}

}  // namespace

bool IsMotionFile(const std::string& path) {
  const std::string extension = LowerExtension(path);
  return extension == "pkl" || extension == "npz" || extension == "bvh" || extension == "h5";
}

motion::Motion ReadMotion(const std::string& path, const MotionReadOptions& options) {
  const std::string extension = LowerExtension(path);
  motion::Motion motion;
  if (extension == "pkl") {
    motion = MotionFromSmpl(ReadSmplPickle(path), FpsOrDefault(options));
  } else {
    Unsupported(path);
  }
  Require(motion.FrameCount() > 0, ErrorKind::kInvalidInput, path + ": the motion has no frames");
  motion.Validate(path);
  return motion;
}

void WriteMotion(const std::string& path, const motion::Motion& motion,
                 const MotionWriteOptions& options) {
  (void)options;
  motion.Validate(path + " (to be written)");
  const std::string extension = LowerExtension(path);
  if (extension == "pkl") {
    WriteSmplPickle(path, SmplFromMotion(motion));
  } else {
    Unsupported(path);
  }
}

}  // namespace choreo::storage
