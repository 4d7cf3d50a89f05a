// The realism report: how the dances of `choreo synth` move next to real motion
// capture. Synthetic side: one dance per song of an AIST++-sized corpus plan (song i's dance
// number i mod dances-per-song, so sBM and sFM alternate), synthesised in memory with the song's
// true beats. Real side: every motion file of a folder (default ../shared/data/motions/aistpp),
// read with storage's readers. Both go through FK (core/motion) and core/metrics: joint-group
// speed distributions, floor travel, pelvis-height deviation, foot-contact share, PFC and the
// kinetic and geometric feature means. Used by `bench_synth --realism` and `choreo bench`.
//
// The style-matched comparison (the one the realism targets of docs/synth.md are judged on): the
// real folder's sequences are grouped by genre x situation (gBR_sBM, gJS_sFM, ... from their AIST++
// names), and the synthetic side draws dances of the same genre and situation from the plan, as
// many per group as give it the real group's share of frames, so that a folder of break basics is
// compared with synthetic break basics rather than with all ten styles.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "core/metrics/geometric_features.h"
#include "core/metrics/kinetic_features.h"
#include "core/metrics/motion_statistics.h"
#include "synth/corpus_plan.h"

namespace choreo::synth {

struct RealismSettings {
  std::string real_folder;  // motion files (.pkl, .npz, .bvh, .h5); not searched recursively
  synth::CorpusPlanSettings plan = {60, 23, 13.0, 7};  // the corpus
};

struct RealismSide {
  metrics::MotionStatistics statistics;
  double pfc = 0.0;                             // mean over clips (EDGE)
  metrics::KineticFeatureVector kinetic{};      // mean over clips
  metrics::GeometricFeatureVector geometric{};  // mean over clips
};

// One genre x situation ("gBR_sBM") or one genre ("gBR", when the folder has it in more than one
// situation) of the style-matched comparison.
struct RealismGroup {
  std::string label;
  int real_clips = 0, synthetic_clips = 0;
  double real_share = 0.0, synthetic_share = 0.0;  // of the matched side's frames
  metrics::MotionStatistics synthetic, real;
};

struct RealismReport {
  RealismSide synthetic, real;                  // pooled: every style against the whole folder
  RealismSide matched_synthetic, matched_real;  // style-matched (real: the files with AIST++ names)
  std::vector<RealismGroup> groups;             // genre x situation groups, then genres
  int unnamed_real = 0;  // real files without an AIST++ name: left out of the matched side
};

// How one comparison stands against the realism targets (docs/synth.md): every joint group's mean
// and p50 speed within +-25% of the real ones and its p99 within +-30%; floor travel and the
// pelvis height's deviation within +-30%; PFC no higher than the real motions'.
struct RealismTargets {
  int speeds_met = 0, speeds = 0;
  bool travel = false, height = false, pfc = false;
};
RealismTargets JudgeRealism(const RealismSide& synthetic, const RealismSide& real);

// Throws Error(kNotFound) if the folder does not exist or holds no motion file; a file that
// cannot be read throws as storage::ReadMotion does (naming it).
RealismReport MeasureRealism(const RealismSettings& settings);

// The style-matched tables (speeds, floor, contact, PFC, features; then per group), then the
// same tables pooled; `brief` leaves out the 32 geometric features.
void PrintRealismReport(const RealismReport& report, std::FILE* out, bool brief = false);

// The real AIST++ motions of the shared data folder `shared`: shared/data/motions/aistpp.
std::string RealMotionFolder(const std::string& shared);

// `choreo bench`'s realism section: the brief report against `real_folder` (a 20-song plan when
// `quick`), or one line saying why it is skipped when there are no real motions there.
void PrintRealismSection(const std::string& real_folder, bool quick, std::FILE* out);

}  // namespace choreo::synth
