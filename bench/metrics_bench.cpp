// Benchmarks of core/metrics: the per-motion features on a 1200-frame (20 s) motion, FID's
// tr sqrt(S1 S2) by two symmetric eigendecompositions against a general (Schur) matrix square
// root like scipy's sqrtm (the baseline, same run), and the whole evaluation protocol on a
// tenth of an AIST++-sized ground truth (132 motions of 1200 frames, 40 generated).
//   bench_metrics [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/metrics/evaluation.h"
#include "core/metrics/fid.h"
#include "core/metrics/geometric_features.h"
#include "core/metrics/kinematic_beats.h"
#include "core/metrics/kinetic_features.h"
#include "core/util/random.h"

namespace {

using namespace choreo;

// A smooth synthetic dance: every joint coordinate on its own sinusoid.
motion::JointPositions SyntheticJoints(int frames, double seed) {
  motion::JointPositions joints;
  joints.frames = frames;
  joints.xyz.resize(std::size_t(frames) * 72);
  for (int t = 0; t < frames; ++t) {
    for (int k = 0; k < 72; ++k) {
      joints.Frame(t)[k] = 0.02 * k + 0.1 * std::sin(0.05 * t * (1 + k % 5) + seed + k);
    }
  }
  return joints;
}

void BM_KineticFeatures(benchmark::State& state) {
  const motion::JointPositions joints = SyntheticJoints(1200, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(metrics::KineticFeatures(joints));
  state.SetItemsProcessed(state.iterations() * joints.frames);
}
BENCHMARK(BM_KineticFeatures)->Unit(benchmark::kMicrosecond);

void BM_GeometricFeatures(benchmark::State& state) {
  const motion::JointPositions joints = SyntheticJoints(1200, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(metrics::GeometricFeatures(joints));
  state.SetItemsProcessed(state.iterations() * joints.frames);
}
BENCHMARK(BM_GeometricFeatures)->Unit(benchmark::kMicrosecond);

void BM_KinematicBeats(benchmark::State& state) {
  const motion::JointPositions joints = SyntheticJoints(1200, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(metrics::DetectKinematicBeats(joints));
  state.SetItemsProcessed(state.iterations() * joints.frames);
}
BENCHMARK(BM_KinematicBeats)->Unit(benchmark::kMicrosecond);

// Covariances of 40 generated and 1320 ground-truth 72-dim feature vectors (AIST++ sizes).
struct Covariances {
  Eigen::MatrixXd gen, gt;
};
const Covariances& AistCovariances() {
  static const Covariances c = [] {
    util::Random rng(7);
    const auto rows = [&](int n) {
      Eigen::MatrixXd m(n, 72);
      for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.Uniform();
      return m;
    };
    return Covariances{metrics::Covariance(rows(40)), metrics::Covariance(rows(1320))};
  }();
  return c;
}

void BM_TraceSqrt_TwoSymmetricEigen(benchmark::State& state) {
  const Covariances& c = AistCovariances();
  for (auto _ : state) benchmark::DoNotOptimize(metrics::TraceSqrtProduct(c.gen, c.gt));
}
BENCHMARK(BM_TraceSqrt_TwoSymmetricEigen)->Unit(benchmark::kMicrosecond);

// Baseline: a general matrix square root of the (non-symmetric, singular) product, as scipy's
// sqrtm does (Schur form), then its trace. Complex, because of the singular product.
void BM_TraceSqrt_SchurSqrtmBaseline(benchmark::State& state) {
  const Covariances& c = AistCovariances();
  const Eigen::MatrixXcd product = (c.gen * c.gt).cast<std::complex<double>>();
  for (auto _ : state) {
    const Eigen::MatrixXcd root = product.sqrt();
    benchmark::DoNotOptimize(root.trace().real());
  }
}
BENCHMARK(BM_TraceSqrt_SchurSqrtmBaseline)->Unit(benchmark::kMicrosecond);

class SyntheticSet final : public metrics::MotionSource {
 public:
  SyntheticSet(int count, int frames, double seed) : count_(count), frames_(frames), seed_(seed) {}
  int size() const override { return count_; }
  metrics::EvaluationMotion Load(int i) const override {
    metrics::EvaluationMotion m;
    m.name = "synthetic" + std::to_string(i);
    m.joints = SyntheticJoints(frames_, seed_ + i);
    std::vector<int> beats;
    for (int b = 15; b < frames_; b += 30) beats.push_back(b);
    m.music_beats = beats;
    return m;
  }

 private:
  int count_, frames_;
  double seed_;
};

void BM_EvaluateTenthOfAist(benchmark::State& state) {
  const SyntheticSet pred(40, 1200, 1000.0), gt(132, 1200, 0.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(metrics::Evaluate(pred, gt, {}).fid_k);
  }
  state.SetItemsProcessed(state.iterations() * (40 + 132) * 1200);
}
BENCHMARK(BM_EvaluateTenthOfAist)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
