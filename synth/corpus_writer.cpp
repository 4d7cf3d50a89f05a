#include "synth/corpus_writer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "storage/aist_layout.h"
#include "storage/audio_writer.h"
#include "storage/file_util.h"
#include "storage/smpl_pickle.h"

namespace choreo::synth {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr const char* kManifest = "synth.json";
// synth.json of the corpus being replaced, while a run is under way: an interrupted run does not
// look complete, and its rerun still knows the folder is a synth corpus and which files are its.
constexpr const char* kPartialManifest = ".synth.json.partial";

// Three decimals are plenty for seconds and BPM, and keep the JSON readable.
double Round3(double x) {
  return std::round(x * 1000.0) / 1000.0;
}

std::uint64_t FileSize(const fs::path& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  return ec ? 0 : static_cast<std::uint64_t>(size);
}

void MakeFolder(const fs::path& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  Require(fs::is_directory(path), ErrorKind::kIo,
          path.string() + ": cannot create folder" + (ec ? ": " + ec.message() : std::string()));
  // Probe with a real file: access(W_OK) says yes to root even on read-only mounts.
  storage::WriteFileAtomically((path / ".choreo-write-test").string(), "");
  fs::remove(path / ".choreo-write-test", ec);
}

// Whether `name` has the shape of a name this writer makes: in `shape`, 'A' stands for an
// upper-case letter and '9' for a digit; every other character stands for itself.
bool MatchesShape(const std::string& name, const std::string& shape) {
  if (name.size() != shape.size()) return false;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool ok = shape[i] == 'A'   ? (c >= 'A' && c <= 'Z')
                    : shape[i] == '9' ? (c >= '0' && c <= '9')
                                      : c == shape[i];
    if (!ok) return false;
  }
  return true;
}

// The settings a corpus is made with, as synth.json records them: an earlier corpus in the
// folder is replaced only when they match (or when asked to).
json SettingsJson(const SyntheticCorpusSettings& settings) {
  return {{"seed", settings.plan.seed},
          {"songs", settings.plan.songs},
          {"dances_per_song", settings.plan.dances_per_song},
          {"seconds", settings.plan.seconds},
          {"sample_rate", settings.music.sample_rate},
          {"fps", settings.dance.fps},
          {"floor_height_m", settings.dance.floor_height}};
}

// The manifest of the corpus in `folder`: the partial one of a run under way (it names the
// settings of that run), else synth.json; null when there is none.
fs::path ManifestOf(const fs::path& folder) {
  std::error_code ec;
  for (const char* name : {kPartialManifest, kManifest}) {
    if (fs::exists(folder / name, ec)) return folder / name;
  }
  return {};
}

// How the settings recorded in `manifest` differ from `wanted`, as "--songs 2 (it has 4), ...";
// "" when they are the same.
std::string SettingsDifference(const fs::path& manifest, const json& wanted) {
  json old;
  try {
    old = json::parse(storage::ReadFile(manifest.string()));
  } catch (const std::exception& e) {
    return manifest.filename().string() + " cannot be read (" + e.what() + ")";
  }
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"seed", "--seed"},
      {"songs", "--songs"},
      {"dances_per_song", "--dances-per-song"},
      {"seconds", "--seconds"},
      {"sample_rate", "sample rate"},
      {"fps", "fps"},
      {"floor_height_m", "floor height"}};
  std::string differences;
  for (const auto& [key, name] : names) {
    const json had = old.is_object() && old.contains(key) ? old[key] : json();
    if (had == wanted[key]) continue;
    if (!differences.empty()) differences += ", ";
    differences += name + " " + wanted[key].dump() + " (it has " +
                   (had.is_null() ? std::string("none") : had.dump()) + ")";
  }
  return differences;
}

