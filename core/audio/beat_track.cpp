#include "core/audio/beat_track.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace choreo::audio {
namespace {

// numpy's pairwise float32 summation (contiguous input), so the envelope's standard deviation
// rounds exactly as numpy's.
float PairwiseSum(const float* a, std::size_t n) {
  if (n < 8) {
    float s = 0.0f;
    for (std::size_t i = 0; i < n; ++i) s += a[i];
    return s;
  }
  if (n <= 128) {
    float r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    std::size_t i = 8;
    for (; i < n - (n % 8); i += 8) {
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    }
    float s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) s += a[i];
    return s;
  }
  std::size_t half = n / 2;
  half -= half % 8;
  return PairwiseSum(a, half) + PairwiseSum(a + half, n - half);
}

// numpy float32 std(ddof=1).
float StdDdof1(const float* x, std::size_t n) {
  if (n < 2) return std::numeric_limits<float>::quiet_NaN();
  const float mean = PairwiseSum(x, n) / static_cast<float>(n);
  std::vector<float> sq(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float d = x[i] - mean;
    sq[i] = d * d;
  }
  return std::sqrt(PairwiseSum(sq.data(), n) / static_cast<float>(n - 1));
}

double RoundHalfEven(double x) {
  return std::nearbyint(x);
}

// 1. The envelope over its float32 standard deviation (ddof 1) plus tiny.
std::vector<double> NormalisedEnvelope(const float* env, int n) {
  const float sigma = StdDdof1(env, static_cast<std::size_t>(n));
  const float denom = sigma + std::numeric_limits<float>::min();
  std::vector<double> e(n);
  for (int i = 0; i < n; ++i) e[i] = static_cast<double>(env[i] / denom);
  return e;
}

// 2. Local score: Gaussian kernel of 2p+1 taps, 'same' convolution that never reads e[0].
std::vector<double> LocalScore(const std::vector<double>& e, int p) {
  const int n = static_cast<int>(e.size());
  const int taps = 2 * p + 1;
  std::vector<double> kernel(taps);
  for (int k = 0; k < taps; ++k) {
    const double z = (static_cast<double>(k - p) * 32.0) / p;
    kernel[k] = std::exp(-0.5 * (z * z));
  }
  std::vector<double> local(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const int k_lo = std::max(0, i + p - n + 1);
    const int k_hi = std::min(i + p, taps);
    double s = 0.0;
    for (int k = k_lo; k < k_hi; ++k) s += kernel[k] * e[i + p - k];
    local[i] = s;
  }
  return local;
}

struct BeatScores {
  std::vector<double> cumscore;
  std::vector<int> backlink;  // the best previous beat, -1 before the first strong onset
};

// 3. Dynamic programme: each frame's best previous beat between p/2 and 2p frames back,
//    penalised by tightness * log(d / p)^2.
BeatScores DynamicProgramme(const std::vector<double>& local, int p, double tightness) {
  const int n = static_cast<int>(local.size());
  const double max_local = *std::max_element(local.begin(), local.end());
  const double threshold = 0.01 * max_local;
  const int near = static_cast<int>(RoundHalfEven(p / 2.0));
  const int far = 2 * p;
  std::vector<double> penalty(far + 1, 0.0);
  for (int d = std::max(near, 1); d <= far; ++d) {
    const double l = std::log(static_cast<double>(d)) - std::log(static_cast<double>(p));
    penalty[d] = tightness * (l * l);
  }
  BeatScores scores{std::vector<double>(n), std::vector<int>(n, -1)};
  std::vector<double>& cumscore = scores.cumscore;
  bool first_beat = true;
  for (int i = 0; i < n; ++i) {
    double best = -std::numeric_limits<double>::infinity();
    int best_loc = -1;
    for (int d = near; d <= far; ++d) {
      const int loc = i - d;
      if (loc < 0) break;
      const double score = cumscore[loc] - penalty[d];
      if (score > best) {
        best = score;
        best_loc = loc;
      }
    }
    cumscore[i] = best_loc >= 0 ? local[i] + best : local[i];
    if (first_beat && local[i] < threshold) {
      scores.backlink[i] = -1;
    } else {
      scores.backlink[i] = best_loc;
      first_beat = false;
    }
  }
  return scores;
}

