#include "synth/instruments.h"

#include <array>
#include <cmath>
#include <vector>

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
  double Next(NoiseSource& noise) {
    const double x = noise.Next();
    low1_ += a_ * (x - low1_);
    const double h1 = x - low1_;
    low2_ += a_ * (h1 - low2_);
    return h1 - low2_;
  }

 private:
  double a_, low1_ = 0.0, low2_ = 0.0;
};

// A partial of an additive timbre: `multiple` of the fundamental, weighted by `weight` times
// the decaying envelope to the power `decay_power` (so higher partials die sooner).
struct Partial {
  int multiple;
  double weight;
  int decay_power;
};
constexpr int kMaxPartials = 8;
constexpr int kMaxDecayPower = 6;

const std::vector<Partial>& PartialsOf(Wave wave) {
  static const std::vector<Partial> none;
  static const std::vector<Partial> organ = {
      {1, 0.4, 0}, {2, 0.28, 0}, {3, 0.18, 0}, {4, 0.12, 0}, {6, 0.06, 0}};
  static const std::vector<Partial> electric_piano = {{1, 1.0, 0}, {2, 0.15, 0}, {7, 0.4, 2}};
  static const std::vector<Partial> piano = {{1, 0.4, 0},  {1, 0.6, 1},  {2, 0.3, 2}, {3, 0.2, 3},
                                             {4, 0.15, 4}, {5, 0.12, 5}, {6, 0.1, 6}};
  switch (wave) {
    case Wave::kOrgan: return organ;
    case Wave::kElectricPiano: return electric_piano;
    case Wave::kPiano: return piano;
    default: return none;
  }
}

}  // namespace

double MidiFrequency(int midi_note) {
  return 440.0 * std::pow(2.0, (midi_note - 69) / 12.0);
}

void AddKick(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit,
             NoiseSource& noise) {
  const Span span = SpanOf(out, start_s, 6.0 * kit.kick_decay_s);
  const double sr = out.sample_rate;
  const double amp_step = std::exp(-1.0 / (kit.kick_decay_s * sr));
  const double sweep_step = std::exp(-1.0 / (0.035 * sr));
  const double click_step = std::exp(-1.0 / (0.002 * sr));
  double amp = kit.kick_gain * velocity, sweep = 1.0, click = 0.25 * kit.kick_gain * velocity;
  const std::size_t kClickSamples = static_cast<std::size_t>(0.02 * sr);  // 10 time constants
  // The beater: high-passed noise that marks the onset across the spectrum, as the low body
  // alone barely shows in a mel onset envelope beside a snare's.
  constexpr double kBeaterDecay = 0.008;
  const double beater_step = std::exp(-1.0 / (kBeaterDecay * sr));
  const std::size_t beater_samples = static_cast<std::size_t>(8 * kBeaterDecay * sr);
  HighPassNoise beater_noise(1000.0, sr);
  double beater = kit.kick_click * velocity;
  double phase = 0.0;
  for (std::size_t i = span.first; i < span.last; ++i) {
    const double f = kit.kick_end_hz + (kit.kick_start_hz - kit.kick_end_hz) * sweep;
    double v = amp * Sine(phase) + (i - span.first < kClickSamples ? click * noise.Next() : 0.0);
    if (beater > 0.0 && i - span.first < beater_samples) v += beater * beater_noise.Next(noise);
    out.samples[i] += static_cast<float>(v);
    phase = Wrap(phase + f / sr);
    amp *= amp_step, sweep *= sweep_step, click *= click_step, beater *= beater_step;
  }
}

void AddSnare(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit,
              NoiseSource& noise) {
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

void AddClap(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit,
             NoiseSource& noise) {
  if (kit.clap_gain <= 0.0) return;
  const Span span = SpanOf(out, start_s, 0.6);
  const double sr = out.sample_rate;
  HighPassNoise hiss(900.0, sr);
  const double lp = LowPassCoefficient(3500.0, sr);
  const double burst_step = std::exp(-1.0 / (0.004 * sr));
  const double tail_step = std::exp(-1.0 / (0.11 * sr));
  const std::size_t burst_gap = static_cast<std::size_t>(0.010 * sr);
  // Three quick bursts 10 ms apart, then a decaying tail: several hands, not one.
  double bursts = 0.0, tail = 0.8, low = 0.0;
  for (std::size_t i = span.first; i < span.last; ++i) {
    const std::size_t n = i - span.first;
    if (n % burst_gap == 0 && n / burst_gap < 3) bursts += 1.0;
    low += lp * (hiss.Next(noise) - low);
    const double env = bursts + (n >= 2 * burst_gap ? tail : 0.0);
    out.samples[i] += static_cast<float>(2.5 * kit.clap_gain * velocity * env * low);
    bursts *= burst_step;
    if (n >= 2 * burst_gap) tail *= tail_step;
  }
}

void AddHat(AudioBuffer& out, double start_s, double velocity, bool open, const DrumKit& kit,
            NoiseSource& noise) {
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

void AddRide(AudioBuffer& out, double start_s, double velocity, const DrumKit& kit,
             NoiseSource& noise) {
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
  double low1 = 0.0, low2 = 0.0, a = 0.0;
  // Additive timbres: their partials below Nyquist, each with its own phase.
  const std::vector<Partial>& all_partials = PartialsOf(timbre.wave);
  Partial partials[kMaxPartials];
  double partial_phase[kMaxPartials], partial_step[kMaxPartials];
  int partial_count = 0;
  for (const Partial& p : all_partials) {
    if (frequency_hz * p.multiple >= 0.45 * sr || partial_count == kMaxPartials) continue;
    partials[partial_count] = p;
    partial_phase[partial_count] = 0.0;
    partial_step[partial_count++] = p.multiple * dt;
  }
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
      case Wave::kOrgan:
      case Wave::kElectricPiano:
      case Wave::kPiano: {
        double env_power[kMaxDecayPower + 1];
        env_power[0] = 1.0;
        for (int p = 1; p <= kMaxDecayPower; ++p) env_power[p] = env_power[p - 1] * filter_env;
        for (int k = 0; k < partial_count; ++k) {
          v += partials[k].weight * env_power[partials[k].decay_power] * Sine(partial_phase[k]);
          partial_phase[k] += partial_step[k];
          if (partial_phase[k] >= 1.0) partial_phase[k] -= 1.0;
        }
        break;
      }
    }
    // Filter: the cutoff falls from cutoff + filter_env_hz to cutoff (updated every 16 samples).
    if (n == 0 || (i & 15) == 0)
      a = LowPassCoefficient(timbre.cutoff_hz + timbre.filter_env_hz * filter_env, sr);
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
