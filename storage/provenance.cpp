#include "storage/provenance.h"

#include <cmath>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "storage/checksum.h"
#include "storage/file_util.h"

namespace choreo::storage {
namespace {

using nlohmann::json;

int FrameValue(const json& value, double scale, const std::string& what) {
  Require(value.is_number(), ErrorKind::kFormat, what + " is not a number");
  const double frame = value.get<double>() * scale;
  Require(std::isfinite(frame) && std::abs(frame) < 1e9, ErrorKind::kFormat,
          what + " is out of range");
  return static_cast<int>(std::lround(frame));
}

// A frame the file may leave out: -1 when absent or not a number.
int OptionalFrame(const json& item, const char* key, double scale, const std::string& where) {
  if (!item.contains(key) || item.at(key).is_null()) return -1;
  return FrameValue(item.at(key), scale, where + "." + key);
}

int OptionalInt(const json& item, const char* key, int absent) {
  return item.contains(key) && item.at(key).is_number_integer() ? item.at(key).get<int>() : absent;
}

std::string TrackName(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_integer()) return "track " + std::to_string(value.get<long long>());
  if (value.is_object()) {  // {"name": ...} or {"id": ...}
    for (const char* key : {"name", "id"}) {
      if (value.contains(key)) return TrackName(value.at(key));
    }
  }
  return value.is_null() ? std::string() : value.dump();
}

ProvenancePiece ReadPiece(const json& item, double scale, const std::string& where) {
  Require(item.is_object(), ErrorKind::kFormat, where + " is not an object");
  Require(item.contains("start_frame"), ErrorKind::kFormat, where + " has no \"start_frame\"");
  ProvenancePiece p;
  p.start_frame = FrameValue(item.at("start_frame"), scale, where + ".start_frame");
  Require(p.start_frame >= 0, ErrorKind::kFormat, where + ".start_frame is negative");
  p.end_frame = OptionalFrame(item, "end_frame", scale, where);
  if (item.contains("track")) p.track = TrackName(item.at("track"));
  p.source_first_frame = OptionalFrame(item, "source_first_frame", 1.0, where);
  p.source_last_frame = OptionalFrame(item, "source_last_frame", 1.0, where);
  if (item.contains("stretch") && item.at("stretch").is_number()) {
    p.stretch = item.at("stretch").get<double>();
  }
  if (item.contains("transition")) {
    const json& t = item.at("transition");
    if (t.is_boolean()) p.transition = t.get<bool>() ? 1 : 0;
    if (t.is_number()) p.transition = t.get<double>() != 0 ? 1 : 0;
  }
  p.song_beats = OptionalInt(item, "song_beats", 1);
  p.source_beats = OptionalInt(item, "source_beats", 1);
  p.part = OptionalInt(item, "part", 0);
  p.inner_source_beat = OptionalInt(item, "inner_source_beat", -1);
  if (item.contains("music") && item.at("music").is_string()) {
    p.music = item.at("music").get<std::string>();
  }
  p.segment = OptionalInt(item, "segment", -1);
  return p;
}

std::vector<ProvenancePiece> ReadPieces(const json& list, double scale, const std::string& name,
                                        const char* key) {
  Require(list.is_array(), ErrorKind::kFormat,
          name + ": \"" + key + "\" is not an array of beat intervals");
  std::vector<ProvenancePiece> pieces;
  for (std::size_t i = 0; i < list.size(); ++i) {
    pieces.push_back(ReadPiece(list[i], scale, name + ": " + key + "[" + std::to_string(i) + "]"));
  }
  return pieces;
}

// {"bytes", "checksum"} of a file the provenance vouches for.
json FileRecord(const std::string& file) {
  return {{"bytes", std::filesystem::file_size(file)}, {"checksum", FileChecksum(file)}};
}

void ReadFileRecord(const json& root, const char* key, std::uint64_t* bytes,
                    std::string* checksum) {
  const auto it = root.find(key);
  if (it == root.end() || !it->is_object()) return;
  *bytes = it->value("bytes", std::uint64_t{0});
  *checksum = it->value("checksum", "");
}

// Whether `file` still has the recorded size and checksum (none recorded: no).
bool FileMatches(std::uint64_t bytes, const std::string& checksum, const std::string& file) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  return !ec && !checksum.empty() && bytes == size && checksum == FileChecksum(file);
}

}  // namespace

bool IsSeam(const ProvenancePiece& previous, const ProvenancePiece& next) {
  if (next.transition == 1) return true;
  if (previous.track.empty() || next.track.empty()) return false;
  if (previous.track != next.track) return true;
  if (previous.source_last_frame < 0 || next.source_first_frame < 0) return false;
  const int previous_end = previous.end_frame >= 0 ? previous.end_frame : next.start_frame;
  return next.source_first_frame - previous.source_last_frame != next.start_frame - previous_end;
}

std::string ProvenancePathFor(const std::string& motion_file) {
  return motion_file + ".provenance.json";
}