// 4. Last beat: the last local max of cumscore at or above half the median of local maxima.
int LastBeat(const std::vector<double>& cumscore) {
  const int n = static_cast<int>(cumscore.size());
  std::vector<char> is_max(n, 0);
  std::vector<double> maxima;
  for (int i = 1; i < n; ++i) {
    const bool m = (i == n - 1) ? cumscore[i] > cumscore[i - 1]
                                : (cumscore[i] > cumscore[i - 1] && cumscore[i] >= cumscore[i + 1]);
    if (m) {
      is_max[i] = 1;
      maxima.push_back(cumscore[i]);
    }
  }
  int tail = n - 1;
  if (!maxima.empty()) {
    std::sort(maxima.begin(), maxima.end());
    const std::size_t h = maxima.size() / 2;
    const double median = maxima.size() % 2 == 1 ? maxima[h] : 0.5 * (maxima[h - 1] + maxima[h]);
    const double cut = 0.5 * median;
    for (int i = n - 1; i >= 0; --i) {
      if (is_max[i] && cumscore[i] >= cut) {
        tail = i;
        break;
      }
    }
  }
  return tail;
}

// 6. Trim threshold: from librosa's slice of the full convolution of the beat strengths with
//    [0, .5, 1, .5, 0], which keeps the n_b 'same' values plus 0.5 b_last and 0 (when T allows).
double TrimThreshold(const std::vector<double>& local, const std::vector<char>& marked) {
  const int n = static_cast<int>(local.size());
  std::vector<double> b;
  for (int i = 0; i < n; ++i) {
    if (marked[i]) b.push_back(local[i]);
  }
  const int nb = static_cast<int>(b.size());
  const double w[5] = {0.0, 0.5, 1.0, 0.5, 0.0};
  const int end = std::min(nb + 4, n + 2);
  double sum_sq = 0.0;
  int kept = 0;
  for (int m = 2; m < end; ++m) {
    double c = 0.0;
    for (int j = std::max(0, m - 4); j <= std::min(nb - 1, m); ++j) c += b[j] * w[m - j];
    sum_sq += c * c;
    ++kept;
  }
  return kept > 0 ? 0.5 * std::sqrt(sum_sq / kept) : 0.0;
}

}  // namespace

std::vector<std::int64_t> TrackBeats(const float* env, int frames, int period, double tightness,
                                     bool trim) {
  Require(period >= 1, ErrorKind::kInvalidInput,
          "beat period must be >= 1 frame, got " + std::to_string(period));
  Require(tightness > 0, ErrorKind::kInvalidInput, "beat tightness must be positive");
  const int n = frames;
  std::vector<std::int64_t> beats;
  if (n <= 0) return beats;

  const std::vector<double> local = LocalScore(NormalisedEnvelope(env, n), period);
  const BeatScores scores = DynamicProgramme(local, period, tightness);
  // 5. Backtrack from the last beat.
  std::vector<char> marked(n, 0);
  for (int i = LastBeat(scores.cumscore); i >= 0; i = scores.backlink[i]) marked[i] = 1;
  // 6. Drop the weak beats at either end.
  const double cut = trim ? TrimThreshold(local, marked) : 0.0;
  int lo = 0;
  while (lo < n && local[lo] <= cut) marked[lo++] = 0;
  int hi = n - 1;
  while (hi >= 0 && local[hi] <= cut) marked[hi--] = 0;
  for (int i = 0; i < n; ++i) {
    if (marked[i]) beats.push_back(i);
  }
  return beats;
}

BeatTrackResult BeatTrack(const float* env, int frames, double sample_rate, int hop,
                          const BeatTrackSettings& settings,
                          const std::vector<double>* mean_tempogram) {
  settings.tempo.Validate();
  BeatTrackResult result;
  bool any = false;
  for (int i = 0; i < frames && !any; ++i) any = env[i] != 0.0f;
  if (!any) return result;
  double bpm = 0.0;
  if (settings.fixed_bpm > 0.0) {
    bpm = settings.fixed_bpm;
  } else if (mean_tempogram != nullptr) {
    bpm = TempoFromTempogram(*mean_tempogram, sample_rate, hop, settings.tempo);
  } else {
    bpm = EstimateTempo(env, frames, sample_rate, hop, settings.tempo);
  }
  result.tempo_bpm = bpm;
  const double frame_rate = sample_rate / hop;
  const int period = static_cast<int>(RoundHalfEven(frame_rate * 60.0 / bpm));
  result.frames = TrackBeats(env, frames, period, settings.tightness, settings.trim);
  return result;
}

}  // namespace choreo::audio
