// choreo preview MOTION [--song AUDIO] [--provenance JSON] -o OUT.html: a self-contained HTML
// page that plays the dance in 3D with its song (docs/preview.md).
#include <cstdio>
#include <memory>

#include "cli/argument_checks.h"
#include "cli/command.h"
#include "preview/html.h"
#include "storage/motion_io.h"

namespace choreo::cli {
namespace {

std::string Megabytes(std::size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f MB", bytes / 1e6);
  return text;
}

struct PreviewArgs {
  std::string motion;
  std::string song;
  std::string provenance;
  std::string output;
  std::string title;
  double fps = 0.0;
  bool song_as_is = false;
};

void SetupPreview(CLI::App* command) {
  auto common = AddCommonOptions(command);
  auto args = std::make_shared<PreviewArgs>();
  command->add_option("MOTION", args->motion, "Motion file (.pkl, .npz, .bvh, .h5)")->required();
  command->add_option("-o,--output", args->output, "HTML file to write")->required();
  command->add_option("--song", args->song,
                      "Song to embed and play in sync; its beats mark the timeline");
  command->add_option("--provenance", args->provenance,
                      "Provenance JSON of a generated dance: segment sources and seams");
  command->add_option("--title", args->title, "Page title (default: the output file's name)");
  command->add_option("--fps", args->fps, "Frame rate of a .pkl/.npz motion (default 60)")
      ->check(FrameRate());
  command->add_flag("--song-as-is", args->song_as_is,
                    "Embed the song file unchanged (default: WAV and other uncompressed audio "
                    "is transcoded to Ogg Vorbis)");
  command->callback([common, args] {
    CommandScope scope(*common);
    CheckOutput(
        args->output,
        {"-o",
         {"html"},
         {{"MOTION", args->motion}, {"--song", args->song}, {"--provenance", args->provenance}}});
    storage::MotionReadOptions read;
    read.fps = args->fps;
    const motion::Motion motion = storage::ReadMotion(args->motion, read);
    storage::PreviewOptions options;
    options.song_path = args->song;
    options.provenance_path = args->provenance;
    options.title = args->title;
    options.motion_name = args->motion;
    options.song_as_is = args->song_as_is;
    const storage::PreviewSummary s = storage::WritePreview(args->output, motion, options);
    if (common->quiet) return;
    std::printf("wrote %s (%s: motion %s for %d frames", args->output.c_str(),
                Megabytes(s.html_bytes).c_str(), Megabytes(s.motion_bytes).c_str(), s.frames);
    if (s.song_bytes > 0) {
      std::printf(", song %s%s", Megabytes(s.song_bytes).c_str(),
                  s.song_transcoded ? " as Ogg Vorbis" : "");
    }
    std::printf(")\n");
    if (s.beats > 0) std::printf("  %d beats from the %s\n", s.beats, s.beat_source.c_str());
    if (s.segments > 0) std::printf("  %d segments, %d seams\n", s.segments, s.seams);
    std::printf("open it in a browser: file://%s\n", args->output.c_str());
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("preview", "Write an HTML page that plays a dance in 3D with its song", 70,
                        SetupPreview);

}  // namespace choreo::cli
