// Generation of one dance for one song (docs/architecture.md, Generation): song analysis with the
// stored codebook, retrieval of the n closest music pieces, the candidate pool, the pose-alignment
// kernel, the DP, and synthesis, each phase timed. A Generator holds what songs share (the
// database index, the retriever, a cache of track motion) and is used by `choreo generate`,
// `choreo batch` (concurrently: Generate is thread-safe) and `choreo bench`.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/audio/music_features.h"
#include "search/assembly.h"
#include "search/candidate_pool.h"
#include "search/dp_solver.h"
#include "search/retriever.h"
#include "search/song_analysis.h"
#include "storage/dance_database.h"

namespace choreo::search {

inline constexpr int kDefaultMusicPieces = 1;
inline constexpr double kDefaultTempoWeight = 1.0;
inline constexpr int kDefaultFittingCandidates = 200;
inline constexpr int kDefaultMaxMusic = 8;
// lambda of choreo's method: measured on real songs (docs/search.md), the music term at the
// paper's 1.0 made four in five junctions jumps, which the seams then had to hide.
inline constexpr double kDefaultLambda = 0.02;

inline DpSettings DefaultDpSettings() {
  DpSettings dp;
  dp.lambda = kDefaultLambda;
  return dp;
}

// A default-constructed GenerateSettings is choreo's method (docs/architecture.md, "Beyond the
// paper"): tempo-aware retrieval, beat multiples, the stretch cost, inertialized seams and the
// floor. PaperSettings() is the paper's.
struct GenerateSettings {
  int n_music = kDefaultMusicPieces;  // the fewest music pieces retrieved, >= 1
  // Retrieval ranks pieces by sym-KL + tempo_weight * d_t, d_t = min over m of
  // |log(m T_piece / T_song)| (T: median beat length; m in {1/2, 1, 2} with beat multiples, else
  // 1); 0 ranks by sym-KL alone.
  double tempo_weight = kDefaultTempoWeight;
  // Pieces are then taken in that order until at least this many of their segments fit the
  // song's median beat with a stretch in [0.8, 1.25] (with beat multiples: as one or two beats),
  // and at least n_music and at most max_music pieces; 0: exactly n_music pieces.
  int fitting_candidates = kDefaultFittingCandidates;
  int max_music = kDefaultMaxMusic;  // >= n_music
  // lambda, beam, stretch limits and cost, multiples (pdf_epsilon: the database's)
  DpSettings dp = DefaultDpSettings();
  AssemblySettings assembly;
  std::uint64_t seed = 0;  // the retriever's index and a random initial pose
  std::string init_pose;   // as the user gave it (FILE[:FRAME] or "random"); for the provenance

  void Validate() const;  // Error(kUsage) naming the option
};

// The paper's method exactly as choreo implemented it before its own defaults (for Table II
// comparisons).
GenerateSettings PaperSettings();

// Stretches within [kFitLow, kFitHigh] count as fitting (the pool sizing, and the quality
// benchmark's share of segments played near their own speed).
inline constexpr double kFitLow = 0.8;
inline constexpr double kFitHigh = 1.25;

// Seconds spent in each phase.
struct PhaseTimings {
  double analysis = 0.0;   // decode + features + labels (0 when features were given)
  double retrieval = 0.0;  // the n closest pieces and the candidate pool
  double kernel = 0.0;     // D_pose between every candidate pair
  double dp = 0.0;
  double synthesis = 0.0;
  double writing = 0.0;  // motion file and provenance (set by WriteGeneration)
  double Total() const { return analysis + retrieval + kernel + dp + synthesis + writing; }
};

struct Generation {
  SongAnalysis song;
  std::vector<Neighbor> music;            // retrieved pieces in rank order (distance: the sym-KL)
  std::vector<double> music_tempo_terms;  // d_t of each retrieved piece (0 without the term)
  CandidatePool pool;
  DpSolution solution;  // empty path when the song has fewer than two beats
  AssembledDance dance;
  PhaseTimings timings;               // wall-clock seconds
  PhaseTimings cpu_timings;           // CPU seconds of the process (all threads) in each phase
  std::vector<std::string> warnings;  // e.g. "no beats", relaxed stretch limits
};

// A --init-pose value FILE[:FRAME] split into the file and the frame (0 when not given).
struct InitPoseSpec {
  std::string file;
  long long frame = 0;
};
InitPoseSpec ParseInitPoseSpec(const std::string& spec);

class Generator {
 public:
  // Uses the database's retriever settings as given (kAuto: FLANN from 20000 pieces on).
  explicit Generator(std::shared_ptr<const storage::DatabaseIndex> index,
                     const RetrieverSettings& retriever = {});

  const storage::DatabaseIndex& index() const { return *index_; }
  const Retriever& retriever() const { return *retriever_; }
  TrackCache& tracks() const { return *tracks_; }
  double pdf_epsilon() const { return pdf_epsilon_; }
  // Median beat length (frames) of each music piece's dances, from its segments.
  const std::vector<double>& piece_beat_frames() const { return piece_beat_frames_; }

  // The dance for a song already analysed (features at the database's frame rate).
  Generation Generate(const audio::MusicFeatures& features, const GenerateSettings& settings,
                      const InitialPose* initial = nullptr) const;
  // Decodes and analyses `song_path` first (timed as the analysis phase). Errors name the file.
  Generation GenerateForFile(const std::string& song_path, const GenerateSettings& settings,
                             const InitialPose* initial = nullptr) const;

  // An initial pose from a motion file's frame (`spec` is FILE or FILE:FRAME), or, for
  // "random", the first pose of a database segment picked with `seed`. Errors name the file.
  InitialPose LoadInitialPose(const std::string& spec, std::uint64_t seed) const;

 private:
  std::shared_ptr<const storage::DatabaseIndex> index_;
  std::unique_ptr<Retriever> retriever_;
  std::unique_ptr<TrackCache> tracks_;
  double pdf_epsilon_ = 0.5;
  std::vector<double> piece_beat_frames_;

  // The pieces whose dances are candidates (docs/architecture.md, "Beyond the paper"'s ranking and
  // sizing).
  void RetrieveMusic(const SongAnalysis& song, const GenerateSettings& settings,
                     Generation* g) const;
};

// Writes the motion (format by extension, atomically) and its provenance JSON beside it
// (ProvenancePath); adds the time to generation->timings.writing. `compress`: gzip an .h5 motion.
void WriteGeneration(const std::string& output, const std::string& song_path,
                     const GenerateSettings& settings, Generation* generation,
                     const Generator& generator, bool compress = false);

}  // namespace choreo::search
