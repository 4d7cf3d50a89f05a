// The music synthesizer: renders a song of a MusicStyle (drums, bass and chords) at 44.1 kHz and
// reports its true beat times. Tempo is constant; beat k sounds at first_beat_s + k * 60 / bpm,
// and the drum and bass onsets of the patterns start exactly there.
#pragma once

#include <cstdint>
#include <vector>

#include "synth/music_style.h"

namespace choreo::synth {

struct SongSpec {
  int style = 0;              // index into MusicStyles()
  double bpm = 120.0;         // 80..160
  int tonic = 9;              // pitch class of the key's tonic, 0 = C ... 11 = B
  double seconds = 20.0;      // length of the song
  double first_beat_s = 0.5;  // time of the first downbeat
  std::uint64_t seed = 1;     // velocity humanisation and drum noise
};

struct MusicSettings {
  double sample_rate = 44100.0;
  double peak = 0.89;  // the song is scaled so its largest sample is this (about -1 dBFS)
};

struct Song {
  SongSpec spec;
  int beats_per_bar = 4;
  double sample_rate = 44100.0;
  std::vector<float> samples;      // mono, in [-1, 1]
  std::vector<double> beat_times;  // seconds, ascending, all inside the song
  std::vector<int> downbeats;      // indices into beat_times of the first beat of each bar
};

// Throws Error(kInvalidInput) for a style index out of range, bpm outside 40..300, or a length
// that holds no beat.
Song SynthesizeSong(const SongSpec& spec, const MusicSettings& settings = {});

}  // namespace choreo::synth
