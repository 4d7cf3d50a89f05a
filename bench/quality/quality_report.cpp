#include "bench/quality/quality_report.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <vector>

namespace choreo::bench {
namespace {
using nlohmann::json;

// A control's FID can reach 1e16 (a predicate the database never fires): those in %.3g.
std::string Format(const std::optional<double>& value, const char* format) {
  if (!value) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, std::abs(*value) < 1e6 ? format : "%.3g", *value);
  return buffer;
}

std::string Percent(const std::optional<double>& share) {
  return share ? Format(100.0 * *share, "%.1f%%") : "-";
}

// One row: a label, a cell per column, and the database's cell.
struct Row {
  const char* label;
  std::function<std::string(const QualityColumn&)> cell;
  std::string database;
};

std::vector<Row> Rows(const DatabaseFigures& d) {
  using C = const QualityColumn&;
  const auto number = [](const char* format, std::optional<double> QualityColumn::*field) {
    return [format, field](C c) { return Format(c.*field, format); };
  };
  const auto share = [](std::optional<double> QualityColumn::*field) {
    return [field](C c) { return Percent(c.*field); };
  };
  return {
      {"dances", [](C c) { return std::to_string(c.dances); }, std::to_string(d.dances)},
      {"songs", [](C c) { return std::to_string(c.songs); }, ""},
      {"FID_k, corrected", number("%.2f", &QualityColumn::fid_k_corrected), ""},
      {"FID_k, published", number("%.2f", &QualityColumn::fid_k_published), ""},
      {"FID_g", number("%.2f", &QualityColumn::fid_g), ""},
      {"Dist_k, corrected", number("%.2f", &QualityColumn::dist_k), Format(d.dist_k, "%.2f")},
      {"Dist_g", number("%.2f", &QualityColumn::dist_g), Format(d.dist_g, "%.2f")},
      {"BeatAlign", number("%.3f", &QualityColumn::beat_align), Format(d.beat_align, "%.3f")},
      {"PFC", [](C c) { return Format(c.pfc, "%.4f"); }, Format(d.pfc, "%.4f")},
      {"speed ratio", [](C c) { return Format(c.speed_ratio, "%.3f"); },
       Format(d.mean_joint_speed, "%.3f m/s")},
      {"  chosen segments, as danced", number("%.3f", &QualityColumn::source_speed_ratio), ""},
      {"  speed over the danced speed", number("%.3f", &QualityColumn::speed_over_sources), ""},
      {"hands' p99 speed ratio", [](C c) { return Format(c.hand_p99_ratio, "%.3f"); },
       Format(d.hand_p99_speed, "%.3f m/s")},
      {"stretch in [0.8, 1.25]", share(&QualityColumn::stretch_in_range), ""},
      {"median stretch", number("%.3f", &QualityColumn::median_stretch), ""},
      {"junctions blended", share(&QualityColumn::transition_share), ""},
      {"seams above p99 jump", share(&QualityColumn::jump_outlier_share),
       Format(d.jump_p99, "%.4f m/fr")},
      {"seams above p99 jerk", share(&QualityColumn::jerk_outlier_share),
       Format(d.jerk_p99, "%.0f m/s^3")},
      {"pelvis from start, max (m)", [](C c) { return Format(c.pelvis_max_distance, "%.2f"); },
       Format(d.pelvis_max_distance, "%.2f")},
      {"pelvis from start, median (m)",
       [](C c) { return Format(c.pelvis_median_distance, "%.2f"); }, ""},
  };
}

void Append(std::string& out, const char* format, const std::string& a) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, a.c_str());
  out += buffer;
}

json Optional(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

// The real songs' default set song by song: which piece each retrieved and how its dances move.
std::string PerSongTable(const QualityResult& r) {
  std::string out;
  for (const QualityColumn& c : r.columns) {
    if (c.set != "real songs" || c.method != "default" || c.per_song.empty()) continue;
    out += "\nreal songs, default, per song (speeds over the database's):\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-28s %6s %-7s %6s %7s %9s %9s %9s %7s %7s %7s\n", "song",
                  "BPM", "piece", "BPM", "speed", "as danced", "hands p99", "BeatAlign", "PFC",
                  "half", "double");
    out += line;
    for (const SongFigures& f : c.per_song) {
      std::snprintf(line, sizeof line,
                    "%-28s %6.1f %-7s %6.1f %7.3f %9.3f %9.3f %9s %7.4f %6.1f%% %6.1f%%\n",
                    f.song.c_str(), f.tempo_bpm, f.music.c_str(), f.music_tempo_bpm, f.speed_ratio,
                    f.source_speed_ratio, f.hand_p99_ratio, Format(f.beat_align, "%.3f").c_str(),
                    f.pfc, 100.0 * f.half_time_share, 100.0 * f.double_time_share);
      out += line;
    }
  }
  return out;
}

