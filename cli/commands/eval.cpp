// choreo eval --pred PATH... --gt PATH... [--music DIR] [--mode published|corrected] [--crop N]
// [--json OUT]: FID_k, FID_g, Dist_k, Dist_g, BeatAlign, PFC and seam metrics of a predicted set
// of dances against a ground truth (docs/eval.md). The metrics are core/metrics/evaluation.h; this
// file finds the motions, matches their music, and prints.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/progress_bar.h"
#include "core/error.h"
#include "core/metrics/evaluation.h"
#include "core/motion/forward_kinematics.h"
#include "storage/audio_file.h"
#include "storage/dance_database.h"
#include "storage/database_schema.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"

namespace choreo::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EvalOptions {
  std::vector<std::string> pred;
  std::vector<std::string> gt;
  std::string music_dir;
  std::string mode = "published";
  int crop = 1200;
  std::string json_out;
};

// One motion to evaluate: a motion file, or a track of a choreo database.
struct MotionEntry {
  std::string name;      // in messages and the report: the file, or "DB:track"
  std::string sequence;  // the sequence name: file stem or track name
  std::string file;      // the motion file; empty for a database track
  std::shared_ptr<const storage::DatabaseIndex> database;
  int track = -1;
  std::string provenance;  // sidecar JSON of a generated dance, if there is one
  std::string music;       // the audio file its beats come from (empty: none / stored beats)
};

// ---------------------------------------------------------------------------------------------
// Finding the motions.

// The provenance JSON `choreo generate` writes beside its output (docs/search.md); the first of
// these names that exists.
std::string FindProvenance(const fs::path& motion_file) {
  const fs::path stem = motion_file.parent_path() / motion_file.stem();
  for (const fs::path& candidate :
       {fs::path(stem.string() + ".json"), fs::path(motion_file.string() + ".json"),
        fs::path(stem.string() + ".provenance.json")}) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  return {};
}

// AIST++'s ignore_list.txt (sequences with bad motion) in an AIST++ corpus folder: `dir` itself,
// or its parent when `dir` is the corpus's motions/ folder.
std::set<std::string> IgnoreList(const fs::path& dir) {
  std::set<std::string> names;
  for (const fs::path& candidate :
       {dir / "ignore_list.txt",
        dir.filename() == "motions" ? dir.parent_path() / "ignore_list.txt" : fs::path()}) {
    std::error_code ec;
    if (candidate.empty() || !fs::is_regular_file(candidate, ec)) continue;
    std::ifstream in(candidate);
    for (std::string line; std::getline(in, line);) {
      line.erase(std::remove_if(line.begin(), line.end(),
                                [](unsigned char c) { return std::isspace(c) != 0; }),
                 line.end());
      if (!line.empty()) names.insert(line);
    }
  }
  return names;
}

MotionEntry FileEntry(const fs::path& file) {
  MotionEntry e;
  e.name = file.string();
  e.sequence = file.stem().string();
  e.file = file.string();
  e.provenance = FindProvenance(file);
  return e;
}

void AddDatabase(const fs::path& dir, std::vector<MotionEntry>& out) {
  auto database =
      std::make_shared<const storage::DatabaseIndex>(storage::ReadDatabaseIndex(dir.string()));
  for (int t = 0; t < int(database->tracks.size()); ++t) {
    MotionEntry e;
    e.sequence = database->tracks[std::size_t(t)].name;
    e.name = dir.string() + ":" + e.sequence;
    e.database = database;
    e.track = t;
    out.push_back(std::move(e));
  }
}

