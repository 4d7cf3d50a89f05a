#include "core/synth/instruments.h"

#include <array>
#include <cmath>

namespace choreo::synth {
namespace {

constexpr int kTableSize = 4096;

// sin(2 pi x) for x in [0, 1), by table lookup with linear interpolation (fast, and the same on
// every machine because the table is built once from std::sin).
const std::array<float, kTableSize + 1>& SineTable() {
  static const std::array<float, kTableSize + 1> table = [] {
    std::array<float, kTableSize + 1> t{};
    for (int i = 0; i <= kTableSize; ++i)
      t[i] = static_cast<float>(std::sin(2.0 * M_PI * i / kTableSize));
    return t;
  }();
  return table;
}

inline double Sine(double phase) {
  const auto& table = SineTable();
  const double x = phase * kTableSize;
  const int i = static_cast<int>(x);
  const double f = x - i;
  return table[i] + f * (table[i + 1] - table[i]);
}

inline double Wrap(double phase) {
  return phase - std::floor(phase);
}

// PolyBLEP correction of a naive discontinuity at phase 0 (band-limits saw and square waves).
inline double PolyBlep(double t, double dt) {
  if (t < dt) {
    t /= dt;
    return t + t - t * t - 1.0;
  }
  if (t > 1.0 - dt) {
    t = (t - 1.0) / dt;
    return t * t + t + t + 1.0;
  }
  return 0.0;
}

// One-pole low-pass coefficient for `cutoff_hz` (a cheap, stable approximation of 1 - e^-w).
inline double LowPassCoefficient(double cutoff_hz, double sample_rate) {
  const double w = 2.0 * M_PI * std::min(cutoff_hz, 0.45 * sample_rate) / sample_rate;
  return w / (1.0 + w);
}

// Range of samples [first, last) a sound starting at `start_s` and lasting `length_s` covers.
struct Span {
  std::size_t first = 0, last = 0;
};
Span SpanOf(const AudioBuffer& out, double start_s, double length_s) {
  Span s;
  const double first = std::max(0.0, std::round(start_s * out.sample_rate));
  s.first = std::min(out.samples.size(), static_cast<std::size_t>(first));
  const double last = first + std::ceil(length_s * out.sample_rate);
  s.last = std::min(out.samples.size(), static_cast<std::size_t>(last));
  return s;
}

// High-passed noise: white noise minus its low-passed self, filtered twice.
class HighPassNoise {
 public:
  HighPassNoise(double cutoff_hz, double sample_rate)
      : a_(LowPassCoefficient(cutoff_hz, sample_rate)) {}
  double Next(Random& noise) {
    const double x = 2.0 * noise.Uniform() - 1.0;
    low1_ += a_ * (x - low1_);
    const double h1 = x - low1_;
    low2_ += a_ * (h1 - low2_);
    return h1 - low2_;
  }