json ProvenancePieceJson(const ProvenancePiece& p) {
  json j = {{"start_frame", p.start_frame},
            {"end_frame", p.end_frame},
            {"track", p.track.empty() ? json(nullptr) : json(p.track)},
            {"source_first_frame", p.source_first_frame},
            {"source_last_frame", p.source_last_frame},
            {"stretch", p.stretch},
            {"transition", p.transition == 1},
            {"song_beats", p.song_beats},
            {"source_beats", p.source_beats},
            {"part", p.part}};
  if (p.inner_source_beat >= 0) j["inner_source_beat"] = p.inner_source_beat;
  if (!p.music.empty()) j["music"] = p.music;
  if (p.segment >= 0) j["segment"] = p.segment;
  return j;
}

json ProvenanceJson(const Provenance& provenance) {
  json segments = json::array();
  for (const ProvenancePiece& p : provenance.segments) segments.push_back(ProvenancePieceJson(p));
  json fills = json::array();
  for (const ProvenancePiece& p : provenance.fills) fills.push_back(ProvenancePieceJson(p));
  json j = provenance.details;
  j.update({{"format", kProvenanceFormat},
            {"version", kProvenanceVersion},
            {"output", provenance.output},
            {"fps", provenance.fps},
            {"frames", provenance.frames},
            {"song", provenance.song},
            {"beat_frames", provenance.beat_frames},
            {"settings", provenance.settings},
            {"segments", segments},
            {"fills", fills}});
  return j;
}

Provenance ParseProvenance(const std::string& json_text, const std::string& name_for_errors,
                           double output_fps) {
  const std::string& name = name_for_errors;
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw Error(ErrorKind::kFormat, name + ": not valid JSON (" + e.what() + ")");
  }
  Provenance out;
  if (root.is_array()) {  // a bare list of beat intervals
    out.segments = ReadPieces(root, 1.0, name, "segments");
    return out;
  }
  Require(root.is_object() && root.contains("segments"), ErrorKind::kFormat,
          name + ": expected a \"segments\" array of beat intervals");
  if (root.contains("version") && root.at("version").is_number()) {
    Require(root.at("version") == kProvenanceVersion, ErrorKind::kSchemaMismatch,
            name + ": provenance version " + root.at("version").dump() + " (this choreo reads " +
                std::to_string(kProvenanceVersion) + ")");
  }
  double scale = 1.0;
  if (root.contains("fps") && root.at("fps").is_number()) {
    out.fps = root.at("fps").get<double>();
    Require(std::isfinite(out.fps) && out.fps > 0, ErrorKind::kFormat,
            name + ": \"fps\" must be positive");
    if (output_fps > 0) scale = output_fps / out.fps;
  }
  out.segments = ReadPieces(root.at("segments"), scale, name, "segments");
  if (root.contains("fills")) out.fills = ReadPieces(root.at("fills"), scale, name, "fills");
  if (root.contains("beat_frames") && root.at("beat_frames").is_array()) {
    for (const json& b : root.at("beat_frames")) {
      out.beat_frames.push_back(FrameValue(b, scale, name + ": beat_frames"));
    }
  }
  if (root.contains("output") && root.at("output").is_string())
    out.output = root.at("output").get<std::string>();
  if (root.contains("frames") && root.at("frames").is_number_integer()) {
    out.frames = root.at("frames").get<int>();
  }
  if (root.contains("song") && root.at("song").is_string())
    out.song = root.at("song").get<std::string>();
  if (root.contains("settings")) out.settings = root.at("settings");
  ReadFileRecord(root, "output_file", &out.output_bytes, &out.output_checksum);
  ReadFileRecord(root, "preview_file", &out.preview_bytes, &out.preview_checksum);
  for (const char* key :
       {"song_info", "database", "retrieved_music", "candidates", "path_cost", "warnings"}) {
    if (root.contains(key)) out.details[key] = root.at(key);
  }
  return out;
}

Provenance ReadProvenance(const std::string& path, double output_fps) {
  return ParseProvenance(ReadFile(path, std::uint64_t{1} << 30), path, output_fps);
}

void WriteProvenance(const std::string& path, json provenance, const std::string& output) {
  provenance["output_file"] = FileRecord(output);
  WriteFileAtomically(path, provenance.dump(2) + "\n");
}

bool OutputFileMatches(const Provenance& provenance, const std::string& output) {
  return FileMatches(provenance.output_bytes, provenance.output_checksum, output);
}

void RecordPreviewFile(const std::string& provenance_path, const std::string& preview) {
  json provenance = json::parse(ReadFile(provenance_path, std::uint64_t{1} << 28));
  provenance["preview_file"] = FileRecord(preview);
  WriteFileAtomically(provenance_path, provenance.dump(2) + "\n");
}

bool PreviewFileMatches(const Provenance& provenance, const std::string& preview) {
  return FileMatches(provenance.preview_bytes, provenance.preview_checksum, preview);
}

}  // namespace choreo::storage
