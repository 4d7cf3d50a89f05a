// `choreo bench --quality` (docs/eval.md "The quality benchmark"): how good the dances
// are, not how fast they are made. On a database (by default one built from the AIST++-sized
// synthetic corpus, train split), it generates dances in-process (search::Generator) with random
// initial poses for two sets of songs, the corpus's held-out test-split songs and a folder of
// real songs, with the default method and with the paper's (search::PaperSettings), and scores
// every set against the database's dances (eval/, core/metrics) in both metric modes. Two
// reference sets frame the numbers: the floor (the held-out ground-truth dances, which a
// generator can at best match) and a control (those dances cut into half-second blocks and
// shuffled, which every metric must find worse).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.h"

namespace choreo::bench {

struct QualitySettings {
  std::string workdir = "choreo-bench";  // the synthetic corpus and database go in WORKDIR/quality
  bool quick = false;                    // a small corpus and sets of 12 dances (for tests)
  std::string database;     // "" = build the synthetic corpus and index its train split
  std::string corpus;       // AIST++-layout corpus of the test split; "" = the database's corpus
  std::string songs;        // folder of real songs; "" = DefaultSongsFolder()
  int dances_per_set = 50;  // about; FID shrinks as its sample grows, so every set has as many

  void Validate() const;  // Error(kUsage)
};

// CHOREO_SHARED/data/music, else ../shared/data/music beside the source tree; "" if neither is
// a folder.
std::string DefaultSongsFolder();

// The audio files of `folder` in name order, without click tracks (stems starting "click").
// Error(kNotFound) naming `option` when the folder is missing, kInvalidInput when it has none.
std::vector<std::string> SongsIn(const std::string& folder, const char* option);

// One song's dances in a generated set: which piece it retrieved and how its dances move, so
// that a set's figures can be traced to the songs (and the styles they retrieve) behind them.
struct SongFigures {
  std::string song;              // file stem
  double tempo_bpm = 0.0;        // from the median interval of the beats the generation used
  std::string music;             // the piece whose dances fill most of its frames ("mKR4")
  double music_tempo_bpm = 0.0;  // that piece's tempo as the database recorded it (0: none)
  int dances = 0;
  double speed_ratio = 0.0, source_speed_ratio = 0.0, hand_p99_ratio = 0.0;  // over the database's
  std::optional<double> beat_align;                                          // mean over the dances
  double pfc = 0.0;                                                          // mean over the dances
  double half_time_share = 0.0, double_time_share = 0.0;                     // of beat intervals
};

// One column of the table: a set of dances scored against the database's.
struct QualityColumn {
  std::string set;     // "test-split" (songs), "real songs", "held-out", "shuffled"
  std::string method;  // "default", "paper"; "(floor)", "(control)" for the reference sets
  int songs = 0, dances = 0;
  std::optional<double> fid_k_corrected, fid_k_published, fid_g, dist_k, dist_g;
  std::optional<double> beat_align;
  double pfc = 0.0;
  double speed_ratio = 0.0, hand_p99_ratio = 0.0;  // over the database's
  // Generated sets: speed_ratio in two factors, which dances were chosen (their segments' speed
  // as danced, over the database's) and how they were played (the dance's speed over that).
  std::optional<double> source_speed_ratio, speed_over_sources;
  double pelvis_max_distance = 0.0, pelvis_median_distance = 0.0;
  // Generated sets only (from the synthesis, not re-parsed files):
  std::optional<double> stretch_in_range, median_stretch;  // stretch = output / source frames
  // Sets with junctions (generated and the control):
  std::optional<int> junctions;
  std::optional<double> transition_share, jump_outlier_share, jerk_outlier_share;
  double generation_seconds = 0.0;    // wall, generated sets
  std::vector<SongFigures> per_song;  // generated sets, in song order
};

// The database's own dances, what the ratios and outlier shares are measured against.
struct DatabaseFigures {
  std::string folder;
  int dances = 0;
  double dist_k = 0.0, dist_g = 0.0, pfc = 0.0;  // Dist_k in corrected mode
  std::optional<double> beat_align;
  double mean_joint_speed = 0.0, hand_p99_speed = 0.0, pelvis_max_distance = 0.0;
  double jump_p99 = 0.0, jerk_p99 = 0.0;  // of every frame (m/frame, m/s^3)
};

// What the run used, so that a result says how to reproduce it.
struct QualityInputs {
  std::string corpus;        // whose test split was held out
  std::string songs_folder;  // the real songs
  bool quick = false;
  int dances_per_set = 0;                                  // the target; each set has about as many
  int test_dances_per_song = 0, real_dances_per_song = 0;  // seeds 1..K per song
};

struct QualityResult {
  QualityInputs inputs;
  DatabaseFigures database;
  std::vector<QualityColumn> columns;
  std::vector<std::string> notes;  // the suite's, then the evaluations' (each text once)
  double seconds = 0.0;            // wall time of the whole suite
};

// Throws Error naming the file or option for a missing database, corpus split or song folder.
QualityResult RunQualitySuite(const QualitySettings& settings, ProgressSink& progress);

}  // namespace choreo::bench