json PerSongJson(const std::vector<SongFigures>& songs) {
  json out = json::array();
  for (const SongFigures& f : songs) {
    out.push_back({{"song", f.song},
                   {"tempo_bpm", f.tempo_bpm},
                   {"music", f.music},
                   {"music_tempo_bpm", f.music_tempo_bpm},
                   {"dances", f.dances},
                   {"speed_ratio", f.speed_ratio},
                   {"source_speed_ratio", f.source_speed_ratio},
                   {"hand_p99_speed_ratio", f.hand_p99_ratio},
                   {"beat_align", Optional(f.beat_align)},
                   {"pfc", f.pfc},
                   {"half_time_share", f.half_time_share},
                   {"double_time_share", f.double_time_share}});
  }
  return out;
}

}  // namespace

std::string QualityTable(const QualityResult& r) {
  const QualityInputs& in = r.inputs;
  std::string out = "choreo bench --quality: every set against the dances of " + r.database.folder +
                    " (whole dances, zero start)\n";
  out += "  test split of " + in.corpus + ": " + std::to_string(in.test_dances_per_song) +
         " dances per song; real songs of " + in.songs_folder + ": " +
         std::to_string(in.real_dances_per_song) +
         " per song (random initial poses, seeds 1..K)\n\n";
  Append(out, "%-30s", "");
  for (const QualityColumn& c : r.columns) Append(out, " %14s", c.set);
  Append(out, " %14s\n", "database");
  Append(out, "%-30s", "");
  for (const QualityColumn& c : r.columns) Append(out, " %14s", c.method);
  Append(out, " %14s\n", "(its own)");
  for (const Row& row : Rows(r.database)) {
    Append(out, "%-30s", row.label);
    for (const QualityColumn& c : r.columns) Append(out, " %14s", row.cell(c));
    Append(out, " %14s\n", row.database.empty() ? "-" : row.database);
  }
  out += PerSongTable(r);
  for (const std::string& note : r.notes) out += "note: " + note + "\n";
  char line[96];
  std::snprintf(line, sizeof line, "wall time %.1f s\n", r.seconds);
  return out + line;
}

json QualityJson(const QualityResult& r) {
  const DatabaseFigures& d = r.database;
  json sets = json::array();
  for (const QualityColumn& c : r.columns) {
    sets.push_back({{"set", c.set},
                    {"method", c.method},
                    {"songs", c.songs},
                    {"dances", c.dances},
                    {"fid_k_corrected", Optional(c.fid_k_corrected)},
                    {"fid_k_published", Optional(c.fid_k_published)},
                    {"fid_g", Optional(c.fid_g)},
                    {"dist_k_corrected", Optional(c.dist_k)},
                    {"dist_g", Optional(c.dist_g)},
                    {"beat_align", Optional(c.beat_align)},
                    {"pfc", c.pfc},
                    {"speed_ratio", c.speed_ratio},
                    {"source_speed_ratio", Optional(c.source_speed_ratio)},
                    {"speed_over_sources", Optional(c.speed_over_sources)},
                    {"hand_p99_speed_ratio", c.hand_p99_ratio},
                    {"stretch_in_range_share", Optional(c.stretch_in_range)},
                    {"median_stretch", Optional(c.median_stretch)},
                    {"junctions", c.junctions ? json(*c.junctions) : json(nullptr)},
                    {"transition_share", Optional(c.transition_share)},
                    {"jump_outlier_share", Optional(c.jump_outlier_share)},
                    {"jerk_outlier_share", Optional(c.jerk_outlier_share)},
                    {"pelvis_max_distance", c.pelvis_max_distance},
                    {"pelvis_median_distance", c.pelvis_median_distance},
                    {"generation_seconds", c.generation_seconds},
                    {"per_song", PerSongJson(c.per_song)}});
  }
  const QualityInputs& in = r.inputs;
  return {
      {"inputs",
       {{"corpus", in.corpus},
        {"songs_folder", in.songs_folder},
        {"quick", in.quick},
        {"dances_per_set", in.dances_per_set},
        {"test_dances_per_song", in.test_dances_per_song},
        {"real_dances_per_song", in.real_dances_per_song}}},
      {"database",
       {{"folder", d.folder},
        {"dances", d.dances},
        {"dist_k_corrected", d.dist_k},
        {"dist_g", d.dist_g},
        {"beat_align", Optional(d.beat_align)},
        {"pfc", d.pfc},
        {"mean_joint_speed", d.mean_joint_speed},
        {"hand_p99_speed", d.hand_p99_speed},
        {"pelvis_max_distance", d.pelvis_max_distance},
        {"jump_p99", d.jump_p99},
        {"jerk_p99", d.jerk_p99},
        {"units", {{"speed", "m/s"}, {"distance", "m"}, {"jump", "m/frame"}, {"jerk", "m/s^3"}}}}},
      {"stretch_range", {0.8, 1.25}},
      {"sets", sets},
      {"notes", r.notes},
      {"seconds", r.seconds}};
}

}  // namespace choreo::bench
