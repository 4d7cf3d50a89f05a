// How long writing a preview takes on the C++ side: the page for a dance of N frames
// (BuildPreviewHtml: FK, quantising, base64, JSON), against FK alone as the baseline measured in
// the same run, and a contact sheet of 8 poses. The page's own frame rate in a browser is measured
// by the page (?bench, see docs/preview.md and tests/cli/preview_browser_test.cpp).
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/motion/forward_kinematics.h"
#include "core/motion/rotation.h"
#include "preview/contact_sheet.h"
#include "preview/html.h"

namespace {

using namespace choreo;

// Every joint turning on its own slow sine, the root walking a circle: a plausible workload.
motion::Motion WavingDance(int frames) {
  motion::Motion m;
  m.Resize(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 60.0;
    m.root_positions[f] = Eigen::Vector3d(std::cos(0.3 * t), 0.9, std::sin(0.3 * t));
    for (int j = 0; j < motion::kJointCount; ++j) {
      m.Rotation(f, j) = motion::QuaternionFromAxisAngle(
          Eigen::Vector3d(0.4 * std::sin(t * (1 + 0.1 * j)), 0.2 * std::cos(t + j), 0.1));
    }
  }
  return m;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const motion::Motion m = WavingDance(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(motion::ForwardKinematics(m));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_BuildPreviewHtml(benchmark::State& state) {
  const motion::Motion m = WavingDance(static_cast<int>(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string html = storage::BuildPreviewHtml(m, {});
    bytes = html.size();
    benchmark::DoNotOptimize(html.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["page_MB"] = bytes / 1e6;
}

void BM_ContactSheet(benchmark::State& state) {
  const motion::Motion m = WavingDance(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(storage::RenderContactSheetPng(m, {}));
}

// 18,000 frames = 5 minutes at 60 fps.
BENCHMARK(BM_ForwardKinematics)->Arg(1800)->Arg(18000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildPreviewHtml)->Arg(1800)->Arg(18000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContactSheet)->Arg(18000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
