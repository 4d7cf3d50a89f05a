#include "eval/evaluation_run.h"

#include <filesystem>

#include "core/error.h"
#include "eval/music_match.h"

namespace choreo::eval {
namespace {
using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// The report as JSON.

json Optional(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

json FidJson(const std::optional<metrics::FidResult>& fid) {
  if (!fid) return nullptr;
  return {{"fid", fid->fid},
          {"mean_term", fid->mean_term},
          {"trace_gen", fid->trace_gen},
          {"trace_gt", fid->trace_gt},
          {"trace_sqrt", fid->trace_sqrt},
          {"diagonal_offset", fid->offset_used},
          {"retried", fid->retried}};
}

json SetJson(const metrics::SetScores& set, const EntrySource& source) {
  json motions = json::array();
  for (std::size_t i = 0; i < set.motions.size(); ++i) {
    const metrics::MotionScores& s = set.motions[i];
    const MotionEntry& e = source.entry(int(i));
    json junctions = json::array();
    for (const metrics::JunctionScore& j : s.junctions) {
      junctions.push_back({{"frame", j.frame},
                           {"transition", j.transition},
                           {"jump", j.jump},
                           {"jerk", j.jerk},
                           {"jump_rank", j.jump_rank},
                           {"jerk_rank", j.jerk_rank}});
    }
    json m = {{"name", s.name},
              {"frames", s.frames},
              {"feature_frames", s.feature_frames},
              {"music", e.database ? json("stored beats of " + e.database->folder)
                                   : (e.music.empty() ? json(nullptr) : json(e.music))},
              {"music_beats", s.music_beats},
              {"kinematic_beats", s.kinematic_beats},
              {"beat_align", Optional(s.beat_align)},
              {"pfc", s.pfc},
              {"kinetic", std::vector<double>(s.kinetic.begin(), s.kinetic.end())},
              {"geometric", std::vector<double>(s.geometric.begin(), s.geometric.end())}};
    if (!e.provenance.empty()) {
      m["provenance"] = e.provenance;
      m["junctions"] = junctions;
    }
    motions.push_back(std::move(m));
  }
  return {{"count", set.motions.size()},
          {"beat_align", Optional(set.beat_align)},
          {"beat_align_count", set.beat_align_count},
          {"pfc", set.pfc},
          {"motions", motions}};
}

json SeamsJson(const std::optional<metrics::SeamSummary>& seams) {
  if (!seams) return nullptr;
  const metrics::SeamSummary& s = *seams;
  return {{"junctions", s.junctions},
          {"transitions", s.transitions},
          {"transition_share", s.transition_share},
          {"jump_median", s.jump_median},
          {"jump_max", s.jump_max},
          {"jerk_median", s.jerk_median},
          {"jerk_max", s.jerk_max},
          {"reference_jump_median", s.reference_jump_median},
          {"reference_jump_outlier", s.reference_jump_outlier},
          {"reference_jerk_median", s.reference_jerk_median},
          {"reference_jerk_outlier", s.reference_jerk_outlier},
          {"jump_outlier_share", s.jump_outlier_share},
          {"jerk_outlier_share", s.jerk_outlier_share},
          {"outlier_percentile", s.outlier_percentile},
          {"units", {{"jump", "m/frame"}, {"jerk", "m/s^3"}}}};
}

json ReportJsonOf(const metrics::EvaluationReport& r, const EvaluationRequest& options,
                  const EntrySource& pred, const EntrySource& gt) {
  const metrics::EvaluationSettings& s = r.settings;
  const metrics::KineticSettings kinetic = s.Kinetic();
  json settings = {
      {"mode", metrics::ToString(s.mode)},
      {"crop_frames", s.crop_frames},
      {"zero_start", s.zero_start},
      {"fps", s.fps},
      {"kinetic",
       {{"frame_time", 1.0 / kinetic.fps},
        {"sliding_window", kinetic.sliding_window},
        {"acceleration", kinetic.acceleration == metrics::AccelerationFormula::kPublished
                             ? "published: v1 = p[m] - p[m-1]/dt"
                             : "corrected: v1 = (p[m] - p[m-1])/dt"}}},
      {"geometric", {{"time_per_frame", 1.0 / s.geometric.velocity_fps}}},
      {"kinematic_beats",
       {{"sigma", s.kinematic_beats.sigma}, {"truncate", s.kinematic_beats.truncate}}},
      {"beat_align",
       {{"sigma_frames", s.beat_align.sigma_frames},
        {"direction", s.beat_align.direction == metrics::BeatAlignDirection::kMusicToDance
                          ? "music_to_dance (Bailando)"
                          : "dance_to_music (FACT)"},
        {"music_beats", "choreo beat tracker (librosa 0.10.2 beat_track, start_bpm 120)"}}},
      {"pfc", {{"evaluation_fps", s.pfc.evaluation_fps}}},
      {"fid", {{"retry_offset", s.fid.retry_offset}, {"diagonal_offset", s.fid.diagonal_offset}}},
      {"seams", {{"outlier_percentile", s.seams.outlier_percentile}}},
      {"music_dir", options.music_dir.empty() ? json(nullptr) : json(options.music_dir)},
      {"pred_paths", options.pred},
      {"gt_paths", options.gt},
  };
  return {{"mode", metrics::ToString(s.mode)},
          {"mode_description", metrics::DescribeMode(s.mode)},
          {"fid_k", r.fid_k ? json(r.fid_k->fid) : json(nullptr)},
          {"fid_g", r.fid_g ? json(r.fid_g->fid) : json(nullptr)},
          {"dist_k", Optional(r.dist_k)},
          {"dist_g", Optional(r.dist_g)},
          {"dist_k_gt", r.dist_k_gt},
          {"dist_g_gt", r.dist_g_gt},
          {"beat_align", Optional(r.pred.beat_align)},
          {"beat_align_gt", Optional(r.gt.beat_align)},
          {"pfc", r.pred.pfc},
          {"pfc_gt", r.gt.pfc},
          {"seams", SeamsJson(r.seams)},
          {"fid_k_details", FidJson(r.fid_k)},
          {"fid_g_details", FidJson(r.fid_g)},
          {"zero_std_dims_k", r.zero_std_dims_k},
          {"zero_std_dims_g", r.zero_std_dims_g},
          {"settings", settings},
          {"pred", SetJson(r.pred, pred)},
          {"gt", SetJson(r.gt, gt)},
          {"notes", r.notes}};
}

}  // namespace

PreparedSet PrepareSet(std::vector<MotionEntry> entries, const std::string& music_dir) {
  PreparedSet set;
  set.provenance.resize(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    MotionEntry& e = entries[i];
    if (!e.provenance.empty()) set.provenance[i] = ReadDanceProvenance(e.provenance);
    e.music = MatchMusic(e, e.provenance.empty() ? nullptr : &set.provenance[i], music_dir);
  }
  set.entries = std::move(entries);
  return set;
}

void ValidateRequest(const EvaluationRequest& request) {
  request.settings.Validate();
  if (!request.music_dir.empty()) {
    std::error_code ec;
    Require(std::filesystem::is_directory(request.music_dir, ec), ErrorKind::kNotFound,
            request.music_dir + ": --music folder not found");
  }
}

EvaluationRun RunEvaluation(const EvaluationRequest& request, ProgressSink& progress) {
  ValidateRequest(request);
  std::vector<std::string> notes;
  std::vector<MotionEntry> pred_entries = ExpandPaths(request.pred, "--pred", notes);
  std::vector<MotionEntry> gt_entries = ExpandPaths(request.gt, "--gt", notes);
  PreparedSet pred = PrepareSet(std::move(pred_entries), request.music_dir);
  PreparedSet gt = PrepareSet(std::move(gt_entries), request.music_dir);

  std::vector<std::string> songs;
  for (const PreparedSet* set : {&pred, &gt}) {
    for (const MotionEntry& e : set->entries) {
      if (!e.music.empty()) songs.push_back(e.music);
    }
  }
  const std::map<std::string, std::vector<int>> beats = BeatsOfSongs(songs, progress);
  EvaluationRun run;
  run.pred =
      std::make_unique<EntrySource>(std::move(pred.entries), std::move(pred.provenance), beats);
  run.gt = std::make_unique<EntrySource>(std::move(gt.entries), std::move(gt.provenance), beats);
  run.report = metrics::Evaluate(*run.pred, *run.gt, request.settings, &progress);
  run.report.notes.insert(run.report.notes.begin(), notes.begin(), notes.end());
  if (request.music_dir.empty() && (!run.report.pred.beat_align || !run.report.gt.beat_align)) {
    run.report.notes.push_back("give --music DIR to score BeatAlign of motion files (see --help)");
  }
  return run;
}

json ReportJson(const EvaluationRun& run, const EvaluationRequest& request) {
  return ReportJsonOf(run.report, request, *run.pred, *run.gt);
}

}  // namespace choreo::eval