// A PATH of --pred/--gt: a motion file, a folder of them (or an AIST++ corpus folder holding
// motions/), or a choreo database folder.
std::vector<MotionEntry> Expand(const std::vector<std::string>& paths, const char* option,
                                std::vector<std::string>& notes) {
  std::vector<MotionEntry> out;
  for (const std::string& path : paths) {
    std::error_code ec;
    const fs::path p(path);
    Require(fs::exists(p, ec), ErrorKind::kNotFound,
            path + ": no such file or folder (" + std::string(option) + ")");
    if (!fs::is_directory(p, ec)) {
      Require(storage::IsMotionFile(path), ErrorKind::kUsage,
              path + ": not a motion file (" + option +
                  " takes .pkl, .npz, .bvh or .h5 files, "
                  "folders of them, or a choreo database)");
      out.push_back(FileEntry(p));
      continue;
    }
    if (fs::is_regular_file(p / storage::schema::kManifestFile, ec)) {
      AddDatabase(p, out);
      continue;
    }
    fs::path dir = p;
    const auto motion_files = [](const fs::path& folder) {
      std::vector<fs::path> files;
      for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
        if (entry.is_regular_file() && storage::IsMotionFile(entry.path().string())) {
          files.push_back(entry.path());
        }
      }
      std::sort(files.begin(), files.end());
      return files;
    };
    std::vector<fs::path> files = motion_files(dir);
    if (files.empty() && fs::is_directory(dir / "motions", ec)) {
      dir /= "motions";  // an AIST++ corpus folder
      files = motion_files(dir);
    }
    Require(!files.empty(), ErrorKind::kInvalidInput,
            path + ": no motion files (.pkl, .npz, .bvh, .h5) in this folder (" + option + ")");
    const std::set<std::string> ignored = IgnoreList(dir);
    int skipped = 0;
    for (const fs::path& file : files) {
      if (ignored.count(file.stem().string())) {
        ++skipped;
        continue;
      }
      out.push_back(FileEntry(file));
    }
    if (skipped > 0) {
      notes.push_back(path + ": skipped " + std::to_string(skipped) +
                      " sequence(s) listed in ignore_list.txt");
    }
  }
  Require(!out.empty(), ErrorKind::kInvalidInput, std::string(option) + ": the set is empty");
  return out;
}

// ---------------------------------------------------------------------------------------------
// Provenance and music.

struct Provenance {
  std::string song;  // the song it was generated for; empty if not given
  std::vector<metrics::Junction> junctions;
};

// The keys eval reads (docs/eval.md; `choreo generate` writes them, docs/search.md): "song", and
// "segments" (beat intervals) and "fills" (before the first beat, after the last) with
// "start_frame" and optionally "track", "source_first_frame", "source_last_frame", "transition".
// Every piece start after the first is a junction. It needed a transition if "transition" says
// so, or if the piece does not continue the previous one in its source (known when both name
// their track and source frames).
Provenance ReadProvenance(const std::string& path) {
  json root = json::parse(storage::ReadFile(path, std::uint64_t{1} << 30), nullptr, false);
  Require(!root.is_discarded() && root.is_object(), ErrorKind::kFormat,
          path + ": provenance is not a JSON object");
  Provenance out;
  if (root.contains("song") && root["song"].is_string()) {
    // Relative songs: as `choreo generate` was given them (from the current folder), else
    // relative to the provenance file.
    const fs::path song(root["song"].get<std::string>());
    const fs::path beside = fs::path(path).parent_path() / song;
    std::error_code ec;
    out.song = (song.is_relative() && !fs::exists(song, ec) ? beside : song).string();
  }
  struct Piece {
    int start = 0;
    std::string track;  // empty: not stated
    int first = -1, last = -1;
    int transition = -1;  // -1: not stated
  };
  std::vector<Piece> pieces;
  for (const char* key : {"segments", "fills"}) {
    if (!root.contains(key)) continue;
    const json& list = root[key];
    Require(list.is_array(), ErrorKind::kFormat, path + ": \"" + key + "\" is not an array");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const json& s = list[i];
      const std::string where = path + ": " + key + "[" + std::to_string(i) + "]";
      Require(s.is_object() && s.contains("start_frame") && s["start_frame"].is_number_integer(),
              ErrorKind::kFormat, where + " has no integer \"start_frame\"");
      Piece piece;
      piece.start = s["start_frame"].get<int>();
      if (s.contains("track") && !s["track"].is_null()) piece.track = s["track"].dump();
      if (s.contains("source_first_frame") && s["source_first_frame"].is_number_integer()) {
        piece.first = s["source_first_frame"].get<int>();
      }
      if (s.contains("source_last_frame") && s["source_last_frame"].is_number_integer()) {
        piece.last = s["source_last_frame"].get<int>();
      }
      if (s.contains("transition") && s["transition"].is_boolean()) {
        piece.transition = s["transition"].get<bool>() ? 1 : 0;
      }
      pieces.push_back(piece);
    }
  }
  std::stable_sort(pieces.begin(), pieces.end(),
                   [](const Piece& a, const Piece& b) { return a.start < b.start; });
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    const Piece& prev = pieces[i - 1];
    const Piece& cur = pieces[i];
    if (cur.start == prev.start) continue;
    const bool known =
        !cur.track.empty() && !prev.track.empty() && cur.first >= 0 && prev.last >= 0;
    const bool continues = known && cur.track == prev.track && cur.first == prev.last;
    out.junctions.push_back({cur.start, cur.transition == 1 || (known && !continues)});
  }
  return out;
}

