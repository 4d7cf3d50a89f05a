#include "search/dp_solver.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "search/pdf_math.h"

namespace choreo::search {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Beam pools: this many times B of the cheapest states, and of each state's nearest predecessors.
constexpr int kCheapestPerBeam = 2;
constexpr int kNearestPerBeam = 2;

// Each candidate's label histogram as sparse fractions of its mass (segments use few labels).
struct SparseHistograms {
  std::vector<int> offsets;  // C + 1
  std::vector<int> bins;
  std::vector<float> fractions;
};

SparseHistograms MakeSparse(const DpProblem& p) {
  SparseHistograms s;
  s.offsets.reserve(p.candidates + 1);
  s.offsets.push_back(0);
  for (int j = 0; j < p.candidates; ++j) {
    const float* h = p.candidate_histograms + std::size_t(j) * p.bins;
    double mass = 0.0;
    for (int b = 0; b < p.bins; ++b) mass += h[b];
    for (int b = 0; b < p.bins; ++b) {
      if (h[b] > 0.0f) {
        s.bins.push_back(b);
        s.fractions.push_back(static_cast<float>(h[b] / mass));
      }
    }
    s.offsets.push_back(static_cast<int>(s.bins.size()));
  }
  return s;
}

// Candidates allowed at each step: stretch within the limits or, where none is, the ones that
// come closest (within 10% of the least stretch violation).
std::vector<std::vector<int>> AllowedCandidates(const DpProblem& p, const DpSettings& settings,
                                                std::vector<int>* relaxed_steps) {
  std::vector<std::vector<int>> allowed(p.steps);
  const double log_min = std::log(settings.min_stretch), log_max = std::log(settings.max_stretch);
  std::vector<double> violation(p.candidates);
  for (int i = 0; i < p.steps; ++i) {
    double least = kInfinity;
    for (int j = 0; j < p.candidates; ++j) {
      const double s = std::log(double(p.input_lengths[i]) / p.candidate_lengths[j]);
      violation[j] = std::max({log_min - s, s - log_max, 0.0});
      if (violation[j] == 0.0) allowed[i].push_back(j);
      least = std::min(least, violation[j]);
    }
    if (allowed[i].empty()) {
      relaxed_steps->push_back(i);
      for (int j = 0; j < p.candidates; ++j) {
        if (violation[j] <= least + std::log(1.1)) allowed[i].push_back(j);
      }
    }
  }
  return allowed;
}

// The DP states of one step, structure of arrays over the step's allowed candidates.
struct Layer {
  std::vector<int> ids;       // candidate of each state, ascending
  std::vector<double> cost;   // best cost of a path ending in the state
  std::vector<float> counts;  // K x n: cumulative scaled label counts + epsilon, bin-major
  int size() const { return static_cast<int>(ids.size()); }
};

// Per-step constants of the music term: p_b = c_b / Z and, per bin,
// g(c) = (c/Z - q_b)(log c - log Z - log q_b) >= 0, whose sum over the bins is the symmetric KL.
struct MusicTerm {
  float z_inverse = 0.0f;
  std::vector<float> q;       // K
  std::vector<float> log_zq;  // K: log Z + log q_b
};

MusicTerm MakeMusicTerm(const DpProblem& p, const DpSettings& settings, int step,
                        double total_length) {
  MusicTerm m;
  const double z = total_length + p.bins * settings.pdf_epsilon;
  m.z_inverse = static_cast<float>(1.0 / z);
  const float log_z = static_cast<float>(std::log(z));
  m.q.resize(p.bins);
  m.log_zq.resize(p.bins);
  for (int b = 0; b < p.bins; ++b) {
    m.q[b] = p.input_pdfs[std::size_t(step) * p.bins + b];
    m.log_zq[b] = log_z + LogPositive(m.q[b]);
  }
  return m;
}

// The previous layer's per-state parts of the music term: g of every bin, and their sum.
struct LayerTerms {
  std::vector<float> g;      // K x n
  std::vector<float> g_sum;  // n
};

LayerTerms MakeLayerTerms(const Layer& layer, const MusicTerm& m, int bins, int grain) {
  const int n = layer.size();
  LayerTerms t;
  t.g.resize(std::size_t(bins) * n);
  t.g_sum.assign(n, 0.0f);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, n, std::max(grain * 8, 256)),
      [&](const tbb::blocked_range<int>& r) {
        for (int b = 0; b < bins; ++b) {
          const float* c = layer.counts.data() + std::size_t(b) * n;
          float* g = t.g.data() + std::size_t(b) * n;
          float* sum = t.g_sum.data();
          const float q = m.q[b], lzq = m.log_zq[b], zi = m.z_inverse;
#pragma omp simd
          for (int k = r.begin(); k < r.end(); ++k) {
            g[k] = (c[k] * zi - q) * (LogPositive(c[k]) - lzq);
            sum[k] += g[k];
          }
        }
      },
      tbb::simple_partitioner());
  return t;
}

