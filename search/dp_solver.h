// DP solver for Eq. 12 (docs/architecture.md, Generation step 3): one candidate segment per input
// segment.
//
//   cost_0(j) = D_init(j) + lambda Dis(P_0(j), Q_0)
//   cost_i(j) = min_k [cost_{i-1}(k) + D(k, j) + lambda Dis(P_{i-1}(k) + a_i(j), Q_i)]
//
// where D(k, j) = D_pose(last pose of k, first pose of j) (0 for consecutive source segments),
// a_i(j) is candidate j's label histogram scaled to the length of input segment i, P_{i-1}(k) is
// the cumulative histogram along k's best path (path dependent: it is carried with each state),
// Q_i = Q(0..i) is the input's cumulative label PDF, and Dis is the symmetric KL (Eq. 1) after
// the same additive smoothing the PDFs get. Candidates whose stretch L_in / L_src falls outside
// [min_stretch, max_stretch] are excluded for that input segment.
//
// Exact mode evaluates every predecessor, the music term vectorised over them (structure of
// arrays, omp simd, AVX2 clones). Beam mode evaluates, for each state j, the B states of the
// previous layer with the smallest cost + lambda * (the part of the music term that does not
// depend on j), shared by every j, plus j's own max(4, B/3) nearest predecessors by D (its
// source predecessor, at D = 0, first): O(B) per state instead of O(C). The design words the beam
// as "the B cheapest by cost + D_pose"; ranking by that alone missed the exact path cost by up
// to 3% at B = 8 on the random instances of the tests (the music term varies across predecessors
// more than D does), and selecting per state costs a selection over C per state. With the
// default B = 24 beam mode matched exact on every test instance and on the bench's real songs.
// Both modes break ties towards the lower candidate index and compute each state independently
// of the others, so the result is byte-identical at any thread count.
//
// Beat multiples (docs/architecture.md, "Beyond the paper", off in the paper's method): a state is
// a unit, one of
//   single      candidate j over input segment i (the paper's only kind);
//   double time j and the candidate continuing it in its source over input segment i;
//   half time   j over input segments i and i + 1, as two states: its first half at step i
//               (followed only by its second half) and its second half at step i + 1 (whose only
//               predecessor is the first half, at D = 0).
// A multiple is a state only where it plays its candidate nearer its own speed (|log stretch|)
// than the candidate alone over the input segment would. Each step still adds its own music term
// (Eq. 12 per song beat): a half-time unit adds j's histogram scaled to each of its two input
// segments. The stretch of a unit is its input frames over its source frames. The stretch cost w_s
// |log stretch| is added at every step a unit covers. With beat multiples off and w_s = 0 the
// recursion is the paper's, bit for bit.
#pragma once

#include <cstdint>
#include <vector>

namespace choreo::search {

// The kinds of DP state; a state's id is kind * C + j (j: its first candidate), so without beat
// multiples the ids are the candidates.
enum class UnitKind { kSingle = 0, kDoubleTime = 1, kHalfTimeFirst = 2, kHalfTimeSecond = 3 };
inline constexpr int kUnitKinds = 4;

struct Unit {
  UnitKind kind = UnitKind::kSingle;
  int candidate = 0;  // the first candidate (a double-time unit's second is its continuation)
};
inline Unit DecodeUnit(int id, int candidates) {
  return {static_cast<UnitKind>(id / candidates), id % candidates};
}
inline int EncodeUnit(UnitKind kind, int candidate, int candidates) {
  return static_cast<int>(kind) * candidates + candidate;
}

inline constexpr double kDefaultStretchWeight = 0.1;

struct DpSettings {
  double lambda = 1.0;       // weight of the music term against the pose term, >= 0
  int beam = 24;             // beam mode: B shared predecessors; 0 = exact (every predecessor)
  int nearest = -1;          // beam mode: each state's own nearest predecessors; -1: max(4, B/3)
  double min_stretch = 0.5;  // allowed L_in / L_src, 0 < min <= 1 <= max
  double max_stretch = 2.0;
  double pdf_epsilon = 1e-3;   // additive smoothing per bin (the database's), > 0
  int grain = 32;              // states per parallel task, >= 1 (any value gives the same result)
  bool beat_multiples = true;  // half-time and double-time units (off: the paper's recursion)
  bool half_time = true;       // with beat multiples: also half-time units
  double stretch_weight = kDefaultStretchWeight;  // w_s of w_s |log stretch| per step, >= 0

  void Validate() const;  // Error(kUsage) naming the setting
};

// The instance, as spans (the job style): the solver copies nothing it does not change.
struct DpProblem {
  int steps = 0;                                // M input segments, >= 1
  int candidates = 0;                           // C, >= 1
  int bins = 0;                                 // K label clusters, >= 1
  const int* input_lengths = nullptr;           // M: frames of each input segment (beat to beat)
  const float* input_pdfs = nullptr;            // M x K: Q(0..i), smoothed, each row sums to 1
  const int* candidate_lengths = nullptr;       // C: frames of each candidate (first to last)
  const float* candidate_histograms = nullptr;  // C x K: label counts
  // C x C, row-major by successor: transitions[j * C + k] = D(k -> j), the cost of candidate j
  // following candidate k (0 where j continues k in its source dance).
  const float* transitions = nullptr;
  const float* initial_costs = nullptr;  // C: D_pose(initial pose, first pose of j), or null
  // C: the candidate that continues j in its source dance (j + 1 then, with D(j -> j+1) = 0), or
  // -1; null: none does (no double-time units).
  const int* continuation = nullptr;

  // Throws Error(kInvalidInput) for missing arrays, non-positive lengths, negative or
  // non-finite costs or histograms, or a candidate with an empty histogram.
  void Validate() const;
};

struct DpSolution {
  // M: the state chosen at each input segment, a unit id (DecodeUnit); without beat multiples
  // the candidate itself.
  std::vector<int> path;
  double cost = 0.0;               // total path cost, Eq. 12 summed over all steps
  std::vector<double> step_costs;  // M: cumulative cost after each step
  // Input segments where no candidate fitted the stretch limits, so the least-stretched ones
  // were allowed (see DpSettings); empty normally.
  std::vector<int> relaxed_steps;
  std::int64_t evaluated = 0;  // (k, j) transitions whose music term was computed
};

// Solves the instance. Uses TBB over states (nested inside any outer TBB work).
DpSolution SolveDp(const DpProblem& problem, const DpSettings& settings);

// Recomputes the cost of `path` (unit ids) from the definition (no DP): for tests and for
// reporting. Throws Error(kInvalidInput) for a path the units do not allow (a half-time half
// without its other half, a double-time unit without a continuation).
double EvaluatePathCost(const DpProblem& problem, const DpSettings& settings,
                        const std::vector<int>& path);

}  // namespace choreo::search
