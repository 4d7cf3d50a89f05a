// `choreo synth`: writes a synthetic corpus in the AIST++ layout, so that the demo and the tests
// go through the same code path as real AIST++ data:
//
//   DIR/motions/<sequence>.pkl          AIST++ SMPL pickles (smpl_poses, smpl_trans, smpl_scaling)
//   DIR/music/<mXXN>.wav                44.1 kHz 16-bit mono WAV
//   DIR/music/<mXXN>.beats.json         the true beat times of the song (seconds)
//   DIR/splits/crossmodal_{train,val,test}.txt   sequence names, split by music
//   DIR/ignore_list.txt                 AIST++'s list of broken sequences (empty here)
//   DIR/synth.json                      what was made (seed, styles, tempos, moves); written last
//
// Songs are rendered in parallel, then dances, with TBB; every file is written atomically and
// the bytes do not depend on the thread count. See docs/synth.md.
#pragma once

#include <cstdint>
#include <string>

#include "core/progress.h"
#include "synth/corpus_plan.h"
#include "synth/dance_synthesizer.h"
#include "synth/music_synthesizer.h"

namespace choreo::synth {

struct SyntheticCorpusSettings {
  synth::CorpusPlanSettings plan;  // songs, dances per song, seconds, seed
  synth::MusicSettings music;
  synth::DanceSettings dance;
  // Replace an earlier corpus in the folder that was made with other settings (`--force`);
  // without it such a folder is refused.
  bool replace_other_settings = false;
};

struct SyntheticCorpusSummary {
  std::string folder;
  int songs = 0;
  int dances = 0;
  double music_seconds = 0.0;
  double dance_seconds = 0.0;
  std::uint64_t bytes = 0;  // of everything written
  int removed_stale = 0;    // files of an earlier corpus in the same folder that were removed
};

// Throws Error(kUsage) for bad counts (synth::PlanCorpus), Error(kIo) naming the folder or file
// that cannot be written. `folder` must be new, empty, or hold an earlier corpus (its synth.json,
// or the partial manifest of an interrupted run) made with the same settings, unless
// `replace_other_settings`; otherwise Error(kUsage) names the folder and the settings that
// differ, and nothing is touched. An earlier corpus is replaced: its files that the new one does
// not have are removed; nothing else in the folder is touched.
SyntheticCorpusSummary WriteSyntheticCorpus(const std::string& folder,
                                            const SyntheticCorpusSettings& settings,
                                            ProgressSink& progress);

// The JSON written beside a song as <music id>.beats.json.
std::string BeatsJson(const synth::SongPlan& plan, const synth::Song& song);

}  // namespace choreo::synth