struct Choice {
  double cost = kInfinity;
  int k = -1;  // index into the previous layer
};

// Lexicographic (cost, k): ties go to the lower previous state.
inline bool Better(double cost, int k, const Choice& best) {
  return cost < best.cost || (cost == best.cost && k < best.k);
}

// Beam predecessor pools. key = cost + lambda * g_sum: a state's cost plus the part of the next
// music term that does not depend on the successor. A successor j draws its B predecessors from
// the layer's states of smallest key (shared by all j) and from j's own nearest predecessors by
// D (its source predecessor, at D = 0, first): between them they hold the cheap states and the
// smooth transitions, where the B cheapest by key + D lie.
struct BeamKeys {
  std::vector<float> key;     // C: +inf where the candidate has no state in the layer
  std::vector<int> state;     // C: index in the layer, or -1
  std::vector<int> cheapest;  // the candidates with the smallest keys
};

BeamKeys MakeBeamKeys(const Layer& layer, const LayerTerms& terms, bool music, float lambda,
                      int candidates, int pool) {
  BeamKeys b;
  const int n = layer.size();
  b.key.assign(candidates, std::numeric_limits<float>::infinity());
  b.state.assign(candidates, -1);
  for (int k = 0; k < n; ++k) {
    const int id = layer.ids[k];
    b.key[id] = static_cast<float>(layer.cost[k] + (music ? double(lambda) * terms.g_sum[k] : 0.0));
    b.state[id] = k;
  }
  b.cheapest = layer.ids;
  if (pool < n) {
    const auto smaller = [&](int x, int y) {
      return b.key[x] != b.key[y] ? b.key[x] < b.key[y] : x < y;
    };
    std::nth_element(b.cheapest.begin(), b.cheapest.begin() + (pool - 1), b.cheapest.end(),
                     smaller);
    b.cheapest.resize(pool);
  }
  return b;
}

// For each candidate j, the `width` candidates k with the smallest D(k -> j), by (D, k).
struct NearestPredecessors {
  int width = 0;
  std::vector<int> ids;  // C x width
};

NearestPredecessors MakeNearestPredecessors(const DpProblem& p, int width, int grain) {
  const int C = p.candidates;
  NearestPredecessors n;
  n.width = std::min(C, width);
  n.ids.resize(std::size_t(C) * n.width);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, C, grain),
      [&](const tbb::blocked_range<int>& range) {
        std::vector<int> all(C);
        for (int j = range.begin(); j < range.end(); ++j) {
          const float* row = p.transitions + std::size_t(j) * C;
          const auto closer = [row](int a, int b) {
            return row[a] != row[b] ? row[a] < row[b] : a < b;
          };
          for (int k = 0; k < C; ++k) all[k] = k;
          std::nth_element(all.begin(), all.begin() + (n.width - 1), all.end(), closer);
          std::copy(all.begin(), all.begin() + n.width, n.ids.begin() + std::size_t(j) * n.width);
        }
      },
      tbb::simple_partitioner());
  return n;
}

// Everything the choice of one state's predecessor reads, for one step.
struct StepContext {
  const DpProblem& p;
  const Layer& prev;
  const SparseHistograms& hist;
  MusicTerm m;
  LayerTerms terms;
  float length;  // of the input segment
  bool music;
  float lambda;

  double Transition(int j, int k) const {
    const int from = prev.ids[k];
    if (from < 0) return p.initial_costs ? p.initial_costs[j] : 0.0;
    return p.transitions[std::size_t(j) * p.candidates + from];
  }
};

