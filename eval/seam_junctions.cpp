#include "eval/seam_junctions.h"

#include <algorithm>
#include <filesystem>

namespace choreo::eval {
namespace fs = std::filesystem;

std::vector<metrics::Junction> JunctionsOf(std::vector<storage::ProvenancePiece> pieces) {
  std::stable_sort(pieces.begin(), pieces.end(),
                   [](const storage::ProvenancePiece& a, const storage::ProvenancePiece& b) {
                     return a.start_frame < b.start_frame;
                   });
  std::vector<metrics::Junction> junctions;
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    if (pieces[i].start_frame == pieces[i - 1].start_frame) continue;
    junctions.push_back({pieces[i].start_frame, storage::IsSeam(pieces[i - 1], pieces[i])});
  }
  return junctions;
}

DanceProvenance ReadDanceProvenance(const std::string& path) {
  storage::Provenance record = storage::ReadProvenance(path);
  DanceProvenance out;
  if (!record.song.empty()) {
    const fs::path song(record.song);
    const fs::path beside = fs::path(path).parent_path() / song;
    std::error_code ec;
    out.song = (song.is_relative() && !fs::exists(song, ec) ? beside : song).string();
  }
  std::vector<storage::ProvenancePiece> pieces = std::move(record.segments);
  pieces.insert(pieces.end(), record.fills.begin(), record.fills.end());
  out.junctions = JunctionsOf(std::move(pieces));
  return out;
}

}  // namespace choreo::eval
