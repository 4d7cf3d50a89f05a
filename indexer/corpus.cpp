#include "indexer/corpus.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "storage/aist_layout.h"
#include "storage/audio_file.h"
#include "storage/file_util.h"

namespace choreo::indexer {
namespace fs = std::filesystem;

namespace {

std::string Trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// A line or a field as a message echoes it: at most 200 characters (a manifest line can be a
// 50 MB line of garbage).
std::string Shortened(const std::string& text) {
  constexpr std::size_t kEcho = 200;
  return text.size() <= kEcho ? text : text.substr(0, kEcho) + "...";
}

// Why `path` is not a file that can be read ("no such motion file", "name too long"), or empty
// when it is one. Never throws: a name the file system refuses is a bad line like any other.
std::string NotAFile(const fs::path& path, const char* what) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return {};
  const std::string reason =
      ec && ec != std::errc::no_such_file_or_directory
          ? ": cannot be a " + std::string(what) + " file (" + ec.message() + ")"
          : ": no such " + std::string(what) + " file";
  return Shortened(path.string()) + reason + "; skipped";
}

// `path` relative to `root` when it lies inside it, else as given.
std::string Display(const fs::path& path, const fs::path& root) {
  if (root.empty()) return path.string();
  const fs::path relative = path.lexically_normal().lexically_relative(root.lexically_normal());
  if (relative.empty() || *relative.begin() == "..") return path.string();
  return relative.string();
}

// Sorts music by id and tracks by name, renumbering the tracks' music indices.
void SortCorpus(Corpus* corpus) {
  std::vector<int> order(corpus->music.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return corpus->music[a].id < corpus->music[b].id; });
  std::vector<int> new_index(order.size());
  std::vector<MusicSource> music;
  for (std::size_t i = 0; i < order.size(); ++i) {
    new_index[std::size_t(order[i])] = int(i);
    music.push_back(corpus->music[std::size_t(order[i])]);
  }
  corpus->music = std::move(music);
  for (TrackSource& t : corpus->tracks) t.music = new_index[std::size_t(t.music)];
  std::sort(corpus->tracks.begin(), corpus->tracks.end(),
            [](const TrackSource& a, const TrackSource& b) { return a.name < b.name; });
}

Corpus DiscoverAist(const CorpusOptions& options) {
  const fs::path root(options.corpus);
  std::error_code ec;  // a name the file system refuses (too long) is a folder not found
  Require(fs::is_directory(root, ec), ErrorKind::kNotFound,
          options.corpus + ": no such corpus folder");
  const fs::path motions = root / "motions";
  Require(fs::is_directory(motions, ec), ErrorKind::kNotFound,
          motions.string() +
              ": no such folder (an AIST++ corpus keeps its motions there; for another layout "
              "pass --manifest FILE.csv)");
  const fs::path music_folder =
      options.music_folder.empty() ? root / "music" : fs::path(options.music_folder);
  Require(fs::is_directory(music_folder, ec), ErrorKind::kNotFound,
          music_folder.string() + ": no such music folder" +
              (options.music_folder.empty() ? " (pass --music DIR)" : ""));

  Corpus corpus;
  corpus.layout = "aist++";
  const std::set<std::string> ignore = storage::aist::ReadIgnoreList(root.string());
  std::set<std::string> split;
  const bool use_split = options.split != "all";
  if (use_split) {
    const std::string split_file = storage::aist::SplitFile(root.string(), options.split);
    Require(fs::is_regular_file(split_file), ErrorKind::kNotFound,
            split_file + ": no such split file (needed by --split " + options.split + ")");
    split = storage::aist::ReadNameList(split_file);
  }

  std::vector<fs::path> motion_files;
  for (const auto& entry : fs::directory_iterator(motions)) {
    if (entry.is_regular_file() && storage::LowerExtension(entry.path().string()) == "pkl") {
      motion_files.push_back(entry.path());
    }
  }
  std::sort(motion_files.begin(), motion_files.end());
  Require(!motion_files.empty(), ErrorKind::kInvalidInput,
          motions.string() + ": no motion files (*.pkl) to index");

  std::set<std::string> wanted_music;  // every id a motion names, before filtering
  std::map<std::string, int> music_index;
  for (const fs::path& file : motion_files) {
    const std::string name = file.stem().string();
    const std::string display = Display(file, root);
    const std::string id = storage::aist::MusicId(name);
    if (id.empty()) {
      corpus.problems.push_back({display,
                                 "not an AIST++ sequence name (gXX_sXX_cXX_dXX_mXXN_chXX), "
                                 "so its music is unknown; skipped"});
      continue;
    }
    wanted_music.insert(id);
    if (ignore.count(name)) {
      ++corpus.ignored;
      continue;
    }
    if (use_split && !split.count(name)) {
      ++corpus.outside_split;
      continue;
    }
    auto found = music_index.find(id);
    if (found == music_index.end()) {
      const fs::path audio = storage::FindAudioFile(music_folder.string(), id);
      if (audio.empty()) {
        corpus.problems.push_back(
            {display,
             "motion without music: no " + (music_folder / (id + ".wav")).string() + "; skipped"});
        continue;
      }
      found = music_index.emplace(id, int(corpus.music.size())).first;
      corpus.music.push_back(
          {id, storage::aist::MusicGenre(id), audio.string(), Display(audio, root)});
    }
    corpus.tracks.push_back({name, file.string(), display, found->second});
  }

  std::vector<fs::path> audio_files;
  for (const auto& entry : fs::directory_iterator(music_folder)) {
    if (entry.is_regular_file() && storage::HasAudioFileExtension(entry.path().string()))
      audio_files.push_back(entry.path());
  }
  std::sort(audio_files.begin(), audio_files.end());
  for (const fs::path& audio : audio_files) {
    if (!wanted_music.count(audio.stem().string())) {
      corpus.problems.push_back({Display(audio, root), "music without a motion: no sequence in " +
                                                           motions.string() + " uses " +
                                                           audio.stem().string() + "; skipped"});
    }
  }
  SortCorpus(&corpus);
  return corpus;
}

