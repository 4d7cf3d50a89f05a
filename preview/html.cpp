// Builds the HTML preview: the page source (preview/player/, embedded at build time) with the
// dance's data in it. Motion is stored compactly as FK joint positions: root positions as
// float32 metres and the other 23 joints relative to the root as int16 millimetres, base64 in
// the page (150 bytes a frame: a 5-minute dance at 60 fps is 3.6 MB of text).
#include "preview/html.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "choreo/build_info.h"
#include "core/error.h"
#include "core/log.h"
#include "core/motion/forward_kinematics.h"
#include "preview/player_assets.h"
#include "storage/audio_file.h"
#include "storage/base64.h"
#include "storage/file_util.h"
#include "storage/joint_side.h"

namespace choreo::storage {
namespace {

using nlohmann::json;

constexpr int kFormatVersion = 1;
constexpr double kMaxOffsetMetres = 32.767;  // int16 millimetres

void AppendLittle(std::string& out, std::uint32_t bits, int bytes) {
  for (int b = 0; b < bytes; ++b) out += static_cast<char>((bits >> (8 * b)) & 0xff);
}

// Root positions (float32 LE, frames x 3), then joints 1..23 minus the root (int16 LE mm).
std::string EncodeMotion(const motion::JointPositions& joints, const std::string& name) {
  const int frames = joints.frames;
  std::string out;
  out.reserve(std::size_t(frames) * (12 + (motion::kJointCount - 1) * 6));
  for (int f = 0; f < frames; ++f) {
    for (int k = 0; k < 3; ++k) {
      const float v = static_cast<float>(joints.Frame(f)[k]);
      std::uint32_t bits;
      std::memcpy(&bits, &v, 4);
      AppendLittle(out, bits, 4);
    }
  }
  for (int f = 0; f < frames; ++f) {
    const double* p = joints.Frame(f);
    for (int j = 1; j < motion::kJointCount; ++j) {
      for (int k = 0; k < 3; ++k) {
        const double offset = p[3 * j + k] - p[k];
        if (!(std::abs(offset) < kMaxOffsetMetres)) {  // not Require: no message per value
          throw Error(ErrorKind::kInvalidInput, name + ": joint " + std::to_string(j) +
                                                    " at frame " + std::to_string(f) +
                                                    " is more than 32 m from the root");
        }
        const auto mm = static_cast<std::int16_t>(std::lround(offset * 1000.0));
        AppendLittle(out, static_cast<std::uint16_t>(mm), 2);
      }
    }
  }
  return out;
}

// The floor: a low percentile of each frame's lowest joint, less the joints' own thickness, so
// jumps do not lift it and a stray frame does not sink it.
double FloorHeight(const motion::JointPositions& joints) {
  if (joints.frames == 0) return 0.0;
  std::vector<double> lowest(joints.frames);
  for (int f = 0; f < joints.frames; ++f) {
    double y = joints.Frame(f)[1];
    for (int j = 1; j < motion::kJointCount; ++j) y = std::min(y, joints.Frame(f)[3 * j + 1]);
    lowest[f] = y;
  }
  const std::size_t k = lowest.size() / 20;
  std::nth_element(lowest.begin(), lowest.begin() + k, lowest.end());
  return lowest[k] - 0.03;
}

double Round(double v, double unit) {
  return std::round(v / unit) * unit;
}

// JSON inside <script>: "<" only occurs in strings, where \u003c keeps "</script>" out.
std::string ScriptSafeJson(const json& value) {
  const std::string text = value.dump();
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// Replaces each @CHOREO_NAME@ in the template once, without rescanning what was inserted.
std::string FillTemplate(std::string_view page,
                         const std::vector<std::pair<std::string, const std::string*>>& values) {
  std::string out;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t at = page.find("@CHOREO_", pos);
    if (at == std::string_view::npos) break;
    const std::size_t end = page.find('@', at + 1);
    Require(end != std::string_view::npos, ErrorKind::kInternal, "preview template: open marker");
    const std::string key(page.substr(at + 1, end - at - 1));
    const std::string* value = nullptr;
    for (const auto& [name, text] : values) {
      if (name == key) value = text;
    }
    Require(value != nullptr, ErrorKind::kInternal, "preview template: unknown marker " + key);
    out.append(page.substr(pos, at - pos));
    out += *value;
    pos = end + 1;
  }
  out.append(page.substr(pos));
  return out;
}

}  // namespace

std::string BuildPreviewHtml(const motion::Motion& motion, const PreviewContent& content,
                             const std::string& motion_name) {
  motion.Validate(motion_name);
  Require(motion.FrameCount() >= 1, ErrorKind::kInvalidInput,
          motion_name + ": the motion has no frames");
  const motion::JointPositions joints = motion::ForwardKinematics(motion);

  json meta;
  meta["format"] = "choreo-preview";
  meta["version"] = kFormatVersion;
  meta["title"] = content.title;
  meta["fps"] = motion.fps;
  meta["frames"] = motion.FrameCount();
  meta["joints"] = motion::kJointCount;
  json names = json::array(), parents = json::array(), sides = json::array();
  for (int j = 0; j < motion::kJointCount; ++j) {
    names.push_back(std::string(motion::JointNames()[j]));
    parents.push_back(motion::JointParents()[j]);
    sides.push_back(JointSide(j));
  }
  meta["names"] = names;
  meta["parents"] = parents;
  meta["side"] = sides;
  meta["head"] = int(motion::kHead);
  meta["left_hip"] = int(motion::kLeftHip);
  meta["right_hip"] = int(motion::kRightHip);
  meta["floor_y"] = Round(FloorHeight(joints), 1e-4);
  meta["motion_encoding"] = "root float32le m [frames][3]; joints 1..23 - root int16le mm";
  json beats = json::array();
  for (double b : content.beat_seconds) {
    if (std::isfinite(b) && b >= 0) beats.push_back(Round(b, 1e-4));
  }
  meta["beats"] = beats;
  meta["beat_source"] = content.beat_source;
  json segments = json::array();
  for (const PreviewSegment& s : content.segments) {
    segments.push_back({{"start_frame", s.start_frame},
                        {"end_frame", s.end_frame},
                        {"track", s.track},
                        {"source_first_frame", s.source_first_frame},
                        {"source_last_frame", s.source_last_frame},
                        {"stretch", Round(s.stretch, 1e-4)},
                        {"transition", s.transition},
                        {"seam", s.seam}});
  }
  meta["segments"] = segments;
  if (content.song) {
    meta["song"] = {{"name", content.song->name},
                    {"mime", content.song->mime},
                    {"bytes", content.song->bytes.size()}};
  } else {
    meta["song"] = nullptr;
  }

  const std::string generator = std::string("choreo ") + CHOREO_VERSION_STRING;
  const std::string title = EscapeHtml(content.title.empty() ? "choreo preview" : content.title);
  const std::string meta_text = ScriptSafeJson(meta);
  const std::string motion_text = Base64Encode(EncodeMotion(joints, motion_name));
  const std::string song_text = content.song ? Base64Encode(content.song->bytes) : std::string();
  const std::string css(preview::assets::kPlayerCss);
  const std::string js(preview::assets::kPlayerJs);
  return FillTemplate(preview::assets::kPlayerHtml, {{"CHOREO_GENERATOR", &generator},
                                                     {"CHOREO_TITLE", &title},
                                                     {"CHOREO_CSS", &css},
                                                     {"CHOREO_META", &meta_text},
                                                     {"CHOREO_MOTION", &motion_text},
                                                     {"CHOREO_SONG", &song_text},
                                                     {"CHOREO_JS", &js}});
}

PreviewSummary WritePreview(const std::string& path, const motion::Motion& motion,
                            const PreviewOptions& options) {
  motion.Validate(options.motion_name);
  PreviewContent content;
  content.title =
      options.title.empty() ? std::filesystem::path(path).stem().string() : options.title;
  if (!options.song_path.empty()) {
    content.song = LoadPreviewSong(options.song_path, options.song_as_is);
  }
  PreviewProvenance provenance;
  if (!options.provenance_text.empty()) {
    provenance = ParsePreviewProvenance(options.provenance_text, motion.fps, "provenance");
  } else if (!options.provenance_path.empty()) {
    std::error_code ec;
    Require(std::filesystem::is_regular_file(options.provenance_path, ec), ErrorKind::kNotFound,
            options.provenance_path + ": provenance file not found");
    provenance = ParsePreviewProvenance(ReadFile(options.provenance_path, 1ull << 30), motion.fps,
                                        options.provenance_path);
  }
  content.segments = provenance.segments;
  for (const PreviewSegment& s : content.segments) {
    if (s.end_frame >= motion.FrameCount() + 1) {
      log::Warn("provenance: segment at frame " + std::to_string(s.start_frame) + " ends at " +
                std::to_string(s.end_frame) + ", after the motion's " +
                std::to_string(motion.FrameCount()) + " frames");
      break;
    }
  }

  // Beats: given, else the song's (librosa's tracker, as the search uses), else the provenance's.
  if (options.beat_seconds) {
    content.beat_seconds = *options.beat_seconds;
    content.beat_source = "given";
  } else if (!options.song_path.empty()) {
    const audio::MusicFeatures features = AnalyzeAudioFile(options.song_path);
    for (int b : features.beat_frames) content.beat_seconds.push_back(b / features.fps);
    content.beat_source = "song";
  }
  if (content.beat_seconds.empty() && !provenance.beat_frames.empty()) {
    for (int b : provenance.beat_frames) content.beat_seconds.push_back(b / motion.fps);
    content.beat_source = "provenance";
  } else if (content.beat_seconds.empty() && !provenance.segments.empty()) {
    for (const PreviewSegment& s : provenance.segments) {
      content.beat_seconds.push_back(s.start_frame / motion.fps);
    }
    content.beat_seconds.push_back(provenance.segments.back().end_frame / motion.fps);
    content.beat_source = "provenance";
  }
  if (content.beat_seconds.empty()) content.beat_source.clear();

  const std::string html = BuildPreviewHtml(motion, content, options.motion_name);
  WriteFileAtomically(path, html);

  PreviewSummary summary;
  summary.html_bytes = html.size();
  summary.frames = motion.FrameCount();
  summary.motion_bytes =
      (std::size_t(summary.frames) * (12 + (motion::kJointCount - 1) * 6) + 2) / 3 * 4;
  summary.song_bytes = content.song ? (content.song->bytes.size() + 2) / 3 * 4 : 0;
  summary.beats = static_cast<int>(content.beat_seconds.size());
  summary.segments = static_cast<int>(content.segments.size());
  summary.seams = static_cast<int>(std::count_if(content.segments.begin(), content.segments.end(),
                                                 [](const PreviewSegment& s) { return s.seam; }));
  summary.beat_source = content.beat_source;
  summary.song_transcoded = content.song && content.song->transcoded;
  return summary;
}

}  // namespace choreo::storage
