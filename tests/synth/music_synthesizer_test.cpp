// The music synthesizer: a real beat grid (onsets at the stated beat times), determinism, and
// styles that differ in timbre (cepstrum, spectral centroid) and harmony (chroma).
#include "synth/music_synthesizer.h"

#include <fftw3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace choreo::synth {
namespace {

constexpr int kChromaFft = 16384;  // 2.7 Hz bins: several per semitone from 250 Hz up

// Magnitude spectrogram (frames x (fft/2+1)) with a Hann window, frames centred on hop * t.
struct Spectrogram {
  int fft = 2048;
  int hop = 256;
  int frames = 0;
  int bins = 0;
  double sample_rate = 44100;
  std::vector<float> magnitude;
  const float* Frame(int t) const { return magnitude.data() + std::size_t(t) * bins; }
};

Spectrogram Analyze(const Song& song, int fft = 2048, int hop = 256) {
  Spectrogram s;
  s.fft = fft, s.hop = hop, s.bins = fft / 2 + 1;
  s.sample_rate = song.sample_rate;
  s.frames = static_cast<int>(song.samples.size() / hop);
  s.magnitude.resize(std::size_t(s.frames) * s.bins);
  std::vector<float> in(fft);
  std::vector<fftwf_complex> out(s.bins);
  fftwf_plan plan = fftwf_plan_dft_r2c_1d(fft, in.data(), out.data(), FFTW_ESTIMATE);
  for (int t = 0; t < s.frames; ++t) {
    for (int n = 0; n < fft; ++n) {
      const long i = long(t) * hop - fft / 2 + n;
      const float x = i >= 0 && i < long(song.samples.size()) ? song.samples[i] : 0.0f;
      in[n] = x * static_cast<float>(0.5 - 0.5 * std::cos(2 * M_PI * n / fft));
    }
    fftwf_execute(plan);
    for (int k = 0; k < s.bins; ++k) {
      s.magnitude[std::size_t(t) * s.bins + k] = std::hypot(out[k][0], out[k][1]);
    }
  }
  fftwf_destroy_plan(plan);
  return s;
}

// Spectral flux of the log magnitude: how much new energy starts in each frame.
std::vector<double> OnsetStrength(const Spectrogram& s) {
  std::vector<double> env(s.frames, 0.0);
  for (int t = 1; t < s.frames; ++t) {
    double flux = 0.0;
    for (int k = 1; k < s.bins; ++k) {
      flux +=
          std::max(0.0, std::log1p(100.0 * s.Frame(t)[k]) - std::log1p(100.0 * s.Frame(t - 1)[k]));
    }
    env[t] = flux;
  }
  return env;
}

// Mean over the song of a 20-coefficient cepstrum of 40 log-spaced bands (an MFCC stand-in),
// and the spectral centroid in Hz.
struct Timbre {
  std::vector<double> cepstrum;
  double centroid = 0.0;
};

Timbre TimbreOf(const Spectrogram& s) {
  constexpr int kBands = 40;
  Timbre timbre;
  std::vector<double> mean_log(kBands, 0.0);
  double centroid_sum = 0.0, weight_sum = 0.0;
  const double hz_per_bin = s.sample_rate / s.fft;
  for (int t = 0; t < s.frames; ++t) {
    std::vector<double> band(kBands, 1e-9);
    for (int k = 1; k < s.bins; ++k) {
      const double hz = k * hz_per_bin;
      const double power = double(s.Frame(t)[k]) * s.Frame(t)[k];
      const int b = static_cast<int>(kBands * std::log(hz / 40.0) / std::log(16000.0 / 40.0));
      if (b >= 0 && b < kBands) band[b] += power;
      centroid_sum += hz * s.Frame(t)[k];
      weight_sum += s.Frame(t)[k];
    }
    for (int b = 0; b < kBands; ++b) mean_log[b] += std::log(band[b]) / s.frames;
  }
  for (int q = 1; q <= 20; ++q) {  // c0 (loudness) left out: songs are peak-normalised anyway
    double c = 0.0;
    for (int b = 0; b < kBands; ++b) c += mean_log[b] * std::cos(M_PI * q * (b + 0.5) / kBands);
    timbre.cepstrum.push_back(c);
  }
  timbre.centroid = centroid_sum / weight_sum;
  return timbre;
}

// Mean chroma (12 pitch classes, C = 0) of the bins between 250 Hz and 2 kHz: above the kick
// sweeps and the snare tones, so the drums' fixed pitches do not drown the harmony.
std::vector<double> ChromaOf(const Spectrogram& s) {
  std::vector<double> chroma(12, 0.0);
  const double hz_per_bin = s.sample_rate / s.fft;
  for (int t = 0; t < s.frames; ++t) {
    for (int k = 1; k < s.bins; ++k) {
      const double hz = k * hz_per_bin;
      if (hz < 250.0 || hz > 2000.0) continue;
      const double midi = 69.0 + 12.0 * std::log2(hz / 440.0);
      const int pc = ((static_cast<int>(std::lround(midi)) % 12) + 12) % 12;
      chroma[pc] += double(s.Frame(t)[k]) * s.Frame(t)[k];
    }
  }
  const double total = std::accumulate(chroma.begin(), chroma.end(), 0.0);
  for (double& c : chroma) c /= total;
  return chroma;
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / a.size();
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / b.size();
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - ma) * (b[i] - mb), aa += (a[i] - ma) * (a[i] - ma),
        bb += (b[i] - mb) * (b[i] - mb);
  }
  return ab / std::sqrt(aa * bb);
}

