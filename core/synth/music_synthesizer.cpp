#include "core/synth/music_synthesizer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/synth/instruments.h"
#include "core/util/random.h"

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

}  // namespace

Song SynthesizeSong(const SongSpec& spec, const MusicSettings& settings) {
  const auto& styles = MusicStyles();
  Require(spec.style >= 0 && spec.style < static_cast<int>(styles.size()), ErrorKind::kInvalidInput,
          "synth: music style " + std::to_string(spec.style) + " does not exist");
  Require(spec.bpm >= 40.0 && spec.bpm <= 300.0, ErrorKind::kInvalidInput,
          "synth: tempo " + std::to_string(spec.bpm) + " BPM is outside 40-300");
  Require(spec.first_beat_s >= 0.0 && spec.first_beat_s < spec.seconds, ErrorKind::kInvalidInput,
          "synth: a song of " + std::to_string(spec.seconds) + " s has no beat");
  const MusicStyle& style = styles[spec.style];

  Song song;
  song.spec = spec;
  song.beats_per_bar = style.beats_per_bar;
  song.sample_rate = settings.sample_rate;
  const double period = 60.0 / spec.bpm;
  for (int k = 0;; ++k) {
    const double t = spec.first_beat_s + k * period;
    if (t >= spec.seconds) break;
    if (k % style.beats_per_bar == 0) song.downbeats.push_back(k);
    song.beat_times.push_back(t);
  }

  AudioBuffer buffer;
  buffer.sample_rate = settings.sample_rate;
  buffer.samples.assign(static_cast<std::size_t>(std::ceil(spec.seconds * settings.sample_rate)),
                        0.0f);
  util::Random humanise(util::MixSeed(spec.seed, 1));
  NoiseSource noise(util::MixSeed(spec.seed, 2));
  auto vary = [&](double velocity) { return velocity * (0.92 + 0.16 * humanise.Uniform()); };

  const int steps = style.StepsPerBar();
  const double step_seconds = period / style.steps_per_beat;
  const int bars = static_cast<int>(song.downbeats.size());
  for (int bar = 0; bar < bars; ++bar) {
    const double bar_start = spec.first_beat_s + bar * style.beats_per_bar * period;
    const Chord& chord = style.progression[bar % 4];
    const Chord& next_chord = style.progression[(bar + 1) % 4];
    const bool fill_bar = bar % 8 == 7;  // a snare fill on the last beat of every 8 bars
    const bool b_section = (bar / 8) % 2 == 1;
    for (int step = 0; step < steps; ++step) {
      const double t = bar_start + StepOffsetBeats(style, step) * period;
      if (t >= spec.seconds) break;
      const DrumPattern& d = style.drums;
      if (double v = Velocity(d.kick, step); v > 0) AddKick(buffer, t, vary(v), style.kit, noise);
      double snare = Velocity(d.snare, step);
      if (fill_bar && step >= steps - style.steps_per_beat) {
        snare = std::max(snare, 0.45 + 0.5 * (step % style.steps_per_beat) / style.steps_per_beat);
      }
      if (snare > 0) {
        DrumKit kit = style.kit;
        if (kit.snare_gain <= 0.0) kit.snare_gain = 0.5;  // fills need a snare in any style
        AddSnare(buffer, t, vary(snare), kit, noise);
      }
      if (double v = Velocity(d.clap, step); v > 0) AddClap(buffer, t, vary(v), style.kit, noise);
      if (double v = Velocity(d.closed_hat, step); v > 0) {
        AddHat(buffer, t, vary(v) * (b_section ? 1.2 : 1.0), false, style.kit, noise);
      }
      if (double v = Velocity(d.open_hat, step); v > 0)
        AddHat(buffer, t, vary(v), true, style.kit, noise);
      if (double v = Velocity(d.ride, step); v > 0) AddRide(buffer, t, vary(v), style.kit, noise);

      const char b = style.bass_line[step];
      if (b != '.' && b != '-') {
        int note = PlaceInOctave(spec.tonic + chord.root, 33);  // A1 .. G#2
        if (b == 'A') {
          note = PlaceInOctave(spec.tonic + next_chord.root, 33) - 1;
        } else {
          note += ChordInterval(chord, b);
        }
        const double hold = HeldSteps(style.bass_line, step) * step_seconds * 0.85;
        AddNote(buffer, t, hold, MidiFrequency(note), vary(0.9), style.bass);
      }
      if (style.chord_rhythm[step] == 'x') {
        const double hold = HeldSteps(style.chord_rhythm, step) * step_seconds * 0.9;
        std::vector<int> notes;
        for (int pc : ChordPitchClasses(spec.tonic, chord)) notes.push_back(PlaceInOctave(pc, 60));
        if (b_section) notes.push_back(PlaceInOctave(spec.tonic + chord.root, 72));
        std::sort(notes.begin(), notes.end());
        const double velocity = vary(0.8);
        for (int note : notes)
          AddNote(buffer, t, hold, MidiFrequency(note), velocity, style.chords);
      }
    }
  }

  float peak = 0.0f;
  for (float s : buffer.samples) peak = std::max(peak, std::abs(s));
  const float scale = peak > 0.0f ? static_cast<float>(settings.peak) / peak : 0.0f;
  for (float& s : buffer.samples) s *= scale;
  song.samples = std::move(buffer.samples);
  return song;
}

}  // namespace choreo::synth
