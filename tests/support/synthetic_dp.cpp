#include "tests/support/synthetic_dp.h"

#include <cmath>

#include "core/error.h"
#include "core/util/random.h"

namespace choreo::search {
namespace {

// In (0, 1), never 0 (the centre of util::Random::Uniform's 2^-53 cell): the data these tests
// were written against.
double Uniform(util::Random& rng) {
  return ((rng.Bits() >> 11) + 0.5) * 0x1.0p-53;
}
int UniformInt(util::Random& rng, int n) {
  return static_cast<int>(Uniform(rng) * n);
}

// A label sequence of `length` frames in runs, labels drawn from a style's few favourite bins.
void AddLabels(util::Random& rng, const std::vector<int>& style, int bins, int length,
               float* histogram) {
  int frame = 0;
  while (frame < length) {
    const int label =
        Uniform(rng) < 0.85 ? style[UniformInt(rng, int(style.size()))] : UniformInt(rng, bins);
    const int run = std::min(length - frame, 2 + UniformInt(rng, 8));
    histogram[label] += run;
    frame += run;
  }
}

std::vector<int> Style(util::Random& rng, int bins) {
  std::vector<int> style(4);
  for (int& b : style) b = UniformInt(rng, bins);
  return style;
}

}  // namespace

void MakeSyntheticDp(const SyntheticDpSettings& s, double pdf_epsilon, SyntheticDp* out) {
  Require(s.steps >= 1 && s.segments_per_track >= 1 && s.candidates >= s.segments_per_track &&
              s.bins >= 2 && s.pose_dims >= 1 && s.mean_length >= 4,
          ErrorKind::kUsage, "synthetic dp: bad settings");
  util::Random rng(s.seed);
  const int tracks = s.candidates / s.segments_per_track;
  const int C = tracks * s.segments_per_track, K = s.bins, d = s.pose_dims;
  const auto length = [&] {
    return std::max(4, static_cast<int>(std::lround(s.mean_length * (0.8 + 0.4 * Uniform(rng)))));
  };
  // Boundary poses: track t walks through points w_0, w_1, ...; segment s goes w_s -> w_{s+1}.
  std::vector<double> first(std::size_t(C) * d), last(std::size_t(C) * d);
  out->candidate_lengths.resize(C);
  out->candidate_histograms.assign(std::size_t(C) * K, 0.0f);
  out->tracks.resize(C);
  for (int t = 0; t < tracks; ++t) {
    const std::vector<int> style = Style(rng, K);
    std::vector<double> w(d);
    for (double& x : w) x = Uniform(rng) - 0.5;
    for (int k = 0; k < s.segments_per_track; ++k) {
      const int c = t * s.segments_per_track + k;
      out->tracks[c] = t;
      for (int x = 0; x < d; ++x) {
        first[std::size_t(c) * d + x] = w[x];
        w[x] = 0.7 * w[x] + 0.3 * (Uniform(rng) - 0.5);
        last[std::size_t(c) * d + x] = w[x];
      }
      out->candidate_lengths[c] = length();
      AddLabels(rng, style, K, out->candidate_lengths[c],
                out->candidate_histograms.data() + std::size_t(c) * K);
    }
  }
  out->transitions.resize(std::size_t(C) * C);
  for (int j = 0; j < C; ++j) {
    for (int k = 0; k < C; ++k) {
      double sum = 0.0;
      for (int x = 0; x < d; ++x) {
        const double diff = last[std::size_t(k) * d + x] - first[std::size_t(j) * d + x];
        sum += diff * diff;
      }
      out->transitions[std::size_t(j) * C + k] = static_cast<float>(std::sqrt(sum));
    }
  }
  out->initial_costs.resize(C);
  std::vector<double> init(d);
  for (double& x : init) x = Uniform(rng) - 0.5;
  for (int j = 0; j < C; ++j) {
    double sum = 0.0;
    for (int x = 0; x < d; ++x) {
      const double diff = init[x] - first[std::size_t(j) * d + x];
      sum += diff * diff;
    }
    out->initial_costs[j] = static_cast<float>(std::sqrt(sum));
  }
  // The input: labels of a song whose style changes now and then; Q(0..i) cumulative PDFs.
  out->input_lengths.resize(s.steps);
  out->input_pdfs.resize(std::size_t(s.steps) * K);
  std::vector<float> counts(K, 0.0f);
  std::vector<int> style = Style(rng, K);
  double total = 0.0;
  for (int i = 0; i < s.steps; ++i) {
    if (Uniform(rng) < 0.1) style = Style(rng, K);
    out->input_lengths[i] = length();
    AddLabels(rng, style, K, out->input_lengths[i], counts.data());
    total += out->input_lengths[i];
    for (int b = 0; b < K; ++b) {
      out->input_pdfs[std::size_t(i) * K + b] =
          static_cast<float>((counts[b] + pdf_epsilon) / (total + K * pdf_epsilon));
    }
  }
  DpProblem& p = out->problem;
  p.steps = s.steps;
  p.candidates = C;
  p.bins = K;
  p.input_lengths = out->input_lengths.data();
  p.input_pdfs = out->input_pdfs.data();
  p.candidate_lengths = out->candidate_lengths.data();
  p.candidate_histograms = out->candidate_histograms.data();
  p.transitions = out->transitions.data();
  p.initial_costs = s.initial_pose ? out->initial_costs.data() : nullptr;
}

}  // namespace choreo::search
