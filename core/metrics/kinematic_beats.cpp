#include "core/metrics/kinematic_beats.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/metrics/joint_input.h"

namespace choreo::metrics {

void KinematicBeatSettings::Validate() const {
  Require(std::isfinite(sigma) && sigma > 0 && sigma <= 100, ErrorKind::kUsage,
          "kinematic beats: sigma must be in (0, 100] frames, got " + std::to_string(sigma));
  Require(std::isfinite(truncate) && truncate > 0 && truncate <= 10, ErrorKind::kUsage,
          "kinematic beats: truncate must be in (0, 10], got " + std::to_string(truncate));
}

std::vector<double> MeanJointSpeed(const motion::JointPositions& joints) {
  std::vector<double> speed(std::size_t(std::max(joints.frames - 1, 0)));
  for (int t = 0; t + 1 < joints.frames; ++t) {
    const double* a = joints.Frame(t);
    const double* b = joints.Frame(t + 1);
    double sum = 0.0;
    for (int j = 0; j < motion::kJointCount; ++j) {
      const double dx = b[3 * j] - a[3 * j], dy = b[3 * j + 1] - a[3 * j + 1],
                   dz = b[3 * j + 2] - a[3 * j + 2];
      sum += std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    speed[t] = sum / motion::kJointCount;
  }
  return speed;
}

namespace {

// scipy 'reflect' (half-sample symmetric, d c b a | a b c d), repeated for kernels longer than
// the signal: the index folds with period 2n.
std::ptrdiff_t Reflect(std::ptrdiff_t i, std::ptrdiff_t n) {
  const std::ptrdiff_t period = 2 * n;
  i %= period;
  if (i < 0) i += period;
  return i < n ? i : period - 1 - i;
}

// numpy's pairwise summation (umath loops, PW_BLOCKSIZE 128, 8 accumulators).
double NumpySum(const double* a, std::size_t n) {
  if (n < 8) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += a[i];
    return s;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    std::size_t i = 8;
    for (; i < n - n % 8; i += 8) {
      for (int j = 0; j < 8; ++j) r[j] += a[i + std::size_t(j)];
    }
    double s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) s += a[i];
    return s;
  }
  std::size_t half = n / 2;
  half -= half % 8;
  return NumpySum(a, half) + NumpySum(a + half, n - half);
}

}  // namespace

std::vector<double> GaussianFilterReflect(const std::vector<double>& x, double sigma,
                                          double truncate) {
  const std::ptrdiff_t n = std::ptrdiff_t(x.size());
  if (n == 0) return {};
  // scipy _gaussian_kernel1d: exp(-0.5 / sigma^2 * k^2) for |k| <= radius, normalised by the
  // sum (numpy's pairwise sum), so the weights match bit for bit.
  const int radius = int(truncate * sigma + 0.5);
  const double factor = -0.5 / (sigma * sigma);
  std::vector<double> full(2 * std::size_t(radius) + 1);
  for (int k = -radius; k <= radius; ++k) {
    full[std::size_t(k + radius)] = std::exp(factor * double(k * k));
  }
  const double total = NumpySum(full.data(), full.size());
  std::vector<double> weights(std::size_t(radius) + 1);
  for (int k = 0; k <= radius; ++k) weights[std::size_t(k)] = full[std::size_t(k + radius)] / total;

  // ni_filters.c NI_Correlate1D, symmetric branch: centre tap first, then the pairs from the
  // outermost inwards (the same summation order, so the same rounding).
  std::vector<double> out(x.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double acc = x[std::size_t(i)] * weights[0];
    for (int k = radius; k >= 1; --k) {
      acc += (x[std::size_t(Reflect(i - k, n))] + x[std::size_t(Reflect(i + k, n))]) *
             weights[std::size_t(k)];
    }
    out[std::size_t(i)] = acc;
  }
  return out;
}

std::vector<int> StrictLocalMinima(const std::vector<double>& x) {
  std::vector<int> minima;
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    if (x[i] < x[i - 1] && x[i] < x[i + 1]) minima.push_back(int(i));
  }
  return minima;
}

KinematicBeats DetectKinematicBeats(const motion::JointPositions& joints,
                                    const KinematicBeatSettings& settings) {
  settings.Validate();
  CheckJoints(joints, kKinematicBeatsMinFrames, "joint positions", "the kinematic beats");
  KinematicBeats out;
  out.smoothed_speed =
      GaussianFilterReflect(MeanJointSpeed(joints), settings.sigma, settings.truncate);
  out.beats = StrictLocalMinima(out.smoothed_speed);
  return out;
}

}  // namespace choreo::metrics
