#include "tests/support/audio_reference.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "storage/hdf5_file.h"
#include "tests/support/test_support.h"

namespace choreo::audio::testing {

std::vector<std::string> ReferencePaths() {
  std::vector<std::string> paths;
  const std::string shared = choreo::testing::SharedDir();
  if (shared.empty()) return paths;
  for (const auto& entry : std::filesystem::directory_iterator(shared + "/refs/librosa")) {
    if (entry.path().extension() == ".h5") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

const Reference& LoadReference(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<Reference>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[path];
  if (slot) return *slot;
  auto ref = std::make_unique<Reference>();
  const storage::H5File file = storage::H5File::OpenReadOnly(path);
  ref->name = std::filesystem::path(path).stem().string();
  ref->fps = file.AttributeDouble("/", "fps");
  ref->sample_rate = file.AttributeDouble("/", "sr");
  ref->frames = static_cast<int>(file.AttributeInt("/", "n_frames"));
  ref->audio = file.Read<float>("audio_resampled");
  ref->melspec_db = file.Read<float>("melspec_db");
  ref->mfcc = file.Read<float>("mfcc");
  ref->onset_env = file.Read<float>("onset_env");
  ref->chroma_cens = file.Read<float>("chroma_cens");
  ref->onset_peaks = file.Read<std::int64_t>("onset_peaks");
  ref->beats = file.Read<std::int64_t>("beats");
  ref->beats_default = file.Read<std::int64_t>("beats_default");
  ref->tempo = file.Read<double>("tempo").at(0);
  ref->tuning = file.AttributeDouble("chroma_cens", "estimated_tuning");
  ref->beats_tempo = file.AttributeDouble("beats", "returned_tempo");
  ref->beats_default_tempo = file.AttributeDouble("beats_default", "returned_tempo");
  slot = std::move(ref);
  return *slot;
}

double F1(const std::vector<std::int64_t>& detected, const std::vector<std::int64_t>& truth,
          double tolerance) {
  if (detected.empty() && truth.empty()) return 1.0;
  if (detected.empty() || truth.empty()) return 0.0;
  struct Pair {
    double distance;
    std::size_t d, t;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < detected.size(); ++i) {
    for (std::size_t j = 0; j < truth.size(); ++j) {
      const double distance = std::abs(static_cast<double>(detected[i] - truth[j]));
      if (distance <= tolerance) pairs.push_back({distance, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
  std::vector<char> used_d(detected.size(), 0), used_t(truth.size(), 0);
  double hits = 0;
  for (const Pair& p : pairs) {
    if (used_d[p.d] || used_t[p.t]) continue;
    used_d[p.d] = used_t[p.t] = 1;
    ++hits;
  }
  if (hits == 0) return 0.0;
  const double precision = hits / detected.size();
  const double recall = hits / truth.size();
  return 2 * precision * recall / (precision + recall);
}

CosineStats ColumnCosine(const std::vector<float>& a, const std::vector<float>& b, int rows,
                         int frames) {
  CosineStats stats;
  stats.min = 1.0;
  double sum = 0.0;
  for (int t = 0; t < frames; ++t) {
    double ab = 0, aa = 0, bb = 0;
    for (int r = 0; r < rows; ++r) {
      const double x = a[static_cast<std::size_t>(r) * frames + t];
      const double y = b[static_cast<std::size_t>(r) * frames + t];
      ab += x * y;
      aa += x * x;
      bb += y * y;
    }
    double c;
    if (aa == 0 && bb == 0) {
      c = 1.0;
    } else if (aa == 0 || bb == 0) {
      c = 0.0;
    } else {
      c = ab / std::sqrt(aa * bb);
    }
    sum += c;
    stats.min = std::min(stats.min, c);
  }
  stats.mean = frames > 0 ? sum / frames : 1.0;
  return stats;
}

double MaxAbsDiffAbove(const std::vector<float>& reference, const std::vector<float>& value,
                       double range) {
  const float top = *std::max_element(reference.begin(), reference.end());
  double worst = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (reference[i] >= top - range) {
      worst = std::max(worst, std::abs(static_cast<double>(reference[i]) - value[i]));
    }
  }
  return worst;
}

double MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(a[i]) - b[i]));
  }
  return worst;
}

std::vector<float> Sine(double freq, double sample_rate, double seconds) {
  std::vector<float> y(static_cast<std::size_t>(sample_rate * seconds));
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = static_cast<float>(0.5 * std::sin(2 * M_PI * freq * i / sample_rate));
  return y;
}

int LoudestRow(const std::vector<float>& matrix, int rows, int frames, int t) {
  int best = 0;
  for (int k = 1; k < rows; ++k) {
    if (matrix[static_cast<std::size_t>(k) * frames + t] >
        matrix[static_cast<std::size_t>(best) * frames + t])
      best = k;
  }
  return best;
}

}  // namespace choreo::audio::testing