Corpus ReadManifest(const CorpusOptions& options) {
  const fs::path manifest(options.manifest);
  const fs::path base = options.corpus.empty() ? manifest.parent_path() : fs::path(options.corpus);
  std::error_code ec;  // a name the file system refuses (too long) is a folder not found
  Require(base.empty() || fs::is_directory(base, ec), ErrorKind::kNotFound,
          base.string() + ": no such corpus folder");
  const std::vector<std::string> lines = Lines(storage::ReadFile(options.manifest));
  Corpus corpus;
  corpus.layout = "manifest";
  std::map<std::string, int> music_by_path;  // canonical path -> index
  std::map<std::string, int> name_line;
  std::set<std::string> music_ids;
  bool first = true;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const std::string subject = manifest.string() + ":" + std::to_string(n + 1);
    const std::string line = Trim(lines[n]);
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    const bool parsed = SplitCsvLine(line, &fields);
    for (std::string& f : fields) f = Trim(f);
    if (first) {
      first = false;
      std::string head = fields.empty() ? "" : fields[0];
      std::transform(head.begin(), head.end(), head.begin(),
                     [](unsigned char c) { return char(std::tolower(c)); });
      if (head == "motion" || head == "motion_file") continue;  // header line
    }
    if (!parsed || fields.size() < 2 || fields.size() > 4 ||
        (fields[0].empty() && fields[1].empty())) {
      corpus.problems.push_back(
          {subject, "bad line (expected motion,music[,name[,genre]]): " + Shortened(line)});
      continue;
    }
    if (fields[0].empty()) {
      corpus.problems.push_back(
          {subject, "music without a motion: " + Shortened(fields[1]) + "; skipped"});
      continue;
    }
    if (fields[1].empty()) {
      corpus.problems.push_back(
          {subject, "motion without music: " + Shortened(fields[0]) + "; skipped"});
      continue;
    }
    const fs::path motion =
        fs::path(fields[0]).is_absolute() ? fs::path(fields[0]) : base / fields[0];
    const fs::path music =
        fs::path(fields[1]).is_absolute() ? fs::path(fields[1]) : base / fields[1];
    if (const std::string problem = NotAFile(motion, "motion"); !problem.empty()) {
      corpus.problems.push_back({subject, problem});
      continue;
    }
    if (const std::string problem = NotAFile(music, "music"); !problem.empty()) {
      corpus.problems.push_back({subject, problem});
      continue;
    }
    const std::string name =
        fields.size() > 2 && !fields[2].empty() ? fields[2] : motion.stem().string();
    const auto [at, inserted] = name_line.emplace(name, int(n + 1));
    if (!inserted) {
      corpus.problems.push_back({subject, "duplicate track name " + Shortened(name) +
                                              " (first on line " + std::to_string(at->second) +
                                              "); skipped"});
      continue;
    }
    const std::string key = fs::weakly_canonical(music, ec).string();
    auto found = music_by_path.find(key);
    if (found == music_by_path.end()) {
      std::string id = music.stem().string();
      for (int suffix = 2; music_ids.count(id); ++suffix)
        id = music.stem().string() + "_" + std::to_string(suffix);
      music_ids.insert(id);
      found = music_by_path.emplace(key, int(corpus.music.size())).first;
      corpus.music.push_back({id, "", music.string(), Display(music, base)});
    }
    MusicSource& source = corpus.music[std::size_t(found->second)];
    if (source.genre.empty() && fields.size() > 3) source.genre = fields[3];
    corpus.tracks.push_back({name, motion.string(), Display(motion, base), found->second});
  }
  SortCorpus(&corpus);
  return corpus;
}

}  // namespace

bool SplitCsvLine(const std::string& line, std::vector<std::string>* fields) {
  fields->clear();
  std::string current;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        current += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        current += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields->push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  fields->push_back(current);
  return !quoted;
}

Corpus DiscoverCorpus(const CorpusOptions& options) {
  Require(options.split == "all" || options.split == "train" || options.split == "val" ||
              options.split == "test",
          ErrorKind::kUsage, "--split must be train, val, test or all, not " + options.split);
  if (!options.manifest.empty()) {
    Require(options.split == "all", ErrorKind::kUsage,
            "--split applies to the AIST++ layout, not to a manifest");
    return ReadManifest(options);
  }
  return DiscoverAist(options);
}

}  // namespace choreo::indexer
