// Reading a generated dance's provenance for the preview, tolerantly: the keys the page uses
// are read when present and everything else is ignored, so the file can grow.
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "preview/html.h"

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

}  // namespace

PreviewProvenance ParsePreviewProvenance(const std::string& json_text, double motion_fps,
                                         const std::string& name_for_errors) {
  const std::string& name = name_for_errors;
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw Error(ErrorKind::kFormat, name + ": not valid JSON (" + e.what() + ")");
  }
  double scale = 1.0;
  if (root.is_object() && root.contains("fps") && root.at("fps").is_number()) {
    const double fps = root.at("fps").get<double>();
    Require(std::isfinite(fps) && fps > 0, ErrorKind::kFormat, name + ": \"fps\" must be positive");
    scale = motion_fps / fps;
  }
  const json* list = nullptr;
  if (root.is_array()) {
    list = &root;
  } else if (root.is_object() && root.contains("segments")) {
    list = &root.at("segments");
  }
  Require(list != nullptr && list->is_array(), ErrorKind::kFormat,
          name + ": expected a \"segments\" array of beat intervals");

  PreviewProvenance out;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const json& item = (*list)[i];
    const std::string where = name + ": segments[" + std::to_string(i) + "]";
    Require(item.is_object(), ErrorKind::kFormat, where + " is not an object");
    Require(item.contains("start_frame"), ErrorKind::kFormat, where + " has no \"start_frame\"");
    PreviewSegment s;
    s.start_frame = FrameValue(item.at("start_frame"), scale, where + ".start_frame");
    s.end_frame = item.contains("end_frame")
                      ? FrameValue(item.at("end_frame"), scale, where + ".end_frame")
                      : -1;
    if (item.contains("track")) s.track = TrackName(item.at("track"));
    // Source frames are frames of the source track: not rescaled.
    if (item.contains("source_first_frame")) {
      s.source_first_frame = FrameValue(item.at("source_first_frame"), 1.0, where);
    }
    if (item.contains("source_last_frame")) {
      s.source_last_frame = FrameValue(item.at("source_last_frame"), 1.0, where);
    }
    if (item.contains("stretch") && item.at("stretch").is_number()) {
      s.stretch = item.at("stretch").get<double>();
    }
    if (item.contains("transition")) {
      const json& t = item.at("transition");
      s.transition =
          t.is_boolean() ? t.get<bool>() : (t.is_number() ? t.get<double>() != 0 : false);
    }
    Require(s.start_frame >= 0, ErrorKind::kFormat, where + ".start_frame is negative");
    out.segments.push_back(std::move(s));
  }
  std::stable_sort(out.segments.begin(), out.segments.end(),
                   [](const PreviewSegment& a, const PreviewSegment& b) {
                     return a.start_frame < b.start_frame;
                   });
  for (std::size_t i = 0; i < out.segments.size(); ++i) {
    PreviewSegment& s = out.segments[i];
    if (s.end_frame < s.start_frame) {  // absent or inconsistent: up to the next segment
      s.end_frame = i + 1 < out.segments.size() ? out.segments[i + 1].start_frame : s.start_frame;
    }
    // A seam is any junction that is not the source's own continuation; segments share their
    // boundary frame (docs/architecture.md) or, with exclusive ends, follow it by one.
    bool continues = false;
    if (i > 0) {
      const PreviewSegment& p = out.segments[i - 1];
      continues = s.track == p.track && p.source_last_frame >= 0 &&
                  (s.source_first_frame == p.source_last_frame ||
                   s.source_first_frame == p.source_last_frame + 1);
    }
    s.seam = s.transition || (i > 0 && !continues);
  }
  if (root.is_object() && root.contains("beat_frames") && root.at("beat_frames").is_array()) {
    for (const json& b : root.at("beat_frames")) {
      out.beat_frames.push_back(FrameValue(b, scale, name + ": beat_frames"));
    }
    std::sort(out.beat_frames.begin(), out.beat_frames.end());
  }
  return out;
}

}  // namespace choreo::storage
