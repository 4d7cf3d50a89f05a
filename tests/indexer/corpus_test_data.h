// Small corpora the indexer tests build themselves: click-track music (libsndfile WAV) and
// smooth SMPL dances (AIST++ pickles written with WriteSmplPickle).
#pragma once

#include <sndfile.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "storage/file_util.h"
#include "storage/smpl_pickle.h"

namespace choreo::indexer::testdata {

// A mono 16-bit WAV: a decaying `pitch_hz` click at every beat of `bpm` (from 0.25 s) over a
// quiet chord, so the beat tracker finds beats and the features differ between songs.
inline void WriteClickWav(const std::string& path, double seconds, double bpm, double pitch_hz,
                          int sample_rate = 22050, double gain = 1.0) {
  const std::size_t n = static_cast<std::size_t>(seconds * sample_rate);
  std::vector<float> samples(n, 0.0f);
  const double period = 60.0 / bpm;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / sample_rate;
    double v = 0.05 * std::sin(2 * M_PI * pitch_hz * 0.5 * t) +
               0.04 * std::sin(2 * M_PI * pitch_hz * 0.75 * t);
    if (t >= 0.25) {
      const double since = std::fmod(t - 0.25, period);
      v += 0.8 * std::exp(-since * 40.0) * std::sin(2 * M_PI * pitch_hz * since);
    }
    samples[i] = float(gain * v);
  }
  storage::EnsureParentFolder(path);
  SF_INFO info{};
  info.samplerate = sample_rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
  Require(file != nullptr, ErrorKind::kIo, path + ": cannot write test WAV");
  sf_write_float(file, samples.data(), sf_count_t(n));
  sf_close(file);
}

// A smooth dance of `frames` frames at 60 fps: every joint swings with its own phase.
inline void WriteDancePickle(const std::string& path, int frames, int seed) {
  storage::SmplPickle p;
  p.frames = frames;
  p.scaling = 1.0;
  p.loss = 0.0;
  p.poses.resize(std::size_t(frames) * 72);
  p.trans.resize(std::size_t(frames) * 3);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 60.0;
    for (int j = 0; j < 72; ++j) {
      p.poses[std::size_t(f) * 72 + j] =
          0.3 * std::sin(2 * M_PI * (0.5 + 0.1 * (seed % 5)) * t + j * 0.7 + seed);
    }
    p.trans[std::size_t(f) * 3 + 0] = 0.2 * std::sin(t + seed);
    p.trans[std::size_t(f) * 3 + 1] = 0.9 + 0.02 * std::sin(4 * t);
    p.trans[std::size_t(f) * 3 + 2] = 0.1 * t;
  }
  storage::EnsureParentFolder(path);
  storage::WriteSmplPickle(path, p);
}

struct AistCorpusSpec {
  int songs = 3;
  int dances_per_song = 2;
  double seconds = 4.0;
};

// The music id of song s: mBR0, mPO1, mLO2, mHO3, mJS4, ...
inline std::string SongId(int s) {
  static const char* genres[] = {"BR", "PO", "LO", "HO", "JS", "KR", "WA", "MH", "LH", "JB"};
  return std::string("m") + genres[s % 10] + std::to_string(s % 10);
}

inline std::string DanceName(int s, int d) {
  const std::string id = SongId(s);
  char name[64];
  std::snprintf(name, sizeof name, "g%s_sBM_cAll_d%02d_%s_ch%02d", id.substr(1, 2).c_str(), d + 1,
                id.c_str(), d + 1);
  return name;
}

// CORPUS/motions/<dance>.pkl and CORPUS/music/<id>.wav, the AIST++ layout.
inline void WriteAistCorpus(const std::string& corpus, const AistCorpusSpec& spec = {}) {
  for (int s = 0; s < spec.songs; ++s) {
    WriteClickWav(corpus + "/music/" + SongId(s) + ".wav", spec.seconds, 100.0 + 20.0 * s,
                  440.0 * (1 + s));
    for (int d = 0; d < spec.dances_per_song; ++d) {
      WriteDancePickle(corpus + "/motions/" + DanceName(s, d) + ".pkl", int(spec.seconds * 60),
                       s * 10 + d);
    }
  }
}

}  // namespace choreo::indexer::testdata