// Exact mode: every predecessor, the music term vectorised over them.
Choice ChooseExact(const StepContext& x, int j, std::vector<float>* scratch,
                   std::int64_t* evaluated) {
  const int n = x.prev.size();
  float* d = scratch->data();
  if (x.music) {
    std::copy(x.terms.g_sum.begin(), x.terms.g_sum.end(), d);
    for (int e = x.hist.offsets[j]; e < x.hist.offsets[j + 1]; ++e) {
      const int b = x.hist.bins[e];
      const float a = x.hist.fractions[e] * x.length;
      const float* c = x.prev.counts.data() + std::size_t(b) * n;
      const float* g = x.terms.g.data() + std::size_t(b) * n;
      const float q = x.m.q[b], lzq = x.m.log_zq[b], zi = x.m.z_inverse;
#pragma omp simd
      for (int k = 0; k < n; ++k) {
        const float v = c[k] + a;
        d[k] += (v * zi - q) * (LogPositive(v) - lzq) - g[k];
      }
    }
    *evaluated += n;
  }
  Choice best;
  for (int k = 0; k < n; ++k) {
    const double v =
        x.prev.cost[k] + x.Transition(j, k) + (x.music ? double(x.lambda) * double(d[k]) : 0.0);
    if (Better(v, k, best)) best = {v, k};
  }
  return best;
}

// Beam mode: the B predecessors of smallest key + D from j's pool, then the full music term
// for those B only, vectorised over them.
struct BeamScratch {
  explicit BeamScratch(int candidates) : seen(candidates, -1) {}
  std::vector<int> seen;  // C: the last j whose pool held the candidate
  std::vector<std::uint64_t> pool;
  std::vector<float> dis, x, g;
  std::vector<int> chosen;
};

// (value, id) as one integer with the same order: key + D is never negative (g >= 0, D >= 0;
// the clamp only catches rounding), and the bits of non-negative floats order like the floats.
inline std::uint64_t Rank(float value, int id) {
  value = value > 0.0f ? value : 0.0f;
  std::uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return (std::uint64_t(bits) << 32) | std::uint32_t(id);
}

Choice ChooseBeam(const StepContext& x, int j, int beam, const BeamKeys& keys,
                  const NearestPredecessors& nearest, BeamScratch* s, std::int64_t* evaluated) {
  const float* row = x.p.transitions + std::size_t(j) * x.p.candidates;
  const float* key = keys.key.data();
  s->pool.clear();
  for (int id : keys.cheapest) {
    s->pool.push_back(Rank(key[id] + row[id], id));
    s->seen[id] = j;
  }
  const int* near = nearest.ids.data() + std::size_t(j) * nearest.width;
  for (int t = 0; t < nearest.width; ++t) {
    const int id = near[t];
    if (keys.state[id] >= 0 && s->seen[id] != j) s->pool.push_back(Rank(key[id] + row[id], id));
  }
  const int m = std::min<int>(beam, static_cast<int>(s->pool.size()));
  std::nth_element(s->pool.begin(), s->pool.begin() + (m - 1), s->pool.end());
  s->chosen.resize(m);
  for (int t = 0; t < m; ++t) s->chosen[t] = keys.state[s->pool[t] & 0xffffffffu];
  std::sort(s->chosen.begin(), s->chosen.end());  // fixed order: the arithmetic below is per lane
  s->dis.resize(m);
  s->x.resize(m);
  s->g.resize(m);

  const int n = x.prev.size();
  float* dis = s->dis.data();
  if (x.music) {
    for (int t = 0; t < m; ++t) dis[t] = x.terms.g_sum[s->chosen[t]];
    for (int e = x.hist.offsets[j]; e < x.hist.offsets[j + 1]; ++e) {
      const int b = x.hist.bins[e];
      const float a = x.hist.fractions[e] * x.length;
      const float* counts = x.prev.counts.data() + std::size_t(b) * n;
      const float* g = x.terms.g.data() + std::size_t(b) * n;
      float* xs = s->x.data();
      float* gs = s->g.data();
      for (int t = 0; t < m; ++t) {
        const int k = s->chosen[t];
        xs[t] = counts[k] + a;
        gs[t] = g[k];
      }
      const float q = x.m.q[b], lzq = x.m.log_zq[b], zi = x.m.z_inverse;
#pragma omp simd
      for (int t = 0; t < m; ++t) dis[t] += (xs[t] * zi - q) * (LogPositive(xs[t]) - lzq) - gs[t];
    }
    *evaluated += m;
  }
  Choice best;
  for (int t = 0; t < m; ++t) {
    const int k = s->chosen[t];
    const double total = x.prev.cost[k] + double(row[x.prev.ids[k]]) +
                         (x.music ? double(x.lambda) * double(dis[t]) : 0.0);
    if (Better(total, k, best)) best = {total, k};
  }
  return best;
}