SongSpec Spec(int style, int digit, int tonic, double seconds, std::uint64_t seed) {
  SongSpec spec;
  spec.style = style;
  spec.bpm = MusicStyles()[style].TempoForDigit(digit);
  spec.tonic = tonic;
  spec.seconds = seconds;
  spec.first_beat_s = 0.35;
  spec.seed = seed;
  return spec;
}

TEST(SynthMusicSynthesizer, BeatGridMatchesTheTempoAndMeter) {
  const Song song = SynthesizeSong(Spec(9, 3, 2, 10.0, 5));  // a waltz at 110 BPM
  ASSERT_GE(song.beat_times.size(), 17u);
  EXPECT_DOUBLE_EQ(song.beat_times.front(), 0.35);
  for (std::size_t k = 1; k < song.beat_times.size(); ++k) {
    EXPECT_NEAR(song.beat_times[k] - song.beat_times[k - 1], 60.0 / 110.0, 1e-9);
  }
  EXPECT_LT(song.beat_times.back(), 10.0);
  EXPECT_EQ(song.beats_per_bar, 3);
  for (std::size_t i = 0; i < song.downbeats.size(); ++i) EXPECT_EQ(song.downbeats[i], int(3 * i));
  EXPECT_EQ(song.samples.size(), 441000u);
}

TEST(SynthMusicSynthesizer, OnsetsSitOnTheStatedBeats) {
  for (int style = 0; style < int(MusicStyles().size()); ++style) {
    SCOPED_TRACE(std::string(MusicStyles()[style].genre));
    const Song song = SynthesizeSong(Spec(style, style % 6, style, 6.0, 11 + style));
    const Spectrogram s = Analyze(song);
    const std::vector<double> env = OnsetStrength(s);
    const double frames_per_second = s.sample_rate / s.hop;
    const double period = song.beat_times[1] - song.beat_times[0];
    // Silence before the first beat: no onset there.
    const int first = static_cast<int>(song.beat_times[0] * frames_per_second);
    const double peak = *std::max_element(env.begin(), env.end());
    for (int t = 0; t + 3 < first; ++t) EXPECT_LT(env[t], 1e-3 * peak) << "frame " << t;
    // Every beat starts a strong onset within 12 ms, and beats are stronger than the
    // off-beats half a period later.
    auto strongest_near = [&](double time) {
      const int centre = static_cast<int>(std::lround(time * frames_per_second));
      double best = 0.0;
      for (int t = centre - 2; t <= centre + 2; ++t) {
        if (t >= 0 && t < int(env.size())) best = std::max(best, env[t]);
      }
      return best;
    };
    std::vector<double> sorted = env;
    std::sort(sorted.begin(), sorted.end());
    const double p90 = sorted[sorted.size() * 9 / 10];
    double on = 0.0, off = 0.0;
    int beats = 0;
    for (double b : song.beat_times) {
      if (b + 0.5 * period >= 6.0 - 0.05) break;
      const double strength = strongest_near(b);
      EXPECT_GT(strength, p90) << "beat at " << b << " s has no onset";
      on += strength;
      off += strongest_near(b + 0.5 * period);
      ++beats;
    }
    EXPECT_GT(on / beats, 1.15 * off / beats)
        << "on-beat " << on / beats << ", off-beat " << off / beats;
  }
}