// The AIST++ music id of a sequence name: field 5, e.g. gBR_sBM_cAll_d04_mBR0_ch01 -> mBR0.
std::string AistMusicId(const std::string& sequence) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= sequence.size(); ++i) {
    if (i == sequence.size() || sequence[i] == '_') {
      fields.push_back(sequence.substr(start, i - start));
      start = i + 1;
    }
  }
  if (fields.size() < 5) return {};
  const std::string& id = fields[4];
  const bool looks =
      id.size() >= 4 && id[0] == 'm' && std::isupper(static_cast<unsigned char>(id[1])) &&
      std::isupper(static_cast<unsigned char>(id[2])) &&
      std::all_of(id.begin() + 3, id.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
  return looks ? id : std::string();
}

// Which audio file a motion's music beats come from (see docs/eval.md, "Music"): the song named
// by its provenance, else --music DIR/<AIST++ music id>.<ext>, else --music DIR/<stem>.<ext>.
// Database tracks use the beats stored in the database.
std::string MatchMusic(const MotionEntry& e, const Provenance* provenance,
                       const std::string& music_dir) {
  if (e.database) return {};
  if (provenance && !provenance->song.empty()) {
    std::error_code ec;
    Require(fs::is_regular_file(provenance->song, ec), ErrorKind::kNotFound,
            e.provenance + ": its song " + provenance->song + " does not exist");
    return provenance->song;
  }
  if (music_dir.empty()) return {};
  const std::string id = AistMusicId(e.sequence);
  std::string found = id.empty() ? std::string() : storage::FindAudioFile(music_dir, id);
  if (found.empty()) found = storage::FindAudioFile(music_dir, e.sequence);
  return found;
}

// ---------------------------------------------------------------------------------------------
// The motion source Evaluate pulls from.

class EntrySource final : public metrics::MotionSource {
 public:
  EntrySource(std::vector<MotionEntry> entries, std::vector<Provenance> provenance,
              const std::map<std::string, std::vector<int>>& beats)
      : entries_(std::move(entries)), provenance_(std::move(provenance)), beats_(beats) {}

  int size() const override { return int(entries_.size()); }
  const MotionEntry& entry(int i) const { return entries_[std::size_t(i)]; }

  metrics::EvaluationMotion Load(int i) const override {
    const MotionEntry& e = entries_[std::size_t(i)];
    metrics::EvaluationMotion m;
    m.name = e.name;
    motion::Motion motion;
    if (e.database) {
      const storage::DatabaseIndex& db = *e.database;
      motion = storage::ReadTrackFrames(db, e.track).motion;
      m.music_beats = db.tracks[std::size_t(e.track)].beat_frames;
    } else {
      motion = storage::ReadMotion(e.file);
      if (!e.music.empty()) m.music_beats = beats_.at(e.music);
    }
    Require(motion.FrameCount() > 0, ErrorKind::kInvalidInput, e.name + ": the motion is empty");
    m.fps = motion.fps;
    m.joints = motion::ForwardKinematics(motion);
    if (!e.provenance.empty()) m.junctions = provenance_[std::size_t(i)].junctions;
    return m;
  }

 private:
  std::vector<MotionEntry> entries_;
  std::vector<Provenance> provenance_;
  const std::map<std::string, std::vector<int>>& beats_;
};