 private:
  double a_, low1_ = 0.0, low2_ = 0.0;
};

}  // namespace

double MidiFrequency(int midi_note) {
  return 440.0 * std::pow(2.0, (midi_note - 69) / 12.0);
}

void AddKick(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit, Random& noise) {
  const Span span = SpanOf(out, start_s, 6.0 * kit.kick_decay_s);
  const double sr = out.sample_rate;
  const double amp_step = std::exp(-1.0 / (kit.kick_decay_s * sr));
  const double sweep_step = std::exp(-1.0 / (0.035 * sr));
  const double click_step = std::exp(-1.0 / (0.002 * sr));
  double amp = kit.kick_gain * velocity, sweep = 1.0, click = 0.25 * kit.kick_gain * velocity;
  double phase = 0.0;
  for (std::size_t i = span.first; i < span.last; ++i) {
    const double f = kit.kick_end_hz + (kit.kick_start_hz - kit.kick_end_hz) * sweep;
    const double v = amp * Sine(phase) + click * (2.0 * noise.Uniform() - 1.0);
    out.samples[i] += static_cast<float>(v);
    phase = Wrap(phase + f / sr);
    amp *= amp_step, sweep *= sweep_step, click *= click_step;
  }
}

void AddSnare(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit,
              Random& noise) {
  if (kit.snare_gain <= 0.0) return;
  const Span span = SpanOf(out, start_s, 6.0 * kit.snare_decay_s);
  const double sr = out.sample_rate;
  const double tone_step = std::exp(-1.0 / (0.5 * kit.snare_decay_s * sr));
  const double noise_step = std::exp(-1.0 / (kit.snare_decay_s * sr));
  HighPassNoise hiss(1200.0, sr);
  const double gain = kit.snare_gain * velocity;
  double tone = gain * (1.0 - 0.6 * kit.snare_noise), rattle = gain * kit.snare_noise;
  double phase = 0.0;
  for (std::size_t i = span.first; i < span.last; ++i) {
    out.samples[i] += static_cast<float>(tone * Sine(phase) + 1.6 * rattle * hiss.Next(noise));
    phase = Wrap(phase + kit.snare_tone_hz / sr);
    tone *= tone_step, rattle *= noise_step;
  }
}

void AddClap(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit, Random& noise) {
  if (kit.clap_gain <= 0.0) return;
  const Span span = SpanOf(out, start_s, 0.6);
  const double sr = out.sample_rate;
  HighPassNoise hiss(900.0, sr);
  const double lp = LowPassCoefficient(3500.0, sr);
  double low = 0.0;
  for (std::size_t i = span.first; i < span.last; ++i) {
    const double t = (i - span.first) / sr;
    // Three quick bursts 10 ms apart, then a decaying tail: several hands, not one.
    double env = 0.0;
    for (int burst = 0; burst < 3; ++burst) {
      const double tb = t - 0.010 * burst;
      if (tb >= 0.0) env += std::exp(-tb / 0.004);
    }
    if (t >= 0.02) env += 0.8 * std::exp(-(t - 0.02) / 0.11);
    low += lp * (hiss.Next(noise) - low);
    out.samples[i] += static_cast<float>(2.5 * kit.clap_gain * velocity * env * low);
  }
}

void AddHat(AudioBuffer& out, double start_s, double velocity, bool open, const DrumKit& kit,
            Random& noise) {
  const double decay = open ? kit.open_hat_decay_s : kit.hat_decay_s;
  const Span span = SpanOf(out, start_s, 6.0 * decay);
  const double sr = out.sample_rate;
  const double step = std::exp(-1.0 / (decay * sr));
  HighPassNoise hiss(kit.hat_cutoff_hz, sr);
  double amp = kit.hat_gain * velocity;
  for (std::size_t i = span.first; i < span.last; ++i) {
    out.samples[i] += static_cast<float>(amp * hiss.Next(noise));
    amp *= step;
  }
}

void AddRide(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit, Random& noise) {
  if (kit.ride_gain <= 0.0) return;
  const Span span = SpanOf(out, start_s, 1.2);
  const double sr = out.sample_rate;
  static constexpr double kPartials[4] = {3135.0, 4423.0, 5277.0, 6570.0};
  const double ping_step = std::exp(-1.0 / (0.35 * sr));
  const double wash_step = std::exp(-1.0 / (0.2 * sr));
  HighPassNoise hiss(5000.0, sr);
  double ping = kit.ride_gain * velocity, wash = 0.6 * kit.ride_gain * velocity;
  double phases[4] = {0, 0, 0, 0};
  for (std::size_t i = span.first; i < span.last; ++i) {
    double metal = 0.0;
    for (int k = 0; k < 4; ++k) {
      metal += Sine(phases[k]);
      phases[k] = Wrap(phases[k] + kPartials[k] / sr);
    }
    out.samples[i] += static_cast<float>(0.25 * ping * metal + wash * hiss.Next(noise));
    ping *= ping_step, wash *= wash_step;
  }
}

void AddNote(AudioBuffer& out, double start_s, double hold_s, double frequency_hz, double velocity,
             const Timbre& timbre) {
  const double sr = out.sample_rate;
  const Span span = SpanOf(out, start_s, hold_s + 5.0 * timbre.release_s);
  const std::size_t hold_end =
      std::min(span.last, span.first + static_cast<std::size_t>(hold_s * sr));
  const double dt = frequency_hz / sr;
  const double detune = std::pow(2.0, timbre.detune_cents / 1200.0);
  const double attack_samples = std::max(1.0, timbre.attack_s * sr);
  const double decay_step = std::exp(-1.0 / (timbre.decay_s * sr));
  const double release_step = std::exp(-1.0 / (timbre.release_s * sr));
  const double env_step = std::exp(-1.0 / (0.5 * timbre.decay_s * sr));
  const double drive_norm = timbre.drive > 0.0 ? 1.0 / std::tanh(timbre.drive) : 1.0;
  double phase = 0.0, phase2 = 0.25;
  double level = 1.0;       // decays towards sustain while held, towards 0 after
  double release = 1.0;     // multiplies everything after the hold
  double filter_env = 1.0;  // decaying part of the cutoff
  double low1 = 0.0, low2 = 0.0;
  for (std::size_t i = span.first; i < span.last; ++i) {
    const double n = static_cast<double>(i - span.first);
    const double attack = std::min(1.0, n / attack_samples);
    double v = 0.0;
    switch (timbre.wave) {
      case Wave::kSine: v = Sine(phase); break;
      case Wave::kTriangle: v = 4.0 * std::abs(phase - 0.5) - 1.0; break;
      case Wave::kSquare:
        v = (phase < 0.5 ? 1.0 : -1.0) + PolyBlep(phase, dt) - PolyBlep(Wrap(phase + 0.5), dt);
        break;
      case Wave::kSaw:
      case Wave::kPluck:
      case Wave::kBrass:
      case Wave::kPad:
        v = 2.0 * phase - 1.0 - PolyBlep(phase, dt);
        if (timbre.detune_cents > 0.0)
          v = 0.5 * (v + 2.0 * phase2 - 1.0 - PolyBlep(phase2, dt * detune));
        break;
      case Wave::kOrgan: {
        static constexpr double kWeights[5] = {1.0, 0.7, 0.45, 0.3, 0.15};
        static constexpr int kHarmonics[5] = {1, 2, 3, 4, 6};
        for (int k = 0; k < 5; ++k) {
          if (frequency_hz * kHarmonics[k] < 0.45 * sr)
            v += kWeights[k] * Sine(Wrap(phase * kHarmonics[k]));
        }
        v *= 0.4;
        break;
      }
      case Wave::kElectricPiano:
        v = Sine(phase) + 0.15 * Sine(Wrap(2.0 * phase)) +
            0.4 * filter_env * filter_env * Sine(Wrap(7.0 * phase));
        break;
      case Wave::kPiano: {
        double decay_k = filter_env;
        for (int k = 1; k <= 6; ++k) {
          if (frequency_hz * k < 0.45 * sr) v += decay_k * Sine(Wrap(phase * k)) / k;
          decay_k *= filter_env;
        }
        v = 0.6 * v + 0.4 * Sine(phase);
        break;
      }
    }
    // Filter: the cutoff falls from cutoff + filter_env_hz to cutoff.
    const double cutoff = timbre.cutoff_hz + timbre.filter_env_hz * filter_env;
    const double a = LowPassCoefficient(cutoff, sr);
    low1 += a * (v - low1);
    low2 += a * (low1 - low2);
    double y = low2;
    if (timbre.drive > 0.0) y = std::tanh(timbre.drive * y) * drive_norm;
    const double amplitude = timbre.sustain + (1.0 - timbre.sustain) * level;
    out.samples[i] += static_cast<float>(timbre.gain * velocity * attack * amplitude * release * y);
    phase = Wrap(phase + dt);
    phase2 = Wrap(phase2 + dt * detune);
    level *= decay_step;
    filter_env *= env_step;
    if (i >= hold_end) release *= release_step;
  }
}

}  // namespace choreo::synth