TEST(SynthMusicSynthesizer, DeterministicForASeed) {
  const Song a = SynthesizeSong(Spec(5, 2, 7, 4.0, 99));
  const Song b = SynthesizeSong(Spec(5, 2, 7, 4.0, 99));
  const Song c = SynthesizeSong(Spec(5, 2, 7, 4.0, 100));
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.beat_times, b.beat_times);
  EXPECT_NE(a.samples, c.samples);
  float peak = 0.0f;
  for (float x : a.samples) {
    ASSERT_TRUE(std::isfinite(x));
    peak = std::max(peak, std::abs(x));
  }
  EXPECT_NEAR(peak, 0.89f, 1e-6);
}

TEST(SynthMusicSynthesizer, StylesDifferInTimbre) {
  // Two songs per style, at different tempos, keys and seeds: each song's nearest neighbour by
  // cepstrum is the other song of its style.
  const int styles = static_cast<int>(MusicStyles().size());
  std::vector<Timbre> first, second;
  for (int style = 0; style < styles; ++style) {
    first.push_back(TimbreOf(
        Analyze(SynthesizeSong(Spec(style, 1, (3 * style) % 12, 6.0, 1 + style)), 2048, 1024)));
    second.push_back(TimbreOf(Analyze(
        SynthesizeSong(Spec(style, 4, (3 * style + 5) % 12, 6.0, 50 + style)), 2048, 1024)));
  }
  auto distance = [](const Timbre& a, const Timbre& b) {
    double d = 0.0;
    for (std::size_t i = 0; i < a.cepstrum.size(); ++i)
      d += std::pow(a.cepstrum[i] - b.cepstrum[i], 2);
    return d;
  };
  int correct = 0;
  for (int i = 0; i < styles; ++i) {
    int best = -1;
    for (int j = 0; j < styles; ++j) {
      if (best < 0 || distance(first[i], second[j]) < distance(first[i], second[best])) best = j;
    }
    correct += best == i;
    EXPECT_EQ(best, i) << MusicStyles()[i].genre << " is closest to " << MusicStyles()[best].genre;
  }
  EXPECT_GE(correct, 9);
  double lo = 1e9, hi = 0.0;
  for (const Timbre& t : first) lo = std::min(lo, t.centroid), hi = std::max(hi, t.centroid);
  EXPECT_GT(hi / lo, 1.5) << "spectral centroids " << lo << " .. " << hi << " Hz";
}

TEST(SynthMusicSynthesizer, ChromaFollowsTheKeyAndTheChords) {
  for (int style = 0; style < int(MusicStyles().size()); ++style) {
    const MusicStyle& ms = MusicStyles()[style];
    SCOPED_TRACE(std::string(ms.genre));
    const int tonic = (5 * style + 2) % 12;
    const std::vector<double> chroma =
        ChromaOf(Analyze(SynthesizeSong(Spec(style, 2, tonic, 6.0, 3)), kChromaFft, 4096));
    // The chord tones of the progression, and the same profile a tritone away.
    std::vector<double> profile(12, 0.0), shifted(12, 0.0);
    for (const Chord& chord : ms.progression) {
      for (int pc : ChordPitchClasses(tonic, chord))
        profile[pc] += 1.0, shifted[(pc + 6) % 12] += 1.0;
    }
    const double r = Correlation(chroma, profile);
    EXPECT_GT(r, 0.5);
    EXPECT_GT(r, Correlation(chroma, shifted) + 0.3);
  }
}

TEST(SynthMusicSynthesizer, StylesInTheSameKeyDifferInHarmony) {
  // Same tonic for all: major against minor, sevenths, power chords give different chroma.
  const int styles = static_cast<int>(MusicStyles().size());
  std::vector<std::vector<double>> chroma;
  for (int style = 0; style < styles; ++style) {
    chroma.push_back(
        ChromaOf(Analyze(SynthesizeSong(Spec(style, 2, 0, 6.0, 8)), kChromaFft, 4096)));
  }
  int similar = 0;
  for (int i = 0; i < styles; ++i) {
    for (int j = i + 1; j < styles; ++j) similar += Correlation(chroma[i], chroma[j]) > 0.95;
  }
  EXPECT_EQ(similar, 0) << "pairs of styles with (nearly) the same chroma";
}

TEST(SynthMusicSynthesizer, RejectsWhatItCannotRender) {
  SongSpec spec;
  spec.style = 42;
  EXPECT_THROW(SynthesizeSong(spec), Error);
  spec.style = 0;
  spec.bpm = 20;
  EXPECT_THROW(SynthesizeSong(spec), Error);
  spec.bpm = 120;
  spec.first_beat_s = 30.0;
  EXPECT_THROW(SynthesizeSong(spec), Error);
}

}  // namespace
}  // namespace choreo::synth
