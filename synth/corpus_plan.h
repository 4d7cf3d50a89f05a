// What a synthetic corpus holds, decided before anything is rendered: its songs (music ids of
// the AIST++ form mXXN, the style from the two letters, the tempo from the digit by AIST++'s own
// rule, a key, a split) and its dances (AIST++ sequence names gXX_sBM_cAll_dNN_mXXN_chNN, a
// dancer, basic or free). Pure and cheap, so the writer, the CLI and the tests agree on names.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "synth/dance_synthesizer.h"
#include "synth/music_synthesizer.h"

namespace choreo::synth {

inline constexpr int kMaxSongs = 90;          // 10 styles x digits 0-8 (80-160 BPM)
inline constexpr int kMaxDancesPerSong = 99;  // chNN has two digits

struct CorpusPlanSettings {
  int songs = 10;
  int dances_per_song = 4;
  double seconds = 20.0;
  std::uint64_t seed = 1;
};

enum class Split { kTrain, kVal, kTest };
const char* SplitName(Split split);  // "train", "val", "test"

struct SongPlan {
  std::string music_id;  // "mBR0"
  int style = 0;         // index into MusicStyles()
  int digit = 0;         // the music id's digit; tempo = MusicStyle::TempoForDigit(digit)
  Split split = Split::kTrain;
  SongSpec spec;
};

struct DancePlan {
  std::string name;      // "gBR_sBM_cAll_d01_mBR0_ch01"
  int song = 0;          // index into CorpusPlan::songs
  int dancer = 1;        // dNN
  int choreography = 1;  // chNN
  bool basic = true;     // sBM (basic) or sFM (free)
  std::uint64_t seed = 1;
};

struct CorpusPlan {
  CorpusPlanSettings settings;
  std::vector<SongPlan> songs;
  std::vector<DancePlan> dances;  // song by song
};

// Song i has style i % 10 (AIST++ genre order) and the (i / 10)-th digit of that style, so the
// first 60 songs are AIST++'s mXX0-mXX5. Songs with i % 7 == 5 are validation, i % 7 == 6
// test, the rest training (a small corpus still gets one validation and one test song when it
// has at least three). Dances alternate sBM and sFM; dancers d01-d30, three per genre.
// Throws Error(kUsage) for counts outside 1..kMaxSongs, 1..kMaxDancesPerSong or a length
// outside 2..600 s.
CorpusPlan PlanCorpus(const CorpusPlanSettings& settings);

// The spec of a planned dance to its song's beats.
DanceSpec PlannedDanceSpec(const CorpusPlan& plan, const DancePlan& dance,
                           const std::vector<double>& beat_times, int beats_per_bar);

}  // namespace choreo::synth