// Cumulative cost after each step of `path`, straight from the definition, in double.
std::vector<double> CumulativePathCosts(const DpProblem& p, const DpSettings& settings,
                                        const std::vector<int>& path) {
  const int C = p.candidates, K = p.bins;
  std::vector<double> out(p.steps);
  std::vector<double> counts(K, 0.0);
  double cost = 0.0, total = 0.0;
  for (int i = 0; i < p.steps; ++i) {
    const int j = path[i];
    cost += i == 0 ? (p.initial_costs ? p.initial_costs[j] : 0.0)
                   : p.transitions[std::size_t(j) * C + path[i - 1]];
    const float* h = p.candidate_histograms + std::size_t(j) * K;
    double mass = 0.0;
    for (int b = 0; b < K; ++b) mass += h[b];
    for (int b = 0; b < K; ++b) counts[b] += h[b] / mass * p.input_lengths[i];
    total += p.input_lengths[i];
    if (settings.lambda > 0.0) {
      const double z = total + K * settings.pdf_epsilon;
      double dis = 0.0;
      for (int b = 0; b < K; ++b) {
        const double pb = (counts[b] + settings.pdf_epsilon) / z;
        const double qb = p.input_pdfs[std::size_t(i) * K + b];
        dis += (pb - qb) * (std::log(pb) - std::log(qb));
      }
      cost += settings.lambda * dis;
    }
    out[i] = cost;
  }
  return out;
}

}  // namespace

void DpSettings::Validate() const {
  Require(std::isfinite(lambda) && lambda >= 0, ErrorKind::kUsage, "dp: lambda must be >= 0");
  Require(beam >= 0, ErrorKind::kUsage, "dp: beam must be >= 0 (0 = exact)");
  Require(min_stretch > 0 && min_stretch <= 1 && max_stretch >= 1 && std::isfinite(max_stretch),
          ErrorKind::kUsage, "dp: stretch limits must satisfy 0 < min <= 1 <= max");
  Require(pdf_epsilon > 0 && std::isfinite(pdf_epsilon), ErrorKind::kUsage,
          "dp: pdf_epsilon must be > 0");
  Require(grain >= 1, ErrorKind::kUsage, "dp: grain must be >= 1");
}

void DpProblem::Validate() const {
  const auto fail = [](const std::string& what) {
    throw Error(ErrorKind::kInvalidInput, "dp problem: " + what);
  };
  if (steps < 1) fail("no input segments");
  if (candidates < 1) fail("no candidate segments");
  if (bins < 1) fail("no label bins");
  if (!input_lengths || !input_pdfs || !candidate_lengths || !candidate_histograms ||
      !transitions) {
    fail("an input array is missing");
  }
  for (int i = 0; i < steps; ++i) {
    if (input_lengths[i] < 1) fail("input segment " + std::to_string(i) + " has no frames");
    for (int b = 0; b < bins; ++b) {
      const float q = input_pdfs[std::size_t(i) * bins + b];
      if (!(q > 0.0f) || !std::isfinite(q)) {
        fail("input PDF " + std::to_string(i) + " has a bin that is not positive (smooth it)");
      }
    }
  }
  for (int j = 0; j < candidates; ++j) {
    if (candidate_lengths[j] < 1) fail("candidate " + std::to_string(j) + " has no frames");
    double mass = 0.0;
    for (int b = 0; b < bins; ++b) {
      const float h = candidate_histograms[std::size_t(j) * bins + b];
      if (!(h >= 0.0f) || !std::isfinite(h)) fail("candidate histogram is negative or NaN");
      mass += h;
    }
    if (!(mass > 0.0)) fail("candidate " + std::to_string(j) + " has an empty label histogram");
    if (initial_costs && (!(initial_costs[j] >= 0.0f) || !std::isfinite(initial_costs[j]))) {
      fail("initial cost is negative or not finite");
    }
  }
  const std::size_t cc = std::size_t(candidates) * candidates;
  for (std::size_t i = 0; i < cc; ++i) {
    if (!(transitions[i] >= 0.0f) || !std::isfinite(transitions[i])) {
      fail("transition cost " + std::to_string(i) + " is negative or not finite");
    }
  }
}

