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
#include "core/util/simd.h"
#include "search/pdf_math.h"

namespace choreo::search {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Beam mode: besides the B shared states, each state's max(4, B / 3) nearest predecessors.
constexpr int kNearestDivisor = 3;

// The units of an instance (see the header): what each state id stands for.
struct Units {
  int candidates = 0;
  int count = 0;              // ids are [0, count): C without beat multiples, kUnitKinds * C with
  std::vector<int> next;      // C: the continuation of each candidate, or -1
  std::vector<int> previous;  // C: the candidate it continues (next[previous[c]] == c), or -1

  UnitKind Kind(int id) const { return static_cast<UnitKind>(id / candidates); }
  int First(int id) const { return id % candidates; }
  // The candidate whose last pose a successor starts from.
  int Last(int id) const { return Kind(id) == UnitKind::kDoubleTime ? next[First(id)] : First(id); }
  // Its row of SparseHistograms: the candidate's own, or the double-time pair's.
  int HistogramRow(int id) const {
    return Kind(id) == UnitKind::kDoubleTime ? candidates + First(id) : First(id);
  }
  // Whether any state may follow it (a half-time first half only has its second half).
  bool Followable(int id) const { return Kind(id) != UnitKind::kHalfTimeFirst; }
};

Units MakeUnits(const DpProblem& p, const DpSettings& settings) {
  Units u;
  u.candidates = p.candidates;
  u.count = settings.beat_multiples ? kUnitKinds * p.candidates : p.candidates;
  u.next.assign(p.candidates, -1);
  u.previous.assign(p.candidates, -1);
  if (settings.beat_multiples && p.continuation) {
    for (int j = 0; j < p.candidates; ++j) {
      u.next[j] = p.continuation[j];
      if (u.next[j] >= 0) u.previous[u.next[j]] = j;
    }
  }
  return u;
}

// Input frames over source frames of unit `id` at `step`.
double UnitStretch(const DpProblem& p, const Units& u, int id, int step) {
  const int j = u.First(id);
  switch (u.Kind(id)) {
    case UnitKind::kSingle: return double(p.input_lengths[step]) / p.candidate_lengths[j];
    case UnitKind::kDoubleTime:
      return double(p.input_lengths[step]) /
             (p.candidate_lengths[j] + p.candidate_lengths[u.next[j]]);
    case UnitKind::kHalfTimeFirst:
      return double(p.input_lengths[step] + p.input_lengths[step + 1]) / p.candidate_lengths[j];
    case UnitKind::kHalfTimeSecond:
      return double(p.input_lengths[step - 1] + p.input_lengths[step]) / p.candidate_lengths[j];
  }
  return 1.0;
}

double StretchCost(const DpSettings& settings, double stretch) {
  return settings.stretch_weight > 0.0 ? settings.stretch_weight * std::abs(std::log(stretch))
                                       : 0.0;
}

// Each unit's label histogram as sparse fractions of its mass (segments use few labels): C rows
// of the candidates, then C of the double-time pairs (empty where there is no continuation).
struct SparseHistograms {
  std::vector<int> offsets;  // 2C + 1
  std::vector<int> bins;
  std::vector<float> fractions;
};

SparseHistograms MakeSparse(const DpProblem& p, const Units& u) {
  SparseHistograms s;
  s.offsets.reserve(2 * p.candidates + 1);
  s.offsets.push_back(0);
  std::vector<double> h(p.bins);
  for (int row = 0; row < 2 * p.candidates; ++row) {
    const int j = row % p.candidates;
    const bool pair = row >= p.candidates;
    std::fill(h.begin(), h.end(), 0.0);
    if (!pair || u.next[j] >= 0) {
      for (const int c : {j, pair ? u.next[j] : -1}) {
        if (c < 0) continue;
        for (int b = 0; b < p.bins; ++b)
          h[b] += p.candidate_histograms[std::size_t(c) * p.bins + b];
      }
    }
    double mass = 0.0;
    for (int b = 0; b < p.bins; ++b) mass += h[b];
    for (int b = 0; b < p.bins; ++b) {
      if (h[b] > 0.0) {
        s.bins.push_back(b);
        s.fractions.push_back(static_cast<float>(h[b] / mass));
      }
    }
    s.offsets.push_back(static_cast<int>(s.bins.size()));
  }
  return s;
}

// States allowed at each step, ascending: single candidates whose stretch is within the limits,
// multiples within them that fit better than their candidate alone (a half-time second half
// wherever its first half was allowed) or, at a step where no state could end
// there, the single candidates that come closest (within 10% of the least stretch violation).
std::vector<std::vector<int>> AllowedStates(const DpProblem& p, const DpSettings& settings,
                                            const Units& u, std::vector<int>* relaxed_steps) {
  std::vector<std::vector<int>> allowed(p.steps);
  const double log_min = std::log(settings.min_stretch), log_max = std::log(settings.max_stretch);
  const auto violation = [&](double stretch) {
    const double s = std::log(stretch);
    return std::max({log_min - s, s - log_max, 0.0});
  };
  const int C = p.candidates;
  std::vector<double> single_violation(C);
  // A multiple is offered where it is within the limits and plays its first candidate nearer
  // its own speed than the candidate alone over the input segment would (so at most one
  // multiple per candidate and step: half time for long sources, double time for short ones).
  const auto multiple_fits = [&](const DpProblem& q, const Units& units, int id, int i) {
    const double stretch = UnitStretch(q, units, id, i);
    return violation(stretch) == 0.0 &&
           std::abs(std::log(stretch)) <
               std::abs(std::log(UnitStretch(q, units, units.First(id), i)));
  };
  std::vector<char> half_started(C, 0), half_starts(C, 0);
  for (int i = 0; i < p.steps; ++i) {
    std::vector<int>& ids = allowed[i];
    double least = kInfinity;
    for (int j = 0; j < C; ++j) {
      single_violation[j] = violation(UnitStretch(p, u, j, i));
      if (single_violation[j] == 0.0) ids.push_back(j);
      least = std::min(least, single_violation[j]);
    }
    std::fill(half_starts.begin(), half_starts.end(), 0);
    if (u.count > C) {
      for (int j = 0; j < C; ++j) {
        const int id = EncodeUnit(UnitKind::kDoubleTime, j, C);
        if (u.next[j] >= 0 && multiple_fits(p, u, id, i)) ids.push_back(id);
      }
      for (int j = 0; j < C && i + 1 < p.steps && settings.half_time; ++j) {
        const int id = EncodeUnit(UnitKind::kHalfTimeFirst, j, C);
        half_starts[j] = multiple_fits(p, u, id, i);
        if (half_starts[j]) ids.push_back(id);
      }
      for (int j = 0; j < C; ++j) {
        if (half_started[j]) ids.push_back(EncodeUnit(UnitKind::kHalfTimeSecond, j, C));
      }
    }
    std::swap(half_started, half_starts);
    const bool can_end = std::any_of(
        ids.begin(), ids.end(), [&](int id) { return u.Kind(id) != UnitKind::kHalfTimeFirst; });
    if (!can_end) {
      relaxed_steps->push_back(i);
      std::vector<int> relaxed;
      for (int j = 0; j < C; ++j) {
        if (single_violation[j] <= least + std::log(1.1)) relaxed.push_back(j);
      }
      ids.insert(ids.begin(), relaxed.begin(), relaxed.end());
    }
  }
  return allowed;
}

// The DP states of one step, structure of arrays over the step's allowed candidates.
struct Layer {
  std::vector<int> ids;          // unit of each state, ascending (-1: the virtual start)
  std::vector<int> last;         // the candidate a successor starts from (-1: the virtual start)
  std::vector<char> followable;  // whether any state may follow it
  std::vector<double> cost;      // best cost of a path ending in the state
  std::vector<float> counts;     // K x n: cumulative scaled label counts + epsilon, bin-major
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

// The vector kernels of the music term, compiled for AVX2 and baseline x86-64 (the same IEEE
// operations in the same order either way, so the same results).
// g[k] = g(c[k]) for one bin, added into sum[k].
CHOREO_SIMD_CLONES
void BinTerms(const float* c, float q, float log_zq, float z_inverse, int first, int last, float* g,
              float* sum) {
#pragma omp simd
  for (int k = first; k < last; ++k) {
    g[k] = (c[k] * z_inverse - q) * (LogPositive(c[k]) - log_zq);
    sum[k] += g[k];
  }
}

// dis[k] += g(c[k] + a) - g[k] for one bin of the successor's histogram.
CHOREO_SIMD_CLONES
void AddSuccessorBin(const float* c, const float* g, float a, float q, float log_zq,
                     float z_inverse, int n, float* dis) {
#pragma omp simd
  for (int k = 0; k < n; ++k) {
    const float v = c[k] + a;
    dis[k] += (v * z_inverse - q) * (LogPositive(v) - log_zq) - g[k];
  }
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
          BinTerms(layer.counts.data() + std::size_t(b) * n, m.q[b], m.log_zq[b], m.z_inverse,
                   r.begin(), r.end(), t.g.data() + std::size_t(b) * n, t.g_sum.data());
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

// Beam mode's predecessors of a state j: the B states of the previous layer with the smallest
// key = cost + lambda * g_sum (the state's cost plus the part of the next music term that does
// not depend on j), shared by every j, and j's own nearest predecessors by D (its source
// predecessor, at D = 0, first). The shared ones are copied into a small structure of arrays, so
// each j evaluates them exactly with contiguous vector loops.
struct BeamLayer {
  std::vector<int> state;     // unit -> index in the previous layer (followable states), or -1
  std::vector<char> shared;   // unit: whether it is one of the shared B
  int size = 0;               // B' = min(B, layer size)
  std::vector<int> k;         // B': layer index, ascending
  std::vector<int> id;        // B': candidate
  std::vector<double> cost;   // B'
  std::vector<float> counts;  // K x B'
  std::vector<float> g;       // K x B'
  std::vector<float> g_sum;   // B'
};

BeamLayer MakeBeamLayer(const Layer& layer, const LayerTerms& terms, bool music, float lambda,
                        int units, int bins, int beam) {
  BeamLayer b;
  const int n = layer.size();
  b.state.assign(units, -1);
  b.shared.assign(units, 0);
  std::vector<double> key(n);
  std::vector<int> order;  // the states a successor may follow
  for (int k = 0; k < n; ++k) {
    if (!layer.followable[k]) continue;
    b.state[layer.ids[k]] = k;
    key[k] = layer.cost[k] + (music ? double(lambda) * terms.g_sum[k] : 0.0);
    order.push_back(k);
  }
  b.size = std::min(beam, static_cast<int>(order.size()));
  std::nth_element(order.begin(), order.begin() + (b.size - 1), order.end(),
                   [&](int x, int y) { return key[x] != key[y] ? key[x] < key[y] : x < y; });
  b.k.assign(order.begin(), order.begin() + b.size);
  std::sort(b.k.begin(), b.k.end());
  const int m = b.size;
  b.id.resize(m);
  b.cost.resize(m);
  b.counts.resize(std::size_t(bins) * m);
  b.g.resize(std::size_t(bins) * m, 0.0f);
  b.g_sum.resize(m, 0.0f);
  for (int t = 0; t < m; ++t) {
    const int k = b.k[t];
    b.id[t] = layer.ids[k];
    b.shared[b.id[t]] = 1;
    b.cost[t] = layer.cost[k];
    if (music) b.g_sum[t] = terms.g_sum[k];
    for (int bin = 0; bin < bins; ++bin) {
      b.counts[std::size_t(bin) * m + t] = layer.counts[std::size_t(bin) * n + k];
      if (music) b.g[std::size_t(bin) * m + t] = terms.g[std::size_t(bin) * n + k];
    }
  }
  return b;
}

// What the beam reads of D, laid out for it: each candidate's nearest predecessors with their
// distances (so the scan over them touches no row of D), and D transposed, predecessor-major,
// so that the successors of one chunk read the same cache lines for a shared predecessor.
struct BeamTransitions {
  int width = 0;
  std::vector<int> nearest;           // C x width: the k with the smallest D(k -> j), by (D, k)
  std::vector<float> nearest_cost;    // C x width: their D(k -> j)
  std::vector<float> by_predecessor;  // C x C: [k * C + j] = D(k -> j)
};

BeamTransitions MakeBeamTransitions(const DpProblem& p, int width, int grain) {
  const int C = p.candidates;
  BeamTransitions t;
  t.width = std::min(C, width);
  t.nearest.resize(std::size_t(C) * t.width);
  t.nearest_cost.resize(std::size_t(C) * t.width);
  t.by_predecessor.resize(std::size_t(C) * C);
  constexpr int kTile = 32;  // transpose in tiles that stay in cache
  tbb::parallel_for(
      tbb::blocked_range<int>(0, C, std::max(grain, kTile)),
      [&](const tbb::blocked_range<int>& range) {
        for (int j = range.begin(); j < range.end(); ++j) {
          const float* row = p.transitions + std::size_t(j) * C;
          if (t.width == 0) break;
          // The width smallest by (D, k), kept sorted: one compare per predecessor.
          int* ids = t.nearest.data() + std::size_t(j) * t.width;
          float* costs = t.nearest_cost.data() + std::size_t(j) * t.width;
          int kept = 0;
          for (int k = 0; k < C; ++k) {
            const float v = row[k];
            if (kept == t.width && !(v < costs[kept - 1])) continue;  // later k lose ties
            int at = kept < t.width ? kept++ : kept - 1;
            for (; at > 0 && v < costs[at - 1]; --at) {
              ids[at] = ids[at - 1];
              costs[at] = costs[at - 1];
            }
            ids[at] = k;
            costs[at] = v;
          }
        }
        for (int k0 = 0; k0 < C; k0 += kTile) {
          for (int j = range.begin(); j < range.end(); ++j) {
            const float* row = p.transitions + std::size_t(j) * C;
            for (int k = k0; k < std::min(C, k0 + kTile); ++k) {
              t.by_predecessor[std::size_t(k) * C + j] = row[k];
            }
          }
        }
      },
      tbb::simple_partitioner());
  return t;
}

// Everything the choice of one state's predecessor reads, for one step.
struct StepContext {
  const DpProblem& p;
  const Units& units;
  const Layer& prev;
  const SparseHistograms& hist;
  MusicTerm m;
  LayerTerms terms;
  float length;  // of the input segment
  bool music;
  float lambda;

  // D from previous state k to unit `id`.
  double Transition(int id, int k) const {
    const int from = prev.last[k];
    const int to = units.First(id);
    if (from < 0) return p.initial_costs ? p.initial_costs[to] : 0.0;
    return p.transitions[std::size_t(to) * p.candidates + from];
  }
};

// Exact mode: every predecessor, the music term vectorised over them.
Choice ChooseExact(const StepContext& x, int id, std::vector<float>* scratch,
                   std::int64_t* evaluated) {
  const int n = x.prev.size();
  const int row = x.units.HistogramRow(id);
  float* d = scratch->data();
  if (x.music) {
    std::copy(x.terms.g_sum.begin(), x.terms.g_sum.end(), d);
    for (int e = x.hist.offsets[row]; e < x.hist.offsets[row + 1]; ++e) {
      const int b = x.hist.bins[e];
      const float a = x.hist.fractions[e] * x.length;
      AddSuccessorBin(x.prev.counts.data() + std::size_t(b) * n,
                      x.terms.g.data() + std::size_t(b) * n, a, x.m.q[b], x.m.log_zq[b],
                      x.m.z_inverse, n, d);
    }
    *evaluated += n;
  }
  Choice best;
  for (int k = 0; k < n; ++k) {
    if (!x.prev.followable[k]) continue;
    const double v =
        x.prev.cost[k] + x.Transition(id, k) + (x.music ? double(x.lambda) * double(d[k]) : 0.0);
    if (Better(v, k, best)) best = {v, k};
  }
  return best;
}

// A half-time second half: its one predecessor is its first half, at D = 0.
Choice ChooseSecondHalf(const StepContext& x, int id) {
  const int C = x.units.candidates;
  const int first_half = EncodeUnit(UnitKind::kHalfTimeFirst, x.units.First(id), C);
  const auto it = std::lower_bound(x.prev.ids.begin(), x.prev.ids.end(), first_half);
  const int k = static_cast<int>(it - x.prev.ids.begin());
  double music = 0.0;
  if (x.music) {
    const int n = x.prev.size();
    const int row = x.units.HistogramRow(id);
    float dis = x.terms.g_sum[k];
    for (int e = x.hist.offsets[row]; e < x.hist.offsets[row + 1]; ++e) {
      const int b = x.hist.bins[e];
      const float v = x.prev.counts[std::size_t(b) * n + k] + x.hist.fractions[e] * x.length;
      dis += (v * x.m.z_inverse - x.m.q[b]) * (LogPositive(v) - x.m.log_zq[b]) -
             x.terms.g[std::size_t(b) * n + k];
    }
    music = double(x.lambda) * double(dis);
  }
  return {x.prev.cost[k] + music, k};
}

// Per-thread scratch of the beam: one small structure of arrays per successor, the shared
// predecessors first and j's own nearest ones after them, padded to whole vectors.
struct BeamScratch {
  BeamScratch(int beam, int nearest) {
    const std::size_t size = std::size_t(beam + nearest + kPad);
    k.resize(size);
    d.resize(size);
    dis.resize(size);
    c.resize(size);
    g.resize(size);
  }
  static constexpr int kPad = 8;
  std::vector<int> k;               // layer index
  std::vector<float> d, dis, c, g;  // D, music term, and one bin's counts and g
};

Choice ChooseBeam(const StepContext& x, int id, const BeamLayer& beam, const BeamTransitions& d,
                  BeamScratch* s, std::int64_t* evaluated) {
  const Units& u = x.units;
  const int C = x.p.candidates;
  const int j = u.First(id);
  const int row = u.HistogramRow(id);
  const int n = x.prev.size();
  const int m = beam.size;
  // Who: the shared predecessors, then the states ending in j's nearest candidates that are not
  // among them (the candidate itself, and with beat multiples its second half and the
  // double-time pair ending in it).
  int count = 0;
  for (int t = 0; t < m; ++t, ++count) {
    s->k[count] = beam.k[t];
    s->d[count] = d.by_predecessor[std::size_t(u.Last(beam.id[t])) * C + j];
  }
  const int* near = d.nearest.data() + std::size_t(j) * d.width;
  const float* near_cost = d.nearest_cost.data() + std::size_t(j) * d.width;
  for (int w = 0; w < d.width; ++w) {
    const int c = near[w];
    const int ending[] = {c,
                          u.count > C && u.previous[c] >= 0
                              ? EncodeUnit(UnitKind::kDoubleTime, u.previous[c], C)
                              : -1,
                          u.count > C ? EncodeUnit(UnitKind::kHalfTimeSecond, c, C) : -1};
    for (const int e : ending) {
      if (e < 0) continue;
      const int k = beam.state[e];
      if (k < 0 || beam.shared[e]) continue;
      s->k[count] = k;
      s->d[count++] = near_cost[w];
    }
  }
  // Padding lanes compute a harmless value that is never read.
  const int padded = (count + BeamScratch::kPad - 1) / BeamScratch::kPad * BeamScratch::kPad;
  if (x.music) {
    float* dis = s->dis.data();
    for (int t = 0; t < m; ++t) dis[t] = beam.g_sum[t];
    for (int t = m; t < count; ++t) dis[t] = x.terms.g_sum[s->k[t]];
    std::fill(dis + count, dis + padded, 0.0f);
    std::fill(s->c.begin() + count, s->c.begin() + padded, 1.0f);
    std::fill(s->g.begin() + count, s->g.begin() + padded, 0.0f);
    for (int e = x.hist.offsets[row]; e < x.hist.offsets[row + 1]; ++e) {
      const int b = x.hist.bins[e];
      std::copy_n(beam.counts.begin() + std::ptrdiff_t(b) * m, m, s->c.begin());
      std::copy_n(beam.g.begin() + std::ptrdiff_t(b) * m, m, s->g.begin());
      for (int t = m; t < count; ++t) {
        s->c[t] = x.prev.counts[std::size_t(b) * n + s->k[t]];
        s->g[t] = x.terms.g[std::size_t(b) * n + s->k[t]];
      }
      AddSuccessorBin(s->c.data(), s->g.data(), x.hist.fractions[e] * x.length, x.m.q[b],
                      x.m.log_zq[b], x.m.z_inverse, padded, dis);
    }
    *evaluated += count;
  }
  Choice best;
  for (int t = 0; t < count; ++t) {
    const int k = s->k[t];
    const double total =
        x.prev.cost[k] + double(s->d[t]) + (x.music ? double(x.lambda) * double(s->dis[t]) : 0.0);
    if (Better(total, k, best)) best = {total, k};
  }
  return best;
}

// Throws unless `path` is a sequence of units the recursion allows.
void CheckPath(const DpProblem& p, const Units& u, const std::vector<int>& path) {
  Require(static_cast<int>(path.size()) == p.steps, ErrorKind::kInvalidInput,
          "dp: path length differs from the number of input segments");
  const int C = p.candidates;
  for (int i = 0; i < p.steps; ++i) {
    const int id = path[i];
    Require(id >= 0 && id < u.count, ErrorKind::kInvalidInput, "dp: path holds a bad state");
    const UnitKind kind = u.Kind(id);
    const int j = u.First(id);
    const bool after_first_half = i > 0 && u.Kind(path[i - 1]) == UnitKind::kHalfTimeFirst;
    Require(after_first_half == (kind == UnitKind::kHalfTimeSecond) &&
                (kind != UnitKind::kHalfTimeSecond ||
                 path[i - 1] == EncodeUnit(UnitKind::kHalfTimeFirst, j, C)),
            ErrorKind::kInvalidInput, "dp: a half-time unit's halves are not together");
    Require(kind != UnitKind::kHalfTimeFirst || i + 1 < p.steps, ErrorKind::kInvalidInput,
            "dp: the path ends in the first half of a half-time unit");
    Require(kind != UnitKind::kDoubleTime || u.next[j] >= 0, ErrorKind::kInvalidInput,
            "dp: a double-time unit whose candidate has no continuation");
  }
}

// Cumulative cost after each step of `path`, straight from the definition, in double.
std::vector<double> CumulativePathCosts(const DpProblem& p, const DpSettings& settings,
                                        const Units& u, const std::vector<int>& path) {
  const int C = p.candidates, K = p.bins;
  std::vector<double> out(p.steps);
  std::vector<double> counts(K, 0.0), h(K);
  double cost = 0.0, total = 0.0;
  for (int i = 0; i < p.steps; ++i) {
    const int id = path[i];
    const int j = u.First(id);
    if (u.Kind(id) != UnitKind::kHalfTimeSecond) {
      cost += i == 0 ? (p.initial_costs ? p.initial_costs[j] : 0.0)
                     : p.transitions[std::size_t(j) * C + u.Last(path[i - 1])];
    }
    std::fill(h.begin(), h.end(), 0.0);
    for (const int c : {j, u.Kind(id) == UnitKind::kDoubleTime ? u.next[j] : -1}) {
      if (c < 0) continue;
      for (int b = 0; b < K; ++b) h[b] += p.candidate_histograms[std::size_t(c) * K + b];
    }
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
    cost += StretchCost(settings, UnitStretch(p, u, id, i));
    out[i] = cost;
  }
  return out;
}

void WarnRelaxedSteps(const DpSettings& settings, const std::vector<int>& relaxed_steps) {
  if (relaxed_steps.empty()) return;
  log::Warn("dp: " + std::to_string(relaxed_steps.size()) +
            " input segment(s) fit no candidate within stretch [" +
            std::to_string(settings.min_stretch) + ", " + std::to_string(settings.max_stretch) +
            "]; using the least-stretched candidates there");
}

// What every step of one solve reads.
struct SolveInputs {
  const DpProblem& p;
  const DpSettings& settings;
  const Units& units;
  const SparseHistograms& hist;
  const BeamTransitions& beam_transitions;
};

// Step 0 follows a virtual state: empty histogram, zero cost, D = the initial-pose term.
Layer InitialLayer(int bins, float eps) {
  Layer layer;
  layer.ids = {-1};
  layer.last = {-1};
  layer.followable = {1};
  layer.cost = {0.0};
  layer.counts.assign(bins, eps);
  return layer;
}

// Stores state s (unit `id`) of step i, reached from `best`: its cost, what a successor reads of
// it, its back pointer, and its cumulative counts (its predecessor's plus its own histogram).
void RecordState(const SolveInputs& in, const StepContext& step, int i, int s, int id,
                 const Choice& best, Layer* next, std::vector<int>* back) {
  const Units& units = in.units;
  const Layer& prev = step.prev;
  const int K = in.p.bins, n_prev = prev.size(), n_next = next->size();
  next->cost[s] = best.cost + StretchCost(in.settings, UnitStretch(in.p, units, id, i));
  next->last[s] = units.Last(id);
  next->followable[s] = units.Followable(id);
  (*back)[std::size_t(i) * units.count + id] = prev.ids[best.k];
  for (int b = 0; b < K; ++b) {
    next->counts[std::size_t(b) * n_next + s] = prev.counts[std::size_t(b) * n_prev + best.k];
  }
  const int row = units.HistogramRow(id);
  for (int e = in.hist.offsets[row]; e < in.hist.offsets[row + 1]; ++e) {
    next->counts[std::size_t(in.hist.bins[e]) * n_next + s] += in.hist.fractions[e] * step.length;
  }
}

// The layer of step i (states `next_ids`) from the layer before it: each state's best
// predecessor, exact or by the beam. total_length: input frames up to and including step i.
Layer NextLayer(const SolveInputs& in, const Layer& prev, const std::vector<int>& next_ids, int i,
                double total_length, std::vector<int>* back, std::atomic<std::int64_t>* evaluated) {
  const DpProblem& p = in.p;
  const DpSettings& settings = in.settings;
  const int K = p.bins, U = in.units.count;
  const int n_prev = prev.size();
  const int n_next = static_cast<int>(next_ids.size());
  const bool music = settings.lambda > 0.0;
  StepContext step{p,
                   in.units,
                   prev,
                   in.hist,
                   MakeMusicTerm(p, settings, i, total_length),
                   {},
                   static_cast<float>(p.input_lengths[i]),
                   music,
                   static_cast<float>(settings.lambda)};
  if (music) step.terms = MakeLayerTerms(prev, step.m, K, settings.grain);
  // Step 0 has the one virtual predecessor; a beam as wide as the layer is the exact mode.
  const bool exact = settings.beam == 0 || settings.beam >= n_prev || prev.ids[0] < 0;
  const BeamLayer beam_layer =
      exact ? BeamLayer{}
            : MakeBeamLayer(prev, step.terms, music, step.lambda, U, K, settings.beam);
  // States ending in one candidate: the candidate, and with multiples two more (ChooseBeam).
  const int endings = U > p.candidates ? 3 : 1;

  Layer next;
  next.ids = next_ids;
  next.last.resize(n_next);
  next.followable.resize(n_next);
  next.cost.assign(n_next, kInfinity);
  next.counts.assign(std::size_t(K) * n_next, 0.0f);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, n_next, settings.grain),
      [&](const tbb::blocked_range<int>& range) {
        std::vector<float> scratch(exact ? n_prev : 0);
        BeamScratch beam_scratch(exact ? 0 : settings.beam, in.beam_transitions.width * endings);
        std::int64_t local_evaluated = 0;
        for (int s = range.begin(); s < range.end(); ++s) {
          const int id = next_ids[s];
          Choice best;
          if (in.units.Kind(id) == UnitKind::kHalfTimeSecond) {
            best = ChooseSecondHalf(step, id);
          } else if (exact) {
            best = ChooseExact(step, id, &scratch, &local_evaluated);
          } else {
            best = ChooseBeam(step, id, beam_layer, in.beam_transitions, &beam_scratch,
                              &local_evaluated);
          }
          RecordState(in, step, i, s, id, best, &next, back);
        }
        *evaluated += local_evaluated;
      },
      tbb::simple_partitioner());
  return next;
}

// The cheapest final state of `last` (lowest unit on ties; no first half can end), then the back
// pointers from it: the solution's cost and path.
void Backtrack(const Layer& last, const std::vector<int>& back, int steps, int units,
               DpSolution* solution) {
  int best_state = -1;
  for (int s = 0; s < last.size(); ++s) {
    if (!last.followable[s]) continue;
    if (best_state < 0 || last.cost[s] < last.cost[best_state]) best_state = s;
  }
  solution->cost = last.cost[best_state];
  solution->path.assign(steps, -1);
  int id = last.ids[best_state];
  for (int i = steps - 1; i >= 0; --i) {
    solution->path[i] = id;
    id = back[std::size_t(i) * units + id];
  }
}

}  // namespace

