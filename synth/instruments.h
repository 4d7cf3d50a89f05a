// The instruments of the music synthesizer: drum hits and pitched notes, each rendered sample by
// sample and added into a mono buffer. Every onset starts on the sample nearest its time, so the
// beat times the synthesizer reports are where the sound begins.
#pragma once

#include <cstdint>
#include <vector>

#include "synth/music_style.h"

namespace choreo::synth {

// White noise for the drums: xorshift64*, fast enough to draw a value per sample, seeded from
// the song's util::Random so the noise is part of the seeded, reproducible song.
class NoiseSource {
 public:
  explicit NoiseSource(std::uint64_t seed) : state_(seed | 1) {}
  // Uniform in [-1, 1).
  double Next() {
    state_ ^= state_ >> 12, state_ ^= state_ << 25, state_ ^= state_ >> 27;
    return static_cast<double>((state_ * 0x2545F4914F6CDD1Dull) >> 11) * 0x1.0p-52 - 1.0;
  }

 private:
  std::uint64_t state_;
};

struct AudioBuffer {
  double sample_rate = 44100.0;
  std::vector<float> samples;  // mono
};

// Drum hits at `start_s` seconds with `velocity` in 0..1, drawing from the song's noise.
void AddKick(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit,
             NoiseSource& noise);
void AddSnare(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit,
              NoiseSource& noise);
void AddClap(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit,
             NoiseSource& noise);
void AddHat(AudioBuffer& out, double start_s, double velocity, bool open, const DrumKit& kit,
            NoiseSource& noise);
void AddRide(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit,
             NoiseSource& noise);

// A note of `frequency_hz`, held for `hold_s` seconds, then released.
void AddNote(AudioBuffer& out, double start_s, double hold_s, double frequency_hz, double velocity,
             const Timbre& timbre);

// Equal-tempered frequency of a MIDI note number (69 = A4 = 440 Hz).
double MidiFrequency(int midi_note);

}  // namespace choreo::synth
