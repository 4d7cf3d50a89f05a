// The instruments of the music synthesizer: drum hits and pitched notes, each rendered sample by
// sample and added into a mono buffer. Every onset starts on the sample nearest its time, so the
// beat times the synthesizer reports are where the sound begins.
#pragma once

#include <vector>

#include "core/synth/music_style.h"
#include "core/synth/random.h"

namespace choreo::synth {

struct AudioBuffer {
  double sample_rate = 44100.0;
  std::vector<float> samples;  // mono
};

// Drum hits at `start_s` seconds with `velocity` in 0..1. `noise` is the song's noise stream.
void AddKick(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit, Random& noise);
void AddSnare(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit, Random& noise);
void AddClap(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit, Random& noise);
void AddHat(AudioBuffer& out, double start_s, double velocity, bool open, const DrumKit& kit,
            Random& noise);
void AddRide(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit, Random& noise);

// A note of `frequency_hz`, held for `hold_s` seconds, then released.
void AddNote(AudioBuffer& out, double start_s, double hold_s, double frequency_hz, double velocity,
             const Timbre& timbre);

// Equal-tempered frequency of a MIDI note number (69 = A4 = 440 Hz).
double MidiFrequency(int midi_note);

}  // namespace choreo::synth