// Reads provenance files and matches music for a set.
std::vector<Provenance> Prepare(std::vector<MotionEntry>& entries, const std::string& music_dir) {
  std::vector<Provenance> provenance(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    MotionEntry& e = entries[i];
    if (!e.provenance.empty()) provenance[i] = ReadProvenance(e.provenance);
    e.music = MatchMusic(e, e.provenance.empty() ? nullptr : &provenance[i], music_dir);
  }
  return provenance;
}

// Beats of every distinct song, by choreo's beat tracker (storage/audio_file.h), in parallel.
std::map<std::string, std::vector<int>> AnalyseMusic(const std::vector<MotionEntry>& a,
                                                     const std::vector<MotionEntry>& b,
                                                     ProgressSink& progress) {
  std::set<std::string> unique;
  for (const auto* set : {&a, &b}) {
    for (const MotionEntry& e : *set) {
      if (!e.music.empty()) unique.insert(e.music);
    }
  }
  const std::vector<std::string> songs(unique.begin(), unique.end());
  std::map<std::string, std::vector<int>> out;
  if (songs.empty()) return out;
  std::vector<std::vector<int>> beats(songs.size());
  std::vector<std::exception_ptr> errors(songs.size());
  std::atomic<std::size_t> done{0};
  progress.Begin("analyse music", songs.size());
  tbb::parallel_for(std::size_t(0), songs.size(), [&](std::size_t i) {
    try {
      beats[i] = storage::AnalyzeAudioFile(songs[i]).beat_frames;
    } catch (...) {
      errors[i] = std::current_exception();
    }
    progress.Advance(++done);
  });
  progress.End();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  for (std::size_t i = 0; i < songs.size(); ++i) out[songs[i]] = std::move(beats[i]);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Output.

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

json ReportJson(const metrics::EvaluationReport& r, const EvalOptions& options,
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

std::string Cell(const std::optional<double>& value, int decimals) {
  if (!value) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, *value);
  return buffer;
}

void PrintTable(const metrics::EvaluationReport& r) {
  const metrics::EvaluationSettings& s = r.settings;
  std::printf("choreo eval, mode %s\n  %s\n", metrics::ToString(s.mode),
              metrics::DescribeMode(s.mode).c_str());
  const std::string crop =
      s.crop_frames > 0 ? "first " + std::to_string(s.crop_frames) + " frames" : "whole sequences";
  std::printf("  predicted: %zu motions (features: %s%s); ground truth: %zu motions (whole)\n\n",
              r.pred.motions.size(), crop.c_str(), s.zero_start ? ", zero start" : "",
              r.gt.motions.size());
  std::printf("  %-14s %9s %9s %9s %9s %10s %9s\n", "", "FID_k", "FID_g", "Dist_k", "Dist_g",
              "BeatAlign", "PFC");
  const auto fid = [](const std::optional<metrics::FidResult>& f) {
    return f ? std::optional<double>(f->fid) : std::nullopt;
  };
  std::printf("  %-14s %9s %9s %9s %9s %10s %9s\n", "ground truth", "-", "-",
              Cell(r.dist_k_gt, 2).c_str(), Cell(r.dist_g_gt, 2).c_str(),
              Cell(r.gt.beat_align, 4).c_str(), Cell(r.gt.pfc, 3).c_str());
  std::printf("  %-14s %9s %9s %9s %9s %10s %9s\n", "predicted", Cell(fid(r.fid_k), 2).c_str(),
              Cell(fid(r.fid_g), 2).c_str(), Cell(r.dist_k, 2).c_str(), Cell(r.dist_g, 2).c_str(),
              Cell(r.pred.beat_align, 4).c_str(), Cell(r.pred.pfc, 3).c_str());
  if (r.seams) {
    const metrics::SeamSummary& m = *r.seams;
    std::printf(
        "\n  seams: %d junctions, %.1f%% needed a transition\n"
        "    jump (largest joint step): median %.4f, max %.4f m/frame; sources median %.4f, "
        "p%g %.4f; %.1f%% of junctions above it\n"
        "    jerk: median %.1f, max %.1f m/s^3; sources median %.1f, p%g %.1f; %.1f%% above it\n",
        m.junctions, 100.0 * m.transition_share, m.jump_median, m.jump_max, m.reference_jump_median,
        m.outlier_percentile, m.reference_jump_outlier, 100.0 * m.jump_outlier_share, m.jerk_median,
        m.jerk_max, m.reference_jerk_median, m.outlier_percentile, m.reference_jerk_outlier,
        100.0 * m.jerk_outlier_share);
  }
  for (const std::string& note : r.notes) std::printf("  note: %s\n", note.c_str());
}

// ---------------------------------------------------------------------------------------------

void RunEval(const EvalOptions& options, const CommonOptions& common) {
  metrics::EvaluationSettings settings;
  settings.mode = metrics::ParseMetricsMode(options.mode);
  settings.crop_frames = options.crop;
  settings.Validate();
  if (!options.music_dir.empty()) {
    std::error_code ec;
    Require(fs::is_directory(options.music_dir, ec), ErrorKind::kNotFound,
            options.music_dir + ": --music folder not found");
  }
  if (!options.json_out.empty()) storage::EnsureParentFolder(options.json_out);

  std::vector<std::string> notes;
  std::vector<MotionEntry> pred = Expand(options.pred, "--pred", notes);
  std::vector<MotionEntry> gt = Expand(options.gt, "--gt", notes);
  std::vector<Provenance> pred_provenance = Prepare(pred, options.music_dir);
  std::vector<Provenance> gt_provenance = Prepare(gt, options.music_dir);

  ProgressBar progress(!common.quiet);
  const std::map<std::string, std::vector<int>> beats = AnalyseMusic(pred, gt, progress);
  const EntrySource pred_source(std::move(pred), std::move(pred_provenance), beats);
  const EntrySource gt_source(std::move(gt), std::move(gt_provenance), beats);
  metrics::EvaluationReport report = metrics::Evaluate(pred_source, gt_source, settings, &progress);
  report.notes.insert(report.notes.begin(), notes.begin(), notes.end());
  if (options.music_dir.empty() && (!report.pred.beat_align || !report.gt.beat_align)) {
    report.notes.push_back("give --music DIR to score BeatAlign of motion files (see --help)");
  }

  PrintTable(report);
  if (!options.json_out.empty()) {
    storage::WriteFileAtomically(
        options.json_out, ReportJson(report, options, pred_source, gt_source).dump(1) + "\n");
    std::printf("  wrote %s\n", options.json_out.c_str());
  }
}

void SetupEval(CLI::App* command) {
  auto options = std::make_shared<EvalOptions>();
  auto common = AddCommonOptions(command);
  command
      ->add_option("--pred", options->pred,
                   "Predicted (generated) dances: motion files (.pkl .npz .bvh .h5), folders of "
                   "them, or a choreo database")
      ->required()
      ->expected(1, -1);
  command
      ->add_option("--gt", options->gt,
                   "Ground truth: motion files, folders (an AIST++ corpus folder honours its "
                   "ignore_list.txt), or a choreo database (its dances)")
      ->required()
      ->expected(1, -1);
  command->add_option("--music", options->music_dir,
                      "Folder of music for BeatAlign: <AIST++ music id>.wav (field 5 of the "
                      "sequence name) or <motion stem>.wav; also flac, ogg, opus, mp3");
  command
      ->add_option("--mode", options->mode,
                   "published: bug-compatible with AIST++/Bailando; corrected: the kinetic "
                   "acceleration term fixed")
      ->check(CLI::IsMember({"published", "corrected"}))
      ->capture_default_str();
  command
      ->add_option("--crop", options->crop,
                   "Predicted motions' FID/Dist features use their first N frames (Bailando: "
                   "1200); 0 = whole sequences")
      ->capture_default_str();
  command->add_option("--json", options->json_out,
                      "Write every number and the settings as JSON to this file");
  command->callback([options, common] {
    CommandScope scope(*common);
    RunEval(*options, *common);
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("eval", "FID, Dist, BeatAlign, PFC and seam metrics of generated dances",
                        60, SetupEval);

}  // namespace choreo::cli