// Refuses a folder that holds anything but an earlier synth corpus made with the same settings
// (its synth.json, or the mark of an interrupted run): synth would replace a user's files that
// have the names it writes, or a corpus the user may still want. `replace` lets an earlier
// corpus of other settings go (`--force`); files synth did not write are never replaced.
void RequireEmptyOrSameSynthFolder(const fs::path& folder, const json& wanted, bool replace) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  const fs::path manifest = ManifestOf(folder);
  if (!manifest.empty()) {
    const std::string differences = SettingsDifference(manifest, wanted);
    if (differences.empty() || replace) return;
    throw Error(ErrorKind::kUsage,
                folder.string() + ": holds an earlier `choreo synth` corpus made with other " +
                    "settings: " + differences +
                    "; nothing was changed: pass --force to replace it, or write into a new or " +
                    "empty folder");
  }
  const fs::directory_iterator first(folder, ec);
  if (ec || first == fs::directory_iterator()) return;
  throw Error(ErrorKind::kUsage, folder.string() +
                                     ": not empty and not an earlier `choreo synth` corpus (no " +
                                     kManifest + "; it holds " + first->path().filename().string() +
                                     "): write the corpus into a new or empty folder");
}

// Files listed by the manifest in `folder` (synth.json, or the partial one of an interrupted
// run, which lists every file that run may have written); only names this writer makes.
std::set<std::string> PreviousFiles(const fs::path& folder) {
  std::set<std::string> files;
  const fs::path manifest = ManifestOf(folder);
  if (manifest.empty()) return files;
  json old;
  try {
    old = json::parse(storage::ReadFile(manifest.string()));
  } catch (const std::exception& e) {
    log::Warn(manifest.string() + ": unreadable, earlier files are kept (" + e.what() + ")");
    return files;
  }
  const std::vector<std::string> shapes = {"music/mAA9.wav", "music/mAA9.beats.json",
                                           "motions/gAA_sAA_cAll_d99_mAA9_ch99.pkl"};
  auto add = [&](const json& name) {
    if (!name.is_string()) return;
    for (const std::string& shape : shapes) {
      if (MatchesShape(name.get<std::string>(), shape)) files.insert(name.get<std::string>());
    }
  };
  if (!old.is_object()) return files;
  for (const char* list : {"music", "sequences"}) {
    if (!old.contains(list) || !old[list].is_array()) continue;
    for (const json& entry : old[list]) {
      if (!entry.is_object()) continue;
      for (const char* key : {"file", "beats"}) {
        if (entry.contains(key)) add(entry[key]);
      }
    }
  }
  if (old.contains("files") && old["files"].is_array()) {
    for (const json& name : old["files"]) add(name);
  }
  return files;
}

// The files `plan` writes that a manifest lists (music, beats, pickles).
std::set<std::string> PlannedFiles(const synth::CorpusPlan& plan) {
  std::set<std::string> files;
  for (const synth::SongPlan& s : plan.songs) {
    files.insert("music/" + s.music_id + ".wav");
    files.insert("music/" + s.music_id + ".beats.json");
  }
  for (const synth::DancePlan& d : plan.dances) files.insert("motions/" + d.name + ".pkl");
  return files;
}

}  // namespace

std::string BeatsJson(const synth::SongPlan& plan, const synth::Song& song) {
  const synth::MusicStyle& style = synth::MusicStyles()[plan.style];
  json beats = json::array();
  for (double t : song.beat_times) beats.push_back(Round3(t));
  json downbeats = json::array();
  for (int i : song.downbeats) downbeats.push_back(Round3(song.beat_times[i]));
  json j = {{"music_id", plan.music_id},
            {"genre", std::string(style.genre)},
            {"style", std::string(style.name)},
            {"music", std::string(style.music)},
            {"bpm", plan.spec.bpm},
            {"meter", style.beats_per_bar},
            {"key", synth::KeyName(plan.spec.tonic, style.minor)},
            {"sample_rate", static_cast<int>(song.sample_rate)},
            {"duration_seconds", plan.spec.seconds},
            {"beat_times", beats},
            {"downbeat_times", downbeats}};
  return j.dump(1) + "\n";
}