void DpSettings::Validate() const {
  Require(std::isfinite(lambda) && lambda >= 0, ErrorKind::kUsage, "dp: lambda must be >= 0");
  Require(beam >= 0, ErrorKind::kUsage, "dp: beam must be >= 0 (0 = exact)");
  Require(nearest >= -1, ErrorKind::kUsage, "dp: nearest must be >= 0 (or -1: max(4, beam / 3))");
  Require(min_stretch > 0 && min_stretch <= 1 && max_stretch >= 1 && std::isfinite(max_stretch),
          ErrorKind::kUsage, "dp: stretch limits must satisfy 0 < min <= 1 <= max");
  Require(pdf_epsilon > 0 && std::isfinite(pdf_epsilon), ErrorKind::kUsage,
          "dp: pdf_epsilon must be > 0");
  Require(grain >= 1, ErrorKind::kUsage, "dp: grain must be >= 1");
  Require(std::isfinite(stretch_weight) && stretch_weight >= 0, ErrorKind::kUsage,
          "--stretch-weight must be >= 0");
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
    if (continuation &&
        (continuation[j] < -1 || continuation[j] >= candidates || continuation[j] == j)) {
      fail("candidate " + std::to_string(j) + " has a bad continuation");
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
  const Units units = MakeUnits(p, settings);
  const SparseHistograms hist = MakeSparse(p, units);

  DpSolution solution;
  const std::vector<std::vector<int>> allowed =
      AllowedStates(p, settings, units, &solution.relaxed_steps);
  WarnRelaxedSteps(settings, solution.relaxed_steps);

  const int nearest =
      settings.nearest >= 0 ? settings.nearest : std::max(4, settings.beam / kNearestDivisor);
  const BeamTransitions beam_transitions = settings.beam > 0 && settings.beam < units.count
                                               ? MakeBeamTransitions(p, nearest, settings.grain)
                                               : BeamTransitions{};
  const SolveInputs in{p, settings, units, hist, beam_transitions};

  // back[i * U + id]: the state before `id` on its best path at step i.
  std::vector<int> back(std::size_t(p.steps) * units.count, -1);
  std::atomic<std::int64_t> evaluated{0};
  Layer prev = InitialLayer(p.bins, static_cast<float>(settings.pdf_epsilon));
  double total_length = 0.0;
  for (int i = 0; i < p.steps; ++i) {
    total_length += p.input_lengths[i];
    prev = NextLayer(in, prev, allowed[i], i, total_length, &back, &evaluated);
  }

  Backtrack(prev, back, p.steps, units.count, &solution);
  solution.evaluated = evaluated.load();
  solution.step_costs = CumulativePathCosts(p, settings, units, solution.path);
  return solution;
}

double EvaluatePathCost(const DpProblem& p, const DpSettings& settings,
                        const std::vector<int>& path) {
  settings.Validate();
  p.Validate();
  const Units units = MakeUnits(p, settings);
  CheckPath(p, units, path);
  return CumulativePathCosts(p, settings, units, path).back();
}

}  // namespace choreo::search
