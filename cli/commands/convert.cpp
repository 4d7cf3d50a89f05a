// choreo convert IN OUT [--fps F] [--input-fps F]: a motion file in another format (by extension:
// .pkl .npz .bvh .h5 in, also .gltf .glb out), optionally resampled to another frame rate
// (docs/motion.md).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "choreo/build_info.h"
#include "cli/command.h"
#include "core/error.h"
#include "core/motion/resample.h"
#include "search/provenance.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"

namespace choreo::cli {
namespace {

struct ConvertOptions {
  std::string input;
  std::string output;
  std::string output_flag;
  double fps = 0.0;        // 0: keep the input's frame rate
  double input_fps = 0.0;  // 0: as the file says, or 60
};

void RunConvert(const ConvertOptions& options) {
  const std::string output = options.output.empty() ? options.output_flag : options.output;
  Require(!output.empty(), ErrorKind::kUsage, "convert: give an output file (OUT or -o OUT)");
  Require(options.output.empty() || options.output_flag.empty(), ErrorKind::kUsage,
          "convert: give the output once (OUT or -o OUT, not both)");
  Require(storage::IsMotionOutputFile(output), ErrorKind::kUsage,
          output + ": unsupported output extension (use .pkl, .npz, .bvh, .h5, .gltf or .glb)");
  Require(options.fps >= 0 && options.input_fps >= 0, ErrorKind::kUsage,
          "convert: frame rates must be positive");
  storage::MotionReadOptions read;
  read.fps = options.input_fps;
  motion::Motion motion = storage::ReadMotion(options.input, read);
  const int input_frames = motion.FrameCount();
  const double input_fps = motion.fps;
  if (options.fps > 0 && options.fps != motion.fps) {
    motion = motion::ResampleFrameRate(motion, options.fps);
  }
  storage::MotionWriteOptions write;
  write.attributes["source"] = options.input;
  write.attributes["converted_by"] = std::string("choreo ") + CHOREO_VERSION_STRING + " convert";
  // A generated dance's provenance travels into formats that can hold it (glTF).
  const std::string provenance = search::ProvenancePath(options.input);
  if (std::filesystem::is_regular_file(provenance)) {
    write.provenance_json = storage::ReadFile(provenance, std::uint64_t{1} << 28);
  }
  storage::WriteMotion(output, motion, write);
  std::printf("%s (%d frames, %g fps) -> %s (%d frames, %g fps, %.2f s)\n", options.input.c_str(),
              input_frames, input_fps, output.c_str(), motion.FrameCount(), motion.fps,
              motion.DurationSeconds());
}

void SetupConvert(CLI::App* command) {
  auto options = std::make_shared<ConvertOptions>();
  auto common = AddCommonOptions(command);
  command->add_option("IN", options->input, "Motion file to read: .pkl (AIST++), .npz, .bvh, .h5")
      ->required();
  command->add_option("OUT", options->output,
                      "Motion file to write; the extension picks the format");
  command->add_option("-o,--output", options->output_flag, "The output file (instead of OUT)");
  command->add_option("--fps", options->fps,
                      "Resample to this frame rate with the motion splines (default: keep)");
  command->add_option("--input-fps", options->input_fps,
                      "Frame rate of an input that does not state one (.pkl; default 60)");
  command->callback([options, common] {
    CommandScope scope(*common);
    RunConvert(*options);
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("convert",
                        "Convert a motion file between .pkl, .npz, .bvh and .h5, or to glTF", 80,
                        SetupConvert);

}  // namespace choreo::cli
