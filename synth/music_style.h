// Music styles of the synthetic corpus: one per AIST++ genre, so that a synthetic music id such
// as "mHO3" names its style the way AIST++ music ids name their genre. Each style is plain data
// (meter, tempo rule, drum pattern, bass line, chord progression, instrument timbres); the
// music synthesizer renders it. Patterns are strings with one character per grid step of a bar.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace choreo::synth {

enum class Wave {
  kSine,
  kTriangle,
  kSaw,
  kSquare,
  kOrgan,          // drawbar-like sum of harmonics
  kElectricPiano,  // sine with a fast-decaying bell partial
  kPad,            // two detuned saws, slow attack
  kPluck,          // saw through a closing filter
  kBrass,          // saw with a quick filter swell
  kPiano,          // decaying harmonics, the higher ones faster
};

// One pitched instrument.
struct Timbre {
  Wave wave = Wave::kSine;
  double cutoff_hz = 2000.0;   // low-pass cutoff: the brightness of the sound
  double filter_env_hz = 0.0;  // extra cutoff at the note start, decaying with decay_s
  double attack_s = 0.005;
  double decay_s = 0.3;
  double sustain = 0.6;  // level after the decay, 0..1
  double release_s = 0.08;
  double detune_cents = 0.0;  // second oscillator of kPad / kSaw
  double drive = 0.0;         // tanh saturation (0 = clean)
  double gain = 0.3;
};

// The drum sounds of a style.
struct DrumKit {
  double kick_start_hz = 150.0, kick_end_hz = 50.0, kick_decay_s = 0.25, kick_gain = 0.9;
  double kick_click = 0.0;  // the beater's click (high-passed), so beats without a snare show
  double snare_tone_hz = 190.0, snare_decay_s = 0.16, snare_noise = 0.7, snare_gain = 0.6;
  double clap_gain = 0.0;
  double hat_cutoff_hz = 7000.0, hat_decay_s = 0.04, open_hat_decay_s = 0.25, hat_gain = 0.25;
  double ride_gain = 0.0;
};

// Per-step drum hits of one bar: 'X' accent, 'x' normal, 'o' ghost, '.' nothing; an empty
// pattern is a drum the style does not use.
struct DrumPattern {
  std::string_view kick, snare, clap, closed_hat, open_hat, ride;
};

enum class ChordQuality { kMajor, kMinor, kDominant7, kMinor7, kMajor7, kPower };

struct Chord {
  int root = 0;  // semitones above the song's tonic
  ChordQuality quality = ChordQuality::kMajor;
};

struct MusicStyle {
  std::string_view genre;  // AIST++ genre code: "gBR"
  std::string_view code;   // the two letters of the music id: "BR" (mBR0 ... mBR8)
  std::string_view name;   // the dance genre: "break"
  std::string_view music;  // what the music is: "breakbeat"
  int beats_per_bar = 4;   // the meter: 4 (4/4) or 3 (3/4)
  int steps_per_beat = 4;  // grid of the patterns: 4 sixteenths, 3 triplets, 2 eighths
  double swing = 0.0;      // delay of the off-beat eighth, as a fraction of a beat (0 = straight)
  bool minor = false;
  double tempo_base = 80.0;  // bpm = tempo_base + tempo_step * digit of the music id (AIST++)
  double tempo_step = 10.0;
  DrumPattern drums;
  DrumKit kit;
  // Per step: 'R' root, 'r' root an octave up, '3' third, '5' fifth, '7' seventh, 'A' the
  // semitone below the next bar's root (walking bass), '-' hold, '.' rest.
  std::string_view bass_line;
  Timbre bass;
  std::array<Chord, 4> progression;  // one chord per bar, repeating
  std::string_view chord_rhythm;     // per step: 'x' strike the chord, '-' hold, '.' silence
  Timbre chords;

  int StepsPerBar() const { return beats_per_bar * steps_per_beat; }
  // Tempo of music id digit `digit` (0..8): 80-160 BPM, AIST++'s start_bpm rule.
  double TempoForDigit(int digit) const { return tempo_base + tempo_step * digit; }
};

// The ten styles in AIST++ genre order: BR PO LO MH LH HO WA KR JS JB.
const std::vector<MusicStyle>& MusicStyles();
// Index into MusicStyles() of a genre ("gHO"), a code ("HO") or a music id ("mHO3"); -1 if none.
int FindMusicStyle(std::string_view genre_code_or_music_id);
// "A minor", "F# major".
std::string KeyName(int tonic_pitch_class, bool minor);
// Pitch classes (0 = C) of a chord built on `tonic + chord.root`.
std::vector<int> ChordPitchClasses(int tonic_pitch_class, const Chord& chord);

}  // namespace choreo::synth
