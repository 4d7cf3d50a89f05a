#include "search/provenance.h"

#include <filesystem>

#include "storage/checksum.h"
#include "storage/dance_database.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"

namespace choreo::search {
namespace {

using nlohmann::json;

json PlacedJson(const PlacedSegment& p, const storage::DatabaseIndex& index) {
  json j = {{"start_frame", p.start_frame},
            {"end_frame", p.end_frame},
            {"track", p.track >= 0 ? json(index.tracks[p.track].name) : json(nullptr)},
            {"source_first_frame", p.source_first_frame},
            {"source_last_frame", p.source_last_frame},
            {"stretch", p.stretch},
            {"transition", p.transition},
            {"song_beats", p.song_beats},
            {"source_beats", p.source_beats},
            {"part", p.part}};
  if (p.inner_source_beat >= 0) j["inner_source_beat"] = p.inner_source_beat;
  if (p.track >= 0) j["music"] = index.music[index.tracks[p.track].music].id;
  if (p.segment >= 0) j["segment"] = p.segment;
  return j;
}

}  // namespace

std::string ProvenancePath(const std::string& output) {
  return storage::ProvenancePathFor(output);
}

namespace {

json OutputFileRecord(const std::string& output) {
  return {{"bytes", std::filesystem::file_size(output)},
          {"checksum", storage::FileChecksum(output)}};
}

}  // namespace

namespace {

// Whether `file` still has the size and checksum of the record `provenance[key]`.
bool FileMatchesRecord(const json& provenance, const char* key, const std::string& file) {
  std::error_code ec;
  const auto it = provenance.find(key);
  if (it == provenance.end() || !it->is_object()) return false;
  const std::uintmax_t bytes = std::filesystem::file_size(file, ec);
  return !ec && it->value("bytes", std::uintmax_t{0}) == bytes &&
         it->value("checksum", "") == storage::FileChecksum(file);
}

}  // namespace

bool OutputFileMatches(const json& provenance, const std::string& output) {
  return FileMatchesRecord(provenance, "output_file", output);
}

void RecordPreviewFile(const std::string& provenance_path, const std::string& preview) {
  json provenance = json::parse(storage::ReadFile(provenance_path, std::uint64_t{1} << 28));
  provenance["preview_file"] = OutputFileRecord(preview);
  storage::WriteFileAtomically(provenance_path, provenance.dump(2) + "\n");
}

bool PreviewFileMatches(const json& provenance, const std::string& preview) {
  return FileMatchesRecord(provenance, "preview_file", preview);
}

json SettingsJson(const Generator& generator, const GenerateSettings& settings) {
  const DpSettings& dp = settings.dp;
  json j = {{"n_music", settings.n_music},
            {"lambda", dp.lambda},
            {"beam", dp.beam},
            {"mode", dp.beam == 0 ? "exact" : "beam"},
            {"min_stretch", dp.min_stretch},
            {"max_stretch", dp.max_stretch},
            {"pdf_epsilon", generator.pdf_epsilon()},
            {"retriever", generator.retriever().Name()},
            {"blend", settings.synthesis.blend},
            {"blend_frames", settings.synthesis.transition.blend_frames},
            {"seam", settings.synthesis.seam == SeamKind::kBlend ? "blend" : "inertialize"},
            {"seam_half_life", settings.synthesis.half_life_seconds},
            {"floor_radius", settings.synthesis.floor_radius},
            {"floor_pull", settings.synthesis.floor_pull},
            {"tempo_weight", settings.tempo_weight},
            {"fitting_candidates", settings.fitting_candidates},
            {"max_music", settings.max_music},
            {"beat_multiples", dp.beat_multiples},
            {"half_time", dp.beat_multiples && dp.half_time},
            {"stretch_weight", dp.stretch_weight},
            {"seed", settings.seed}};
  if (!settings.init_pose.empty()) j["init_pose"] = settings.init_pose;
  return j;
}

json ProvenanceJson(const Generation& g, const Generator& generator,
                    const GenerateSettings& settings, const std::string& song_path,
                    const std::string& output) {
  const storage::DatabaseIndex& index = generator.index();
  json segments = json::array();
  for (const PlacedSegment& p : g.synthesis.segments) segments.push_back(PlacedJson(p, index));
  json fills = json::array();
  for (const PlacedSegment& p : g.synthesis.fills) fills.push_back(PlacedJson(p, index));
  json music = json::array();
  for (std::size_t r = 0; r < g.music.size(); ++r) {
    const storage::MusicRecord& m = index.music[g.music[r].index];
    music.push_back({{"id", m.id},
                     {"genre", m.genre},
                     {"distance", g.music[r].distance},
                     {"tempo_term", r < g.music_tempo_terms.size() ? g.music_tempo_terms[r] : 0.0},
                     {"beat_frames", generator.piece_beat_frames()[g.music[r].index]}});
  }
  return {
      {"format", "choreo-provenance"},
      {"version", kProvenanceVersion},
      {"output", output},
      {"fps", g.song.fps},
      {"frames", g.synthesis.motion.FrameCount()},
      {"song", song_path},
      {"song_info",
       {{"duration_seconds", g.song.duration_seconds},
        {"tempo_bpm", g.song.tempo_bpm},
        {"beats", g.song.beats.size()}}},
      {"beat_frames", g.song.beats},
      {"database",
       {{"folder", index.folder},
        {"schema_version", storage::kDatabaseSchemaVersion},
        {"tracks", index.tracks.size()},
        {"music", index.music.size()},
        {"segments", index.segments.size()},
        {"clusters", index.clusters()}}},
      {"settings", SettingsJson(generator, settings)},
      {"retrieved_music", music},
      {"candidates", g.pool.size()},
      {"path_cost", g.solution.cost},
      {"segments", segments},
      {"fills", fills},
      {"warnings", g.warnings},
  };
}

void WriteProvenance(const std::string& path, json provenance, const std::string& output) {
  provenance["output_file"] = OutputFileRecord(output);
  storage::WriteFileAtomically(path, provenance.dump(2) + "\n");
}

}  // namespace choreo::search
