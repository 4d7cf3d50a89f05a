// choreo analyze AUDIO [-o OUT.h5] [--fps 60|30] [--start-bpm X] [--bpm X] [--cqt ALG] [--json]:
// librosa-compatible music features and beats of one audio file (docs/audio.md).
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/argument_checks.h"
#include "cli/command.h"
#include "core/audio/analysis.h"
#include "core/error.h"
#include "storage/analysis_file.h"
#include "storage/audio_file.h"

namespace choreo::cli {
namespace {

struct AnalyzeOptions {
  std::string input;
  std::string output;
  double fps = 60.0;
  double start_bpm = 120.0;
  double bpm = 0.0;
  std::string cqt = "full-rate";
  bool json = false;
  bool compress = false;
};

// `quiet`: with -o, print nothing (errors only); without -o the printed result is the output.
void RunAnalyze(const AnalyzeOptions& options, bool quiet) {
  audio::RequireAnalysisFps(options.fps, "--fps");
  if (!options.output.empty()) {
    CheckOutput(options.output, {"-o", {"h5"}, {{"AUDIO", options.input}}});
  }
  audio::AnalysisSettings settings;
  settings.fps = options.fps;
  settings.start_bpm = options.start_bpm;
  settings.fixed_bpm = options.bpm;
  settings.cqt = audio::ParseCqtAlgorithm(options.cqt);
  settings.source_name = options.input;
  const storage::AudioFileAnalysis file =
      storage::AnalyzeAudioFileFully(options.input, settings, !options.output.empty());
  const storage::DecodedAudio& decoded = file.decoded;
  const audio::AnalysisResult& analysis = file.analysis;
  if (!options.output.empty()) {
    storage::AnalysisSource source;
    source.file = options.input;
    source.sample_rate = decoded.source_sample_rate;
    source.channels = decoded.source_channels;
    source.frames = decoded.source_frames;
    storage::WriteAnalysisFile(options.output, analysis, decoded.samples, source, settings,
                               options.compress);
  }
  const double duration = static_cast<double>(analysis.sample_count) / analysis.sample_rate;
  const double frame_seconds = audio::kHopLength / analysis.sample_rate;
  if (options.json) {
    nlohmann::json out;
    out["file"] = options.input;
    out["duration_s"] = duration;
    out["fps"] = options.fps;
    out["tempo_bpm"] = analysis.beats_default_tempo_bpm;
    nlohmann::json times = nlohmann::json::array();
    for (std::int64_t b : analysis.beats_default) times.push_back(b * frame_seconds);
    out["beat_times"] = times;
    out["beat_frames"] = analysis.beats_default;
    if (!options.output.empty()) out["output"] = options.output;
    std::printf("%s\n", out.dump().c_str());
  } else if (!quiet || options.output.empty()) {
    std::printf("%s: %.2f s, tempo %.2f BPM, %zu beats%s%s\n", options.input.c_str(), duration,
                analysis.beats_default_tempo_bpm, analysis.beats_default.size(),
                options.output.empty() ? "" : " -> ", options.output.c_str());
  }
}

void SetupAnalyze(CLI::App* command) {
  auto options = std::make_shared<AnalyzeOptions>();
  auto common = AddCommonOptions(command);
  command
      ->add_option("AUDIO", options->input,
                   "Audio file: anything libsndfile reads (WAV, FLAC, OGG/Vorbis, Opus, MP3)")
      ->required();
  command->add_option("-o,--output", options->output,
                      "HDF5 file to write (librosa-compatible datasets, see docs/audio.md)");
  command->add_option("--fps", options->fps, "Feature frame rate: 60 (30720 Hz) or 30 (15360 Hz)")
      ->capture_default_str();
  command
      ->add_option("--start-bpm", options->start_bpm, "Centre of the tempo prior for beat tracking")
      ->check(Tempo())
      ->capture_default_str();
  command
      ->add_option("--bpm", options->bpm,
                   "Known tempo: track beats at this BPM instead of estimating it (librosa "
                   "beat_track's bpm); `beats` and `tempo` stay the estimates")
      ->check(Tempo());
  command
      ->add_option("--cqt", options->cqt,
                   "CQT for chroma CENS: full-rate (fast; chroma within 0.9999 cosine of "
                   "librosa's) or librosa (its octave-by-octave algorithm, 3x slower)")
      ->check(CLI::IsMember(audio::CqtAlgorithmNames()))
      ->capture_default_str();
  command->add_flag("--json", options->json, "Print tempo and beat times as JSON");
  command->add_flag("--compress", options->compress,
                    "Gzip the output's datasets (half the size; writing takes longer than the "
                    "analysis)");
  command->callback([options, common] {
    CommandScope scope(*common);
    RunAnalyze(*options, common->quiet);
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("analyze", "Music features and beats of an audio file", 10, SetupAnalyze);

}  // namespace choreo::cli
