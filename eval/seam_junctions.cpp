#include "eval/seam_junctions.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "storage/file_util.h"

namespace choreo::eval {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

SourcePiece ReadPiece(const json& s, const std::string& where) {
  Require(s.is_object() && s.contains("start_frame") && s["start_frame"].is_number_integer(),
          ErrorKind::kFormat, where + " has no integer \"start_frame\"");
  SourcePiece piece;
  piece.start_frame = s["start_frame"].get<int>();
  if (s.contains("track") && !s["track"].is_null()) piece.track = s["track"].dump();
  if (s.contains("source_first_frame") && s["source_first_frame"].is_number_integer()) {
    piece.source_first_frame = s["source_first_frame"].get<int>();
  }
  if (s.contains("source_last_frame") && s["source_last_frame"].is_number_integer()) {
    piece.source_last_frame = s["source_last_frame"].get<int>();
  }
  if (s.contains("transition") && s["transition"].is_boolean()) {
    piece.transition = s["transition"].get<bool>() ? 1 : 0;
  }
  return piece;
}

}  // namespace

std::vector<metrics::Junction> JunctionsOf(std::vector<SourcePiece> pieces) {
  std::stable_sort(pieces.begin(), pieces.end(), [](const SourcePiece& a, const SourcePiece& b) {
    return a.start_frame < b.start_frame;
  });
  std::vector<metrics::Junction> junctions;
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    const SourcePiece& prev = pieces[i - 1];
    const SourcePiece& cur = pieces[i];
    if (cur.start_frame == prev.start_frame) continue;
    const bool known = !cur.track.empty() && !prev.track.empty() && cur.source_first_frame >= 0 &&
                       prev.source_last_frame >= 0;
    const bool continues =
        known && cur.track == prev.track && cur.source_first_frame == prev.source_last_frame;
    junctions.push_back({cur.start_frame, cur.transition == 1 || (known && !continues)});
  }
  return junctions;
}

DanceProvenance ReadDanceProvenance(const std::string& path) {
  const json root = json::parse(storage::ReadFile(path, std::uint64_t{1} << 30), nullptr, false);
  Require(!root.is_discarded() && root.is_object(), ErrorKind::kFormat,
          path + ": provenance is not a JSON object");
  DanceProvenance out;
  if (root.contains("song") && root["song"].is_string()) {
    const fs::path song(root["song"].get<std::string>());
    const fs::path beside = fs::path(path).parent_path() / song;
    std::error_code ec;
    out.song = (song.is_relative() && !fs::exists(song, ec) ? beside : song).string();
  }
  std::vector<SourcePiece> pieces;
  for (const char* key : {"segments", "fills"}) {
    if (!root.contains(key)) continue;
    const json& list = root[key];
    Require(list.is_array(), ErrorKind::kFormat, path + ": \"" + key + "\" is not an array");
    for (std::size_t i = 0; i < list.size(); ++i) {
      pieces.push_back(ReadPiece(list[i], path + ": " + key + "[" + std::to_string(i) + "]"));
    }
  }
  out.junctions = JunctionsOf(std::move(pieces));
  return out;
}

}  // namespace choreo::eval
