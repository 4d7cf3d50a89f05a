#include "tests/support/synthetic_media.h"

#include <sndfile.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/motion/rotation.h"
#include "storage/smpl_pickle.h"

namespace choreo::testing {

motion::Motion SyntheticDance(int frames, double fps, double beat_seconds) {
  using namespace motion;
  constexpr double kTwoPi = 6.283185307179586;
  Motion m;
  m.fps = fps;
  m.Resize(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    const double beat = kTwoPi * t / beat_seconds;
    const double turn = 0.35 * t;  // radians per second around a 1 m circle
    m.root_positions[f] =
        Eigen::Vector3d(std::cos(turn), 0.92 + 0.04 * std::cos(beat), std::sin(turn));
    auto set = [&](int joint, double x, double y, double z) {
      m.Rotation(f, joint) = QuaternionFromAxisAngle(Eigen::Vector3d(x, y, z));
    };
    set(kRoot, 0, -turn, 0);
    set(kLeftHip, 0.45 * std::sin(beat / 2), 0, 0.1);
    set(kRightHip, -0.45 * std::sin(beat / 2), 0, -0.1);
    set(kLeftKnee, 0.3 + 0.3 * std::sin(beat / 2 + 1.0), 0, 0);
    set(kRightKnee, 0.3 - 0.3 * std::sin(beat / 2 + 1.0), 0, 0);
    set(kSpine, 0, 0.3 * std::sin(beat / 4), 0);
    set(kLeftShoulder, 0, 0.3 * std::sin(beat / 2), -0.9 + 0.7 * std::sin(beat / 4));
    set(kRightShoulder, 0, -0.3 * std::sin(beat / 2), 0.9 - 0.7 * std::cos(beat / 4));
    set(kLeftElbow, 0, -0.9 - 0.6 * std::sin(beat / 2), 0);
    set(kRightElbow, 0, 0.9 + 0.6 * std::cos(beat / 2), 0);
    set(kNeck, 0.15 * std::sin(beat), 0, 0);
  }
  return m;
}

void WriteSyntheticDance(const std::string& path, int frames) {
  storage::WriteSmplPickle(path, storage::SmplFromMotion(SyntheticDance(frames), 1.0));
}

void WriteSyntheticSong(const std::string& path, double seconds, double beat_seconds,
                        double first_beat, int sample_rate) {
  constexpr double kTwoPi = 6.283185307179586;
  const std::size_t frames = static_cast<std::size_t>(seconds * sample_rate);
  std::vector<float> samples(frames * 2);
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = double(i) / sample_rate;
    double x = 0.05 * (std::sin(kTwoPi * 220.0 * t) + std::sin(kTwoPi * 261.63 * t) +
                       std::sin(kTwoPi * 329.63 * t));
    const double since = t - first_beat;
    if (since >= 0) {
      const double in_beat = std::fmod(since, beat_seconds);
      if (in_beat < 0.01) x += 0.6 * std::sin(kTwoPi * 1000.0 * in_beat);
    }
    samples[2 * i] = samples[2 * i + 1] = static_cast<float>(x);
  }
  SF_INFO info{};
  info.samplerate = sample_rate;
  info.channels = 2;
  const std::string ext = path.substr(path.find_last_of('.') + 1);
  if (ext == "flac")
    info.format = SF_FORMAT_FLAC | SF_FORMAT_PCM_16;
  else if (ext == "ogg")
    info.format = SF_FORMAT_OGG | SF_FORMAT_VORBIS;
  else
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
  if (!file) throw std::runtime_error("cannot write " + path + ": " + sf_strerror(nullptr));
  sf_writef_float(file, samples.data(), sf_count_t(frames));
  sf_close(file);
}

}  // namespace choreo::testing
