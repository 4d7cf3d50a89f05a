#include "synth/music_style.h"

namespace choreo::synth {
namespace {

Timbre MakeTimbre(Wave wave, double cutoff_hz, double decay_s, double sustain, double gain) {
  Timbre t;
  t.wave = wave;
  t.cutoff_hz = cutoff_hz;
  t.decay_s = decay_s;
  t.sustain = sustain;
  t.gain = gain;
  return t;
}

MusicStyle Break() {
  MusicStyle s;
  s.genre = "gBR", s.code = "BR", s.name = "break", s.music = "breakbeat";
  s.swing = 0.04, s.minor = true;
  //            1...2...3...4...
  s.drums.kick = "X.....x.X.x.....";
  s.drums.snare = "....X..o....X..o";
  s.drums.closed_hat = "x.x.x.x.x.x.x.x.";
  s.drums.open_hat = "..............o.";
  s.kit.kick_start_hz = 160, s.kit.kick_end_hz = 52, s.kit.kick_decay_s = 0.22;
  s.kit.snare_tone_hz = 210, s.kit.snare_decay_s = 0.2, s.kit.snare_noise = 0.8,
  s.kit.snare_gain = 0.75;
  s.bass_line = "R..R..R.5..R..7.";
  s.bass = MakeTimbre(Wave::kSaw, 500, 0.18, 0.5, 0.32);
  s.bass.filter_env_hz = 1400;
  s.progression = {{{0, ChordQuality::kMinor7},
                    {0, ChordQuality::kMinor7},
                    {10, ChordQuality::kMajor},
                    {8, ChordQuality::kMajor}}};
  s.chord_rhythm = "x-....x-........";
  s.chords = MakeTimbre(Wave::kBrass, 2200, 0.12, 0.5, 0.14);
  s.chords.filter_env_hz = 2500;
  return s;
}

MusicStyle Pop() {
  MusicStyle s;
  s.genre = "gPO", s.code = "PO", s.name = "pop", s.music = "electro funk";
  s.minor = true;
  s.drums.kick = "X.....X.X.....x.";
  s.drums.clap = "....X.......X...";
  s.drums.closed_hat = "xoxoxoxoxoxoxoxo";
  s.kit.kick_start_hz = 120, s.kit.kick_end_hz = 45, s.kit.kick_decay_s = 0.35;
  s.kit.snare_gain = 0.0, s.kit.clap_gain = 0.7;
  s.kit.hat_cutoff_hz = 9000, s.kit.hat_decay_s = 0.025, s.kit.hat_gain = 0.2;
  s.bass_line = "R.R.R.r.R.R.5.R.";
  s.bass = MakeTimbre(Wave::kSquare, 900, 0.1, 0.6, 0.22);
  s.progression = {{{0, ChordQuality::kMinor},
                    {5, ChordQuality::kMinor},
                    {0, ChordQuality::kMinor},
                    {7, ChordQuality::kMinor}}};
  s.chord_rhythm = "..x...x...x...x.";
  s.chords = MakeTimbre(Wave::kPluck, 900, 0.09, 0.0, 0.18);
  s.chords.filter_env_hz = 3500;
  return s;
}

MusicStyle Lock() {
  MusicStyle s;
  s.genre = "gLO", s.code = "LO", s.name = "lock", s.music = "funk";
  s.swing = 0.06;
  s.drums.kick = "X..x....X.x.....";
  s.drums.snare = "....X.......X...";
  s.drums.closed_hat = "x.x.x.x.x.x.x.x.";
  s.drums.open_hat = "......o.......o.";
  s.kit.kick_start_hz = 140, s.kit.kick_end_hz = 60, s.kit.kick_decay_s = 0.18;
  s.kit.snare_tone_hz = 230, s.kit.snare_decay_s = 0.13, s.kit.snare_noise = 0.6;
  s.bass_line = "R..R.5.7r..R.3.5";
  s.bass = MakeTimbre(Wave::kSaw, 650, 0.14, 0.4, 0.3);
  s.bass.filter_env_hz = 2200;
  s.progression = {{{0, ChordQuality::kDominant7},
                    {5, ChordQuality::kDominant7},
                    {0, ChordQuality::kDominant7},
                    {7, ChordQuality::kDominant7}}};
  s.chord_rhythm = "x.....x...x.....";
  s.chords = MakeTimbre(Wave::kBrass, 3000, 0.1, 0.3, 0.15);
  s.chords.filter_env_hz = 4000;
  return s;
}

MusicStyle MiddleHipHop() {
  MusicStyle s;
  s.genre = "gMH", s.code = "MH", s.name = "middle hip-hop", s.music = "boom-bap";
  s.swing = 0.1, s.minor = true;
  s.drums.kick = "X......xX.x.....";
  s.drums.snare = "....X.......X...";
  s.drums.closed_hat = "x.x.x.x.x.x.x.x.";
  s.kit.kick_start_hz = 110, s.kit.kick_end_hz = 48, s.kit.kick_decay_s = 0.3;
  s.kit.kick_click = 0.5;
  s.kit.snare_tone_hz = 180, s.kit.snare_decay_s = 0.22, s.kit.snare_noise = 0.9;
  s.kit.hat_cutoff_hz = 6000, s.kit.hat_decay_s = 0.05;
  s.bass_line = "R-----R-5-------";
  s.bass = MakeTimbre(Wave::kTriangle, 350, 0.6, 0.7, 0.4);
  s.progression = {{{0, ChordQuality::kMinor7},
                    {5, ChordQuality::kMinor7},
                    {8, ChordQuality::kMajor7},
                    {7, ChordQuality::kMinor7}}};
  s.chord_rhythm = "x-------x-------";
  s.chords = MakeTimbre(Wave::kElectricPiano, 2500, 0.8, 0.4, 0.16);
  return s;
}

MusicStyle LaHipHop() {
  MusicStyle s;
  s.genre = "gLH", s.code = "LH", s.name = "LA hip-hop", s.music = "west-coast";
  s.swing = 0.08;
  s.drums.kick = "X.....X.X.......";
  s.drums.snare = "....X.......X...";
  s.drums.clap = "....x.......x...";
  s.drums.closed_hat = "xxx.xxx.xxx.xxx.";
  s.kit.kick_start_hz = 90, s.kit.kick_end_hz = 40, s.kit.kick_decay_s = 0.5;
  s.kit.kick_click = 0.5;
  s.kit.snare_tone_hz = 200, s.kit.snare_decay_s = 0.15, s.kit.clap_gain = 0.4;
  s.kit.hat_cutoff_hz = 8000, s.kit.hat_decay_s = 0.03, s.kit.hat_gain = 0.18;
  s.bass_line = "R-----5-R---3-5-";
  s.bass = MakeTimbre(Wave::kSine, 300, 0.9, 0.8, 0.5);
  s.progression = {{{0, ChordQuality::kMajor7},
                    {2, ChordQuality::kMinor7},
                    {4, ChordQuality::kMinor7},
                    {5, ChordQuality::kMajor7}}};
  s.chord_rhythm = "x---------------";
  s.chords = MakeTimbre(Wave::kPad, 1800, 1.0, 0.8, 0.12);
  s.chords.attack_s = 0.15, s.chords.detune_cents = 12;
  return s;
}

MusicStyle House() {
  MusicStyle s;
  s.genre = "gHO", s.code = "HO", s.name = "house", s.music = "four-on-the-floor";
  s.minor = true;
  s.tempo_base = 110, s.tempo_step = 5;  // AIST++: mHO start_bpm = digit * 5 + 110
  s.drums.kick = "X...X...X...X...";
  s.drums.clap = "....X.......X...";
  s.drums.closed_hat = "x.o.x.o.x.o.x.o.";
  s.drums.open_hat = "..x...x...x...x.";
  s.kit.kick_start_hz = 130, s.kit.kick_end_hz = 50, s.kit.kick_decay_s = 0.28,
  s.kit.kick_gain = 1.0;
  s.kit.kick_click = 0.5;
  s.kit.snare_gain = 0.0, s.kit.clap_gain = 0.55;
  s.kit.hat_cutoff_hz = 9500, s.kit.hat_decay_s = 0.03, s.kit.open_hat_decay_s = 0.18;
  s.bass_line = "..R...R...R...r.";
  s.bass = MakeTimbre(Wave::kSaw, 800, 0.12, 0.3, 0.28);
  s.bass.filter_env_hz = 900;
  s.progression = {{{0, ChordQuality::kMinor7},
                    {8, ChordQuality::kMajor7},
                    {10, ChordQuality::kMajor},
                    {0, ChordQuality::kMinor7}}};
  s.chord_rhythm = "x..x..x...x..x..";
  s.chords = MakeTimbre(Wave::kOrgan, 4000, 0.12, 0.3, 0.12);
  return s;
}

MusicStyle Waack() {
  MusicStyle s;
  s.genre = "gWA", s.code = "WA", s.name = "waack", s.music = "disco";
  s.drums.kick = "X...X...X...X...";
  s.drums.snare = "....X.......X...";
  s.drums.closed_hat = "xxxxxxxxxxxxxxxx";
  s.drums.open_hat = "..x...x...x...x.";
  s.kit.kick_start_hz = 150, s.kit.kick_end_hz = 58, s.kit.kick_decay_s = 0.2;
  s.kit.snare_tone_hz = 220, s.kit.snare_decay_s = 0.14;
  s.kit.hat_gain = 0.15, s.kit.open_hat_decay_s = 0.2;
  s.bass_line = "R.r.R.r.R.r.5.r.";
  s.bass = MakeTimbre(Wave::kSaw, 1200, 0.1, 0.5, 0.24);
  s.progression = {{{0, ChordQuality::kMajor7},
                    {9, ChordQuality::kMinor7},
                    {2, ChordQuality::kMinor7},
                    {7, ChordQuality::kDominant7}}};
  s.chord_rhythm = "x-------x-------";
  s.chords = MakeTimbre(Wave::kPad, 5000, 0.8, 0.9, 0.1);
  s.chords.attack_s = 0.06, s.chords.detune_cents = 18;
  return s;
}

MusicStyle Krump() {
  MusicStyle s;
  s.genre = "gKR", s.code = "KR", s.name = "krump", s.music = "heavy half-step";
  s.minor = true;
  s.drums.kick = "X.x.....X.x.....";
  s.drums.snare = "....X.......X...";
  s.drums.clap = "....X.......X...";
  s.drums.closed_hat = "x...x...x...x...";
  s.kit.kick_start_hz = 100, s.kit.kick_end_hz = 38, s.kit.kick_decay_s = 0.45,
  s.kit.kick_gain = 1.0;
  s.kit.snare_tone_hz = 160, s.kit.snare_decay_s = 0.25, s.kit.snare_noise = 1.0;
  s.kit.snare_gain = 0.8, s.kit.clap_gain = 0.4, s.kit.hat_cutoff_hz = 5000;
  s.bass_line = "R.R.....R.R.....";
  s.bass = MakeTimbre(Wave::kSquare, 380, 0.3, 0.6, 0.3);
  s.bass.drive = 2.5;
  s.progression = {{{0, ChordQuality::kPower},
                    {1, ChordQuality::kPower},
                    {0, ChordQuality::kPower},
                    {10, ChordQuality::kPower}}};
  s.chord_rhythm = "x-------x-------";
  s.chords = MakeTimbre(Wave::kSaw, 700, 0.5, 0.6, 0.12);
  s.chords.drive = 1.5;
  return s;
}

MusicStyle StreetJazz() {
  MusicStyle s;
  s.genre = "gJS", s.code = "JS", s.name = "street jazz", s.music = "swing";
  s.steps_per_beat = 3;  // triplets: the swung eighth is the third triplet
  //              1  2  3  4
  s.drums.kick = "o..o..o..o..";
  s.drums.closed_hat = "...x.....x..";
  s.drums.ride = "x..x.xx..x.x";
  s.drums.snare = "..........o.";
  s.kit.kick_start_hz = 90, s.kit.kick_end_hz = 55, s.kit.kick_decay_s = 0.2, s.kit.kick_gain = 0.6;
  s.kit.snare_noise = 1.0, s.kit.snare_decay_s = 0.25, s.kit.snare_gain = 0.3;
  s.kit.hat_cutoff_hz = 6000, s.kit.hat_decay_s = 0.06, s.kit.ride_gain = 0.25;
  s.bass_line = "R--3--5--A--";
  s.bass = MakeTimbre(Wave::kPiano, 900, 0.5, 0.3, 0.42);
  s.progression = {{{2, ChordQuality::kMinor7},
                    {7, ChordQuality::kDominant7},
                    {0, ChordQuality::kMajor7},
                    {9, ChordQuality::kDominant7}}};
  s.chord_rhythm = "x-....x-....";
  s.chords = MakeTimbre(Wave::kPiano, 3500, 0.6, 0.2, 0.15);
  return s;
}

MusicStyle BalletJazz() {
  MusicStyle s;
  s.genre = "gJB", s.code = "JB", s.name = "ballet jazz", s.music = "waltz";
  s.beats_per_bar = 3, s.steps_per_beat = 2;
  //              1 2 3
  s.drums.kick = "o.....";
  s.drums.closed_hat = "..o.o.";
  s.kit.kick_start_hz = 80, s.kit.kick_end_hz = 50, s.kit.kick_decay_s = 0.3, s.kit.kick_gain = 0.5;
  s.kit.hat_gain = 0.08, s.kit.hat_cutoff_hz = 8000;
  s.bass_line = "R-----";
  s.bass = MakeTimbre(Wave::kPiano, 1200, 0.9, 0.3, 0.45);
  s.progression = {{{0, ChordQuality::kMajor},
                    {5, ChordQuality::kMajor},
                    {7, ChordQuality::kDominant7},
                    {0, ChordQuality::kMajor}}};
  s.chord_rhythm = "..x-x-";
  s.chords = MakeTimbre(Wave::kPiano, 5000, 0.7, 0.25, 0.17);
  return s;
}

}  // namespace

const std::vector<MusicStyle>& MusicStyles() {
  static const std::vector<MusicStyle> styles = {Break(),      Pop(),       Lock(),  MiddleHipHop(),
                                                 LaHipHop(),   House(),     Waack(), Krump(),
                                                 StreetJazz(), BalletJazz()};
  return styles;
}

int FindMusicStyle(std::string_view name) {
  if (name.size() >= 3 && (name[0] == 'g' || name[0] == 'm')) name = name.substr(1, 2);
  const auto& styles = MusicStyles();
  for (std::size_t i = 0; i < styles.size(); ++i) {
    if (styles[i].code == name) return static_cast<int>(i);
  }
  return -1;
}

std::string KeyName(int tonic, bool minor) {
  static const char* const kNames[12] = {"C",  "C#", "D",  "D#", "E",  "F",
                                         "F#", "G",  "G#", "A",  "A#", "B"};
  return std::string(kNames[((tonic % 12) + 12) % 12]) + (minor ? " minor" : " major");
}

std::vector<int> ChordPitchClasses(int tonic, const Chord& chord) {
  std::vector<int> intervals;
  switch (chord.quality) {
    case ChordQuality::kMajor: intervals = {0, 4, 7}; break;
    case ChordQuality::kMinor: intervals = {0, 3, 7}; break;
    case ChordQuality::kDominant7: intervals = {0, 4, 7, 10}; break;
    case ChordQuality::kMinor7: intervals = {0, 3, 7, 10}; break;
    case ChordQuality::kMajor7: intervals = {0, 4, 7, 11}; break;
    case ChordQuality::kPower: intervals = {0, 7}; break;
  }
  std::vector<int> classes;
  for (int i : intervals) classes.push_back(((tonic + chord.root + i) % 12 + 12) % 12);
  return classes;
}

}  // namespace choreo::synth
