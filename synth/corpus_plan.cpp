#include "synth/corpus_plan.h"

#include <cstdio>

#include "core/error.h"
#include "core/util/random.h"

namespace choreo::synth {

const char* SplitName(Split split) {
  switch (split) {
    case Split::kTrain: return "train";
    case Split::kVal: return "val";
    case Split::kTest: return "test";
  }
  return "train";
}

CorpusPlan PlanCorpus(const CorpusPlanSettings& settings) {
  Require(settings.songs >= 1 && settings.songs <= kMaxSongs, ErrorKind::kUsage,
          "--songs must be between 1 and " + std::to_string(kMaxSongs) +
              " (10 styles x 9 tempos), got " + std::to_string(settings.songs));
  Require(settings.dances_per_song >= 1 && settings.dances_per_song <= kMaxDancesPerSong,
          ErrorKind::kUsage,
          "--dances-per-song must be between 1 and " + std::to_string(kMaxDancesPerSong) +
              ", got " + std::to_string(settings.dances_per_song));
  Require(settings.seconds >= 2.0 && settings.seconds <= 600.0, ErrorKind::kUsage,
          "--seconds must be between 2 and 600, got " + std::to_string(settings.seconds));
  const auto& styles = MusicStyles();
  const int style_count = static_cast<int>(styles.size());
  CorpusPlan plan;
  plan.settings = settings;
  bool has_val = false, has_test = false;
  for (int i = 0; i < settings.songs; ++i) {
    SongPlan song;
    song.style = i % style_count;
    const int k = i / style_count;
    song.digit = k < 6 ? (song.style + k) % 6 : k;
    const MusicStyle& style = styles[song.style];
    song.music_id = "m" + std::string(style.code) + std::to_string(song.digit);
    song.split = i % 7 == 5 ? Split::kVal : i % 7 == 6 ? Split::kTest : Split::kTrain;
    has_val |= song.split == Split::kVal;
    has_test |= song.split == Split::kTest;
    util::Random random(
        util::MixSeed(util::MixSeed(settings.seed, 1), static_cast<std::uint64_t>(i)));
    song.spec.style = song.style;
    song.spec.bpm = style.TempoForDigit(song.digit);
    song.spec.tonic = static_cast<int>(random.Below(12));
    song.spec.seconds = settings.seconds;
    song.spec.first_beat_s = std::min(random.Uniform(0.2, 0.6), 0.25 * settings.seconds);
    song.spec.seed = random.Bits();
    plan.songs.push_back(song);
  }
  // Small corpora: the last song is the test song, the one before it the validation song.
  const int n = settings.songs;
  if (!has_test && n >= 2) plan.songs[n - 1].split = Split::kTest;
  if (!has_val && n >= 3) plan.songs[n - 2].split = Split::kVal;

  for (int i = 0; i < n; ++i) {
    const SongPlan& song = plan.songs[i];
    const MusicStyle& style = styles[song.style];
    for (int j = 0; j < settings.dances_per_song; ++j) {
      DancePlan dance;
      dance.song = i;
      dance.dancer = 3 * song.style + j % 3 + 1;
      dance.choreography = j + 1;
      dance.basic = j % 2 == 0;
      dance.seed =
          util::MixSeed(util::MixSeed(settings.seed, 2), static_cast<std::uint64_t>(i * 100 + j));
      char name[64];
      std::snprintf(name, sizeof(name), "%.*s_%s_cAll_d%02d_%s_ch%02d",
                    static_cast<int>(style.genre.size()), style.genre.data(),
                    dance.basic ? "sBM" : "sFM", dance.dancer, song.music_id.c_str(),
                    dance.choreography);
      dance.name = name;
      plan.dances.push_back(dance);
    }
  }
  return plan;
}

DanceSpec PlannedDanceSpec(const CorpusPlan& plan, const DancePlan& dance,
                           const std::vector<double>& beat_times, int beats_per_bar) {
  const SongPlan& song = plan.songs[std::size_t(dance.song)];
  DanceSpec spec;
  spec.style = song.style;
  spec.beat_times = beat_times;
  spec.beats_per_bar = beats_per_bar;
  spec.seconds = song.spec.seconds;
  spec.basic = dance.basic;
  spec.dancer = dance.dancer;
  spec.seed = dance.seed;
  return spec;
}

}  // namespace choreo::synth