DpSolution SolveDp(const DpProblem& p, const DpSettings& settings) {
  settings.Validate();
  p.Validate();
  const int C = p.candidates, K = p.bins;
  const float eps = static_cast<float>(settings.pdf_epsilon);
  const bool music = settings.lambda > 0.0;
  const SparseHistograms hist = MakeSparse(p);

  DpSolution solution;
  const std::vector<std::vector<int>> allowed =
      AllowedCandidates(p, settings, &solution.relaxed_steps);
  if (!solution.relaxed_steps.empty()) {
    log::Warn("dp: " + std::to_string(solution.relaxed_steps.size()) +
              " input segment(s) fit no candidate within stretch [" +
              std::to_string(settings.min_stretch) + ", " + std::to_string(settings.max_stretch) +
              "]; using the least-stretched candidates there");
  }

  const NearestPredecessors nearest =
      settings.beam > 0 && settings.beam < C
          ? MakeNearestPredecessors(p, kNearestPerBeam * settings.beam, settings.grain)
          : NearestPredecessors{};

  // back[i * C + j]: the candidate before j on j's best path at step i.
  std::vector<int> back(std::size_t(p.steps) * C, -1);
  std::atomic<std::int64_t> evaluated{0};

  // Step 0 follows a virtual state: empty histogram, zero cost, D = the initial-pose term.
  Layer prev;
  prev.ids = {-1};
  prev.cost = {0.0};
  prev.counts.assign(K, eps);
  double total_length = 0.0;

  for (int i = 0; i < p.steps; ++i) {
    const int n_prev = prev.size();
    const std::vector<int>& next_ids = allowed[i];
    const int n_next = static_cast<int>(next_ids.size());
    StepContext step{p,     prev,
                     hist,  MakeMusicTerm(p, settings, i, total_length += p.input_lengths[i]),
                     {},    static_cast<float>(p.input_lengths[i]),
                     music, static_cast<float>(settings.lambda)};
    if (music) step.terms = MakeLayerTerms(prev, step.m, K, settings.grain);
    // Step 0 has the one virtual predecessor; a beam as wide as the layer is the exact mode.
    const bool exact = settings.beam == 0 || settings.beam >= n_prev || prev.ids[0] < 0;
    const BeamKeys keys = exact ? BeamKeys{}
                                : MakeBeamKeys(prev, step.terms, music, step.lambda, C,
                                               kCheapestPerBeam * settings.beam);

    Layer next;
    next.ids = next_ids;
    next.cost.assign(n_next, kInfinity);
    next.counts.assign(std::size_t(K) * n_next, 0.0f);
    tbb::parallel_for(
        tbb::blocked_range<int>(0, n_next, settings.grain),
        [&](const tbb::blocked_range<int>& range) {
          std::vector<float> scratch(exact ? n_prev : 0);
          BeamScratch beam(exact ? 0 : C);
          std::int64_t local_evaluated = 0;
          for (int s = range.begin(); s < range.end(); ++s) {
            const int j = next_ids[s];
            const Choice best =
                exact ? ChooseExact(step, j, &scratch, &local_evaluated)
                      : ChooseBeam(step, j, settings.beam, keys, nearest, &beam, &local_evaluated);
            next.cost[s] = best.cost;
            back[std::size_t(i) * C + j] = prev.ids[best.k];
            for (int b = 0; b < K; ++b) {
              next.counts[std::size_t(b) * n_next + s] =
                  prev.counts[std::size_t(b) * n_prev + best.k];
            }
            for (int e = hist.offsets[j]; e < hist.offsets[j + 1]; ++e) {
              next.counts[std::size_t(hist.bins[e]) * n_next + s] +=
                  hist.fractions[e] * step.length;
            }
          }
          evaluated += local_evaluated;
        },
        tbb::simple_partitioner());
    prev = std::move(next);
  }

  // The cheapest final state (lowest candidate on ties), then follow the back pointers.
  int best_state = 0;
  for (int s = 1; s < prev.size(); ++s) {
    if (prev.cost[s] < prev.cost[best_state]) best_state = s;
  }
  solution.cost = prev.cost[best_state];
  solution.path.assign(p.steps, -1);
  int j = prev.ids[best_state];
  for (int i = p.steps - 1; i >= 0; --i) {
    solution.path[i] = j;
    j = back[std::size_t(i) * C + j];
  }
  solution.evaluated = evaluated.load();
  solution.step_costs = CumulativePathCosts(p, settings, solution.path);
  return solution;
}

double EvaluatePathCost(const DpProblem& p, const DpSettings& settings,
                        const std::vector<int>& path) {
  settings.Validate();
  p.Validate();
  Require(static_cast<int>(path.size()) == p.steps, ErrorKind::kInvalidInput,
          "dp: path length differs from the number of input segments");
  for (int j : path) {
    Require(j >= 0 && j < p.candidates, ErrorKind::kInvalidInput, "dp: path holds a bad candidate");
  }
  return CumulativePathCosts(p, settings, path).back();
}

}  // namespace choreo::search
