// choreo render MOTION -o OUT.png [--frames N] [--every K]: a contact sheet of poses.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/argument_checks.h"
#include "cli/command.h"
#include "preview/contact_sheet.h"
#include "storage/motion_io.h"

namespace choreo::cli {
namespace {

struct RenderArgs {
  std::string motion;
  std::string output;
  storage::ContactSheetOptions sheet;
  double fps = 0.0;
  bool no_title = false;
};

void SetupRender(CLI::App* command) {
  auto common = AddCommonOptions(command);
  auto args = std::make_shared<RenderArgs>();
  command->add_option("MOTION", args->motion, "Motion file (.pkl, .npz, .bvh, .h5)")->required();
  command->add_option("-o,--output", args->output, "PNG file to write")->required();
  command->add_option("--frames", args->sheet.poses, "Number of poses (panels)")
      ->check(Between(1, 1000));
  command
      ->add_option("--every", args->sheet.every,
                   "Frames between poses (default: spread over the whole motion)")
      ->check(Positive());
  command->add_option("--first", args->sheet.first_frame, "Frame of the first pose")
      ->check(NonNegative());
  command->add_option("--columns", args->sheet.columns, "Panels per row (default: up to 8)")
      ->check(Between(1, 1000));
  command->add_option("--panel-size", args->sheet.panel_width, "Panel width in pixels")
      ->check(Between(60, 2000));
  command->add_option("--fps", args->fps, "Frame rate of a .pkl/.npz motion (default 60)")
      ->check(FrameRate());
  command->add_flag("--no-title", args->no_title, "Leave out the title line");
  command->callback([common, args] {
    CommandScope scope(*common);
    CheckOutput(args->output, {"-o", {"png"}, {{"MOTION", args->motion}}});
    storage::MotionReadOptions read;
    read.fps = args->fps;
    const motion::Motion motion = storage::ReadMotion(args->motion, read);
    storage::ContactSheetOptions sheet = args->sheet;
    sheet.panel_height = std::max(80, sheet.panel_width * 13 / 9);
    if (!args->no_title) {
      sheet.title = std::filesystem::path(args->motion).filename().string() + ": " +
                    std::to_string(motion.FrameCount()) + " frames at " +
                    std::to_string(static_cast<int>(motion.fps + 0.5)) + " fps";
    }
    const storage::ContactSheetSummary s =
        storage::WriteContactSheet(args->output, motion, sheet, args->motion);
    storage::ReleaseContactSheetCaches();  // a one-shot command: nothing draws after this
    if (common->quiet) return;
    std::printf("wrote %s (%dx%d, %zu poses every %d frames)\n", args->output.c_str(), s.width,
                s.height, s.frames.size(), s.every);
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("render", "Draw a contact sheet of a dance's poses as a PNG", 71,
                        SetupRender);

}  // namespace choreo::cli
