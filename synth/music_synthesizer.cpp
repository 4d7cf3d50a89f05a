#include "synth/music_synthesizer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/util/random.h"
#include "synth/instruments.h"

namespace choreo::synth {
namespace {

// Velocity of step `step` of a drum pattern; an empty pattern is silent.
double Velocity(std::string_view pattern, int step) {
  if (step >= static_cast<int>(pattern.size())) return 0.0;
  switch (pattern[step]) {
    case 'X': return 1.0;
    case 'x': return 0.75;
    case 'o': return 0.4;
    default: return 0.0;
  }
}

// Position of grid step `step` of a bar, in beats from the bar start (swing delays off-beats).
double StepOffsetBeats(const MusicStyle& style, int step) {
  const int beat = step / style.steps_per_beat;
  const int sub = step % style.steps_per_beat;
  double offset = static_cast<double>(sub) / style.steps_per_beat;
  if (style.steps_per_beat == 4) {
    if (sub == 2) offset += style.swing;
    if (sub == 1 || sub == 3) offset += 0.5 * style.swing;
  } else if (style.steps_per_beat == 2 && sub == 1) {
    offset += style.swing;
  }
  return beat + offset;
}

// MIDI note of pitch class `pc` in [low, low + 12).
int PlaceInOctave(int pc, int low) {
  int note = low + ((pc - low) % 12 + 12) % 12;
  return note;
}

int ChordInterval(const Chord& chord, char degree) {
  const bool minor =
      chord.quality == ChordQuality::kMinor || chord.quality == ChordQuality::kMinor7;
  switch (degree) {
    case 'r': return 12;
    case '3': return chord.quality == ChordQuality::kPower ? 7 : (minor ? 3 : 4);
    case '5': return 7;
    case '7':
      if (chord.quality == ChordQuality::kMajor7) return 11;
      if (chord.quality == ChordQuality::kPower || chord.quality == ChordQuality::kMajor) return 12;
      return 10;
    default: return 0;
  }
}

// Steps a note struck at `step` lasts: itself plus the '-' steps after it.
int HeldSteps(std::string_view pattern, int step) {
  int n = 1;
  while (step + n < static_cast<int>(pattern.size()) && pattern[step + n] == '-') ++n;
  return n;
}

const MusicStyle& CheckedStyle(const SongSpec& spec) {
  const auto& styles = MusicStyles();
  Require(spec.style >= 0 && spec.style < static_cast<int>(styles.size()), ErrorKind::kInvalidInput,
          "synth: music style " + std::to_string(spec.style) + " does not exist");
  Require(spec.bpm >= 40.0 && spec.bpm <= 300.0, ErrorKind::kInvalidInput,
          "synth: tempo " + std::to_string(spec.bpm) + " BPM is outside 40-300");
  Require(spec.first_beat_s >= 0.0 && spec.first_beat_s < spec.seconds, ErrorKind::kInvalidInput,
          "synth: a song of " + std::to_string(spec.seconds) + " s has no beat");
  return styles[spec.style];
}

// The song's true beats, and which of them start a bar.
void PlaceBeats(const MusicStyle& style, Song* song) {
  const SongSpec& spec = song->spec;
  const double period = 60.0 / spec.bpm;
  for (int k = 0;; ++k) {
    const double t = spec.first_beat_s + k * period;
    if (t >= spec.seconds) break;
    if (k % style.beats_per_bar == 0) song->downbeats.push_back(k);
    song->beat_times.push_back(t);
  }
}

// Plays the style's bars into a buffer. The humanising stream and the drums' noise are drawn in
// the order the notes are struck, so the same seed gives the same samples.
class BarPlayer {
 public:
  BarPlayer(const SongSpec& spec, const MusicStyle& style, AudioBuffer* buffer)
      : spec_(spec),
        style_(style),
        buffer_(*buffer),
        humanise_(util::MixSeed(spec.seed, 1)),
        noise_(util::MixSeed(spec.seed, 2)) {}

  void PlayBar(int bar) {
    const double bar_start = spec_.first_beat_s + bar * style_.beats_per_bar * period_;
    const Chord& chord = style_.progression[bar % 4];
    const Chord& next_chord = style_.progression[(bar + 1) % 4];
    const bool fill_bar = bar % 8 == 7;  // a snare fill on the last beat of every 8 bars
    const bool b_section = (bar / 8) % 2 == 1;
    for (int step = 0; step < style_.StepsPerBar(); ++step) {
      const double t = bar_start + StepOffsetBeats(style_, step) * period_;
      if (t >= spec_.seconds) break;
      Drums(step, t, fill_bar, b_section);
      Bass(step, t, chord, next_chord);
      Chords(step, t, chord, b_section);
    }
  }

