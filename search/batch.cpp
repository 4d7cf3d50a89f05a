#include "search/batch.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"
#include "core/log.h"
#include "search/provenance.h"
#include "storage/audio_file.h"
#include "storage/file_util.h"

namespace choreo::search {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A finished song: its provenance exists (written after the motion) for the same song and
// settings, the motion still has the size and checksum the provenance recorded, and so does its
// preview (written last, then recorded in the provenance) when one is asked for.
bool Finished(const BatchJob& job, const json& settings, bool preview) {
  std::error_code ec;
  const std::string provenance = ProvenancePath(job.output);
  if (!fs::is_regular_file(job.output, ec) || !fs::is_regular_file(provenance, ec)) return false;
  try {
    const storage::Provenance p = storage::ReadProvenance(provenance);
    return p.song == job.song && !p.settings.is_null() && p.settings == settings &&
           OutputFileMatches(p, job.output) &&
           (!preview || PreviewFileMatches(p, PreviewPathFor(job.output)));
  } catch (const std::exception&) {
    return false;  // unreadable: make it again
  }
}

json TimingsJson(const PhaseTimings& t) {
  return {
      {"analysis", t.analysis},   {"retrieval", t.retrieval}, {"kernel", t.kernel}, {"dp", t.dp},
      {"synthesis", t.synthesis}, {"writing", t.writing},     {"total", t.Total()}};
}

}  // namespace

const char* ToString(SongOutcome::Status status) {
  switch (status) {
    case SongOutcome::Status::kGenerated: return "generated";
    case SongOutcome::Status::kSkipped: return "skipped";
    case SongOutcome::Status::kFailed: return "failed";
  }
  return "?";
}

std::vector<std::string> FindSongs(const std::vector<std::string>& inputs) {
  std::vector<std::string> songs;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<std::string> found;
      for (const fs::directory_entry& e : fs::directory_iterator(input, ec)) {
        if (e.is_regular_file(ec) && storage::HasAudioFileExtension(e.path().string()))
          found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) log::Warn(input + ": no audio files in this folder");
      songs.insert(songs.end(), found.begin(), found.end());
    } else {
      Require(fs::exists(input, ec), ErrorKind::kNotFound, input + ": no such song file or folder");
      songs.push_back(input);
    }
  }
  return songs;
}

std::string PreviewPathFor(const std::string& motion_output) {
  return fs::path(motion_output).replace_extension(".html").string();
}

std::vector<BatchJob> PlanBatch(const std::vector<std::string>& songs, const std::string& folder,
                                const std::string& format) {
  std::vector<BatchJob> jobs;
  std::map<std::string, int> used;
  for (const std::string& song : songs) {
    std::string stem = fs::path(song).stem().string();
    const int n = ++used[stem];
    if (n > 1) stem += "-" + std::to_string(n);
    jobs.push_back({song, (fs::path(folder) / (stem + "." + format)).string()});
  }
  return jobs;
}

BatchSummary RunBatch(const Generator& generator, const std::vector<BatchJob>& jobs,
                      const BatchSettings& settings, ProgressSink& progress) {
  settings.generate.Validate();
  const auto start = std::chrono::steady_clock::now();
  const json settings_json = SettingsJson(generator, settings.generate);
  BatchSummary summary;
  summary.songs.resize(jobs.size());
  std::atomic<std::size_t> done{0};
  progress.Begin("generate", jobs.size());
  tbb::parallel_for(std::size_t(0), jobs.size(), [&](std::size_t i) {
    const BatchJob& job = jobs[i];
    SongOutcome& out = summary.songs[i];
    out.song = job.song;
    out.output = job.output;
    try {
      const bool preview = static_cast<bool>(settings.write_preview);
      if (settings.skip_finished && Finished(job, settings_json, preview)) {
        out.status = SongOutcome::Status::kSkipped;
      } else {
        Generation g = generator.GenerateForFile(job.song, settings.generate);
        WriteGeneration(job.output, job.song, settings.generate, &g, generator, settings.compress);
        if (preview) {
          const std::string html = PreviewPathFor(job.output);
          settings.write_preview(html, job, g);
          RecordPreviewFile(ProvenancePath(job.output), html);
        }
        out.status = SongOutcome::Status::kGenerated;
        out.frames = g.dance.motion.FrameCount();
        out.beat_intervals = static_cast<int>(g.dance.segments.size());
        out.timings = g.timings;
      }
    } catch (const std::exception& e) {
      out.status = SongOutcome::Status::kFailed;
      out.error = e.what();
    }
    progress.Advance(++done);
  });
  progress.End();
  for (const SongOutcome& s : summary.songs) {
    summary.generated += s.status == SongOutcome::Status::kGenerated;
    summary.skipped += s.status == SongOutcome::Status::kSkipped;
    summary.failed += s.status == SongOutcome::Status::kFailed;
  }
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

json BatchSummaryJson(const BatchSummary& summary, const Generator& generator,
                      const BatchSettings& settings) {
  json songs = json::array();
  for (const SongOutcome& s : summary.songs) {
    json j = {{"song", s.song}, {"output", s.output}, {"status", ToString(s.status)}};
    if (s.status == SongOutcome::Status::kFailed) j["error"] = s.error;
    if (s.status == SongOutcome::Status::kGenerated) {
      j["frames"] = s.frames;
      j["beat_intervals"] = s.beat_intervals;
      j["timings"] = TimingsJson(s.timings);
    }
    songs.push_back(j);
  }
  return {{"format", "choreo-batch"},
          {"database", generator.index().folder},
          {"settings", SettingsJson(generator, settings.generate)},
          {"songs", songs},
          {"generated", summary.generated},
          {"skipped", summary.skipped},
          {"failed", summary.failed},
          {"wall_seconds", summary.wall_seconds},
          {"songs_per_second", summary.SongsPerSecond()}};
}

}  // namespace choreo::search