SyntheticCorpusSummary WriteSyntheticCorpus(const std::string& folder_name,
                                            const SyntheticCorpusSettings& settings,
                                            ProgressSink& progress) {
  const synth::CorpusPlan plan = synth::PlanCorpus(settings.plan);
  const fs::path folder(folder_name);
  const json wanted = SettingsJson(settings);
  RequireEmptyOrSameSynthFolder(folder, wanted, settings.replace_other_settings);
  MakeFolder(folder);
  MakeFolder(folder / "motions");
  MakeFolder(folder / "music");
  MakeFolder(folder / "splits");
  const std::set<std::string> previous = PreviousFiles(folder);
  // While the run is under way the folder's manifest is the partial one: this run's settings and
  // every file of the earlier corpus or of this one, so that a rerun knows what is synth's.
  {
    json partial = {{"format", "choreo synthetic corpus, being written"}};
    partial.update(wanted);
    std::set<std::string> files = previous;
    const std::set<std::string> planned = PlannedFiles(plan);
    files.insert(planned.begin(), planned.end());
    partial["files"] = files;
    storage::WriteFileAtomically((folder / kPartialManifest).string(), partial.dump(1) + "\n");
  }
  std::error_code ec;
  fs::remove(folder / kManifest, ec);
  Require(!ec, ErrorKind::kIo, (folder / kManifest).string() + ": cannot remove: " + ec.message());

  SyntheticCorpusSummary summary;
  summary.folder = folder.string();
  summary.songs = static_cast<int>(plan.songs.size());
  summary.dances = static_cast<int>(plan.dances.size());

  // Songs.
  struct SongBeats {
    std::vector<double> times;
    int beats_per_bar = 4;
  };
  std::vector<SongBeats> song_beats(plan.songs.size());
  std::atomic<std::size_t> done{0};
  progress.Begin("synthesise music", plan.songs.size());
  tbb::parallel_for(std::size_t{0}, plan.songs.size(), [&](std::size_t i) {
    const synth::SongPlan& song_plan = plan.songs[i];
    const synth::Song song = synth::SynthesizeSong(song_plan.spec, settings.music);
    const fs::path wav = folder / "music" / (song_plan.music_id + ".wav");
    storage::WriteWav(wav.string(), song.samples.data(), song.samples.size(), 1,
                      static_cast<int>(song.sample_rate));
    storage::WriteFileAtomically((folder / "music" / (song_plan.music_id + ".beats.json")).string(),
                                 BeatsJson(song_plan, song));
    song_beats[i] = {song.beat_times, song.beats_per_bar};
    progress.Advance(++done);
  });
  progress.End();

  // Dances.
  std::vector<std::vector<std::string>> moves(plan.dances.size());
  std::vector<int> frames(plan.dances.size());
  std::vector<double> scalings(plan.dances.size());
  done = 0;
  progress.Begin("synthesise dances", plan.dances.size());
  tbb::parallel_for(std::size_t{0}, plan.dances.size(), [&](std::size_t i) {
    const synth::DancePlan& dance_plan = plan.dances[i];
    const synth::DanceSpec spec =
        synth::PlannedDanceSpec(plan, dance_plan, song_beats[dance_plan.song].times,
                                song_beats[dance_plan.song].beats_per_bar);
    const synth::Dance dance = synth::SynthesizeDance(spec, settings.dance);
    const storage::SmplPickle pickle =
        storage::SmplFromMotion(dance.motion, dance.dancer.smpl_scaling);
    storage::WriteSmplPickle((folder / "motions" / (dance_plan.name + ".pkl")).string(), pickle);
    for (const synth::PlacedMove& m : dance.moves) moves[i].emplace_back(m.name);
    frames[i] = dance.motion.FrameCount();
    scalings[i] = static_cast<float>(dance.dancer.smpl_scaling);  // as stored in the pickle
    progress.Advance(++done);
  });
  progress.End();

  // Splits by music, as AIST++'s cross-modal splits; the ignore list is empty (no capture
  // failures in synthetic motion).
  std::vector<std::string> split_names[3];
  for (const synth::DancePlan& d : plan.dances) {
    split_names[static_cast<int>(plan.songs[d.song].split)].push_back(d.name);
  }
  for (int s = 0; s < 3; ++s) {
    std::sort(split_names[s].begin(), split_names[s].end());
    std::string text;
    for (const std::string& name : split_names[s]) text += name + "\n";
    storage::WriteFileAtomically(
        storage::aist::SplitFile(folder.string(), synth::SplitName(static_cast<synth::Split>(s))),
        text);
  }
  storage::WriteFileAtomically((folder / storage::aist::kIgnoreListFile).string(), "");

  // The manifest, last: its presence means the corpus is complete.
  json styles = json::array();
  for (const synth::MusicStyle& s : synth::MusicStyles()) {
    styles.push_back(
        {{"genre", std::string(s.genre)},
         {"name", std::string(s.name)},
         {"music", std::string(s.music)},
         {"meter", s.beats_per_bar},
         {"tempo_bpm", std::to_string(static_cast<int>(s.tempo_base)) + " + " +
                           std::to_string(static_cast<int>(s.tempo_step)) + " * digit"}});
  }
  json music = json::array();
  std::set<std::string> current;
  for (std::size_t i = 0; i < plan.songs.size(); ++i) {
    const synth::SongPlan& s = plan.songs[i];
    const synth::MusicStyle& style = synth::MusicStyles()[s.style];
    const std::string wav = "music/" + s.music_id + ".wav";
    const std::string beats = "music/" + s.music_id + ".beats.json";
    current.insert(wav), current.insert(beats);
    music.push_back({{"id", s.music_id},
                     {"genre", std::string(style.genre)},
                     {"style", std::string(style.name)},
                     {"bpm", s.spec.bpm},
                     {"meter", style.beats_per_bar},
                     {"key", synth::KeyName(s.spec.tonic, style.minor)},
                     {"first_beat_seconds", Round3(s.spec.first_beat_s)},
                     {"beat_count", song_beats[i].times.size()},
                     {"split", synth::SplitName(s.split)},
                     {"file", wav},
                     {"beats", beats}});
  }
  json sequences = json::array();
  for (std::size_t i = 0; i < plan.dances.size(); ++i) {
    const synth::DancePlan& d = plan.dances[i];
    const std::string file = "motions/" + d.name + ".pkl";
    current.insert(file);
    char dancer[8];
    std::snprintf(dancer, sizeof(dancer), "d%02d", d.dancer);
    sequences.push_back({{"name", d.name},
                         {"music_id", plan.songs[d.song].music_id},
                         {"dancer", dancer},
                         {"setting", d.basic ? "sBM" : "sFM"},
                         {"split", synth::SplitName(plan.songs[d.song].split)},
                         {"frames", frames[i]},
                         {"fps", settings.dance.fps},
                         {"smpl_scaling", scalings[i]},
                         {"file", file},
                         {"moves", moves[i]}});
  }
  for (const std::string& stale : previous) {
    if (current.count(stale)) continue;
    if (fs::remove(folder / stale, ec)) ++summary.removed_stale;
  }
  json manifest = {{"format", "choreo synthetic corpus"}, {"version", 1}};
  manifest.update(wanted);
  manifest.update(json{
      {"beats_format", "music/<music id>.beats.json: beat_times and downbeat_times in seconds"},
      {"styles", styles},
      {"music", music},
      {"sequences", sequences}});
  storage::WriteFileAtomically((folder / kManifest).string(), manifest.dump(1) + "\n");
  fs::remove(folder / kPartialManifest, ec);

  for (const std::string& name : current) summary.bytes += FileSize(folder / name);
  summary.bytes += FileSize(folder / kManifest);
  summary.music_seconds = summary.songs * settings.plan.seconds;
  for (int f : frames) summary.dance_seconds += f / settings.dance.fps;
  return summary;
}

}  // namespace choreo::synth
