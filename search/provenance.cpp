#include "search/provenance.h"

#include "storage/dance_database.h"
#include "storage/provenance.h"

namespace choreo::search {

using nlohmann::json;

storage::ProvenancePiece ProvenancePieceOf(const PlacedSegment& p,
                                           const storage::DatabaseIndex& index) {
  storage::ProvenancePiece piece;
  piece.start_frame = p.start_frame;
  piece.end_frame = p.end_frame;
  if (p.track >= 0) {
    piece.track = index.tracks[p.track].name;
    piece.music = index.music[index.tracks[p.track].music].id;
  }
  piece.source_first_frame = p.source_first_frame;
  piece.source_last_frame = p.source_last_frame;
  piece.stretch = p.stretch;
  piece.transition = p.transition ? 1 : 0;
  piece.song_beats = p.song_beats;
  piece.source_beats = p.source_beats;
  piece.part = p.part;
  piece.inner_source_beat = p.inner_source_beat;
  piece.segment = p.segment;
  return piece;
}

std::string ProvenancePath(const std::string& output) {
  return storage::ProvenancePathFor(output);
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
            {"blend", settings.assembly.blend},
            {"blend_frames", settings.assembly.transition.blend_frames},
            {"seam", settings.assembly.seam == SeamKind::kBlend ? "blend" : "inertialize"},
            {"seam_half_life", settings.assembly.half_life_seconds},
            {"floor_radius", settings.assembly.floor_radius},
            {"floor_pull", settings.assembly.floor_pull},
            {"half_time_accent", settings.assembly.half_time_accent},
            {"foot_lock", settings.assembly.foot_lock.enabled},
            {"foot_lock_speed", settings.assembly.foot_lock.max_speed},
            {"foot_lock_height", settings.assembly.foot_lock.max_height},
            {"foot_lock_release", settings.assembly.foot_lock.release_frames},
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
  storage::Provenance record;
  for (const PlacedSegment& p : g.dance.segments)
    record.segments.push_back(ProvenancePieceOf(p, index));
  for (const PlacedSegment& p : g.dance.fills) record.fills.push_back(ProvenancePieceOf(p, index));
  json music = json::array();
  for (std::size_t r = 0; r < g.music.size(); ++r) {
    const storage::MusicRecord& m = index.music[g.music[r].index];
    music.push_back({{"id", m.id},
                     {"genre", m.genre},
                     {"distance", g.music[r].distance},
                     {"tempo_term", r < g.music_tempo_terms.size() ? g.music_tempo_terms[r] : 0.0},
                     {"beat_frames", generator.piece_beat_frames()[g.music[r].index]}});
  }
  record.output = output;
  record.fps = g.song.fps;
  record.frames = g.dance.motion.FrameCount();
  record.song = song_path;
  record.beat_frames = g.song.beats;
  record.settings = SettingsJson(generator, settings);
  record.details = {
      {"song_info",
       {{"duration_seconds", g.song.duration_seconds},
        {"tempo_bpm", g.song.tempo_bpm},
        {"beats", g.song.beats.size()}}},
      {"database",
       {{"folder", index.folder},
        {"schema_version", storage::kDatabaseSchemaVersion},
        {"tracks", index.tracks.size()},
        {"music", index.music.size()},
        {"segments", index.segments.size()},
        {"clusters", index.clusters()}}},
      {"retrieved_music", music},
      {"candidates", g.pool.size()},
      {"path_cost", g.solution.cost},
      {"warnings", g.warnings},
  };
  return storage::ProvenanceJson(record);
}

}  // namespace choreo::search
