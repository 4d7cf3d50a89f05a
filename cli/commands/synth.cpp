// choreo synth -o DIR [--songs N] [--dances-per-song M] [--seconds S] [--seed X]: a synthetic
// corpus (music + dances) in the AIST++ layout. See docs/synth.md.
#include <chrono>
#include <cstdio>

#include "cli/argument_checks.h"
#include "cli/command.h"
#include "cli/progress_bar.h"
#include "synth/corpus_writer.h"

namespace choreo::cli {
namespace {

struct SynthOptions {
  std::string folder;
  synth::CorpusPlanSettings plan;
  bool force = false;
};

void SetupSynth(CLI::App* command) {
  auto common = AddCommonOptions(command);
  auto options = std::make_shared<SynthOptions>();
  command->add_option("-o,--output", options->folder, "Folder to write the corpus into")
      ->required();
  command
      ->add_option("--songs", options->plan.songs, "Number of songs, 1-90 (10 styles x 9 tempos)")
      ->capture_default_str()
      ->check(Between(1, synth::kMaxSongs));
  command
      ->add_option("--dances-per-song", options->plan.dances_per_song, "Dances to each song, 1-99")
      ->capture_default_str()
      ->check(Between(1, synth::kMaxDancesPerSong));
  command->add_option("--seconds", options->plan.seconds, "Length of every song and dance, 2-600")
      ->capture_default_str()
      ->check(Between(2.0, 600.0));
  command
      ->add_option("--seed", options->plan.seed, "Random seed: the same seed gives the same corpus")
      ->capture_default_str();
  command->add_flag("--force", options->force,
                    "Replace an earlier corpus in DIR made with other settings");
  command->footer(
      "Writes DIR/motions/*.pkl (AIST++ SMPL pickles), DIR/music/*.wav (+ .beats.json with the\n"
      "true beat times), DIR/splits/, DIR/ignore_list.txt and DIR/synth.json. DIR must be new,\n"
      "empty or an earlier corpus of the same settings (or of any, with --force). An AIST++-sized\n"
      "corpus: --songs 60 --dances-per-song 23.");
  command->callback([common, options] {
    CommandScope scope(*common);
    CheckOutput(options->folder, {"-o", {}, {}});
    ProgressBar bar(!common->quiet);
    const auto start = std::chrono::steady_clock::now();
    synth::SyntheticCorpusSettings settings;
    settings.plan = options->plan;
    settings.replace_other_settings = options->force;
    const synth::SyntheticCorpusSummary s =
        synth::WriteSyntheticCorpus(options->folder, settings, bar);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!common->quiet) {
      std::printf(
          "synth: %d songs and %d dances (%.1f min of motion, %.1f MB) in %s in %.1f s%s\n",
          s.songs, s.dances, s.dance_seconds / 60.0, s.bytes / 1e6, s.folder.c_str(), seconds,
          s.removed_stale
              ? (" (removed " + std::to_string(s.removed_stale) + " files of the earlier corpus)")
                    .c_str()
              : "");
    }
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("synth", "Make a synthetic corpus (music and dances) in the AIST++ layout",
                        10, SetupSynth);

}  // namespace choreo::cli