 private:
  double Vary(double velocity) { return velocity * (0.92 + 0.16 * humanise_.Uniform()); }

  void Drums(int step, double t, bool fill_bar, bool b_section) {
    const DrumPattern& d = style_.drums;
    const DrumKit& kit = style_.kit;
    if (double v = Velocity(d.kick, step); v > 0) AddKick(buffer_, t, Vary(v), kit, noise_);
    double snare = Velocity(d.snare, step);
    const int steps = style_.StepsPerBar();
    if (fill_bar && step >= steps - style_.steps_per_beat) {
      snare = std::max(snare, 0.45 + 0.5 * (step % style_.steps_per_beat) / style_.steps_per_beat);
    }
    if (snare > 0) {
      DrumKit fill_kit = kit;
      if (fill_kit.snare_gain <= 0.0) fill_kit.snare_gain = 0.5;  // fills need a snare in any style
      AddSnare(buffer_, t, Vary(snare), fill_kit, noise_);
    }
    if (double v = Velocity(d.clap, step); v > 0) AddClap(buffer_, t, Vary(v), kit, noise_);
    if (double v = Velocity(d.closed_hat, step); v > 0) {
      AddHat(buffer_, t, Vary(v) * (b_section ? 1.2 : 1.0), false, kit, noise_);
    }
    if (double v = Velocity(d.open_hat, step); v > 0)
      AddHat(buffer_, t, Vary(v), true, kit, noise_);
    if (double v = Velocity(d.ride, step); v > 0) AddRide(buffer_, t, Vary(v), kit, noise_);
  }

  void Bass(int step, double t, const Chord& chord, const Chord& next_chord) {
    const char b = style_.bass_line[step];
    if (b == '.' || b == '-') return;
    int note = PlaceInOctave(spec_.tonic + chord.root, 33);  // A1 .. G#2
    if (b == 'A') {
      note = PlaceInOctave(spec_.tonic + next_chord.root, 33) - 1;
    } else {
      note += ChordInterval(chord, b);
    }
    const double hold = HeldSteps(style_.bass_line, step) * step_seconds_ * 0.85;
    AddNote(buffer_, t, hold, MidiFrequency(note), Vary(0.9), style_.bass);
  }

  void Chords(int step, double t, const Chord& chord, bool b_section) {
    if (style_.chord_rhythm[step] != 'x') return;
    const double hold = HeldSteps(style_.chord_rhythm, step) * step_seconds_ * 0.9;
    std::vector<int> notes;
    for (int pc : ChordPitchClasses(spec_.tonic, chord)) notes.push_back(PlaceInOctave(pc, 60));
    if (b_section) notes.push_back(PlaceInOctave(spec_.tonic + chord.root, 72));
    std::sort(notes.begin(), notes.end());
    const double velocity = Vary(0.8);
    for (int note : notes) AddNote(buffer_, t, hold, MidiFrequency(note), velocity, style_.chords);
  }

  const SongSpec& spec_;
  const MusicStyle& style_;
  AudioBuffer& buffer_;
  util::Random humanise_;
  NoiseSource noise_;
  const double period_ = 60.0 / spec_.bpm;
  const double step_seconds_ = period_ / style_.steps_per_beat;
};

// Scales the mix so that its peak is `peak` (a silent mix stays silent).
void Normalise(double peak, std::vector<float>* samples) {
  float max_abs = 0.0f;
  for (float s : *samples) max_abs = std::max(max_abs, std::abs(s));
  const float scale = max_abs > 0.0f ? static_cast<float>(peak) / max_abs : 0.0f;
  for (float& s : *samples) s *= scale;
}

}  // namespace

Song SynthesizeSong(const SongSpec& spec, const MusicSettings& settings) {
  const MusicStyle& style = CheckedStyle(spec);
  Song song;
  song.spec = spec;
  song.beats_per_bar = style.beats_per_bar;
  song.sample_rate = settings.sample_rate;
  PlaceBeats(style, &song);

  AudioBuffer buffer;
  buffer.sample_rate = settings.sample_rate;
  buffer.samples.assign(static_cast<std::size_t>(std::ceil(spec.seconds * settings.sample_rate)),
                        0.0f);
  BarPlayer player(spec, style, &buffer);
  for (int bar = 0; bar < static_cast<int>(song.downbeats.size()); ++bar) player.PlayBar(bar);
  Normalise(settings.peak, &buffer.samples);
  song.samples = std::move(buffer.samples);
  return song;
}

}  // namespace choreo::synth
