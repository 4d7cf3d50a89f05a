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

struct AistFolders {
  fs::path root, motions, music;
};

AistFolders CheckedAistFolders(const CorpusOptions& options) {
  AistFolders folders{fs::path(options.corpus), {}, {}};
  std::error_code ec;  // a name the file system refuses (too long) is a folder not found
  Require(fs::is_directory(folders.root, ec), ErrorKind::kNotFound,
          options.corpus + ": no such corpus folder");
  folders.motions = folders.root / "motions";
  Require(fs::is_directory(folders.motions, ec), ErrorKind::kNotFound,
          folders.motions.string() +
              ": no such folder (an AIST++ corpus keeps its motions there; for another layout "
              "pass --manifest FILE.csv)");
  folders.music =
      options.music_folder.empty() ? folders.root / "music" : fs::path(options.music_folder);
  Require(fs::is_directory(folders.music, ec), ErrorKind::kNotFound,
          folders.music.string() + ": no such music folder" +
              (options.music_folder.empty() ? " (pass --music DIR)" : ""));
  return folders;
}

// The regular files of `folder` that `keep` accepts by name, sorted.
template <typename Keep>
std::vector<fs::path> SortedFiles(const fs::path& folder, Keep keep) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && keep(entry.path().string())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// An AIST++ corpus, one motion file and then one audio file at a time.
class AistScan {
 public:
  AistScan(AistFolders folders, const std::string& split) : folders_(std::move(folders)) {
    corpus_.layout = "aist++";
    ignore_ = storage::aist::ReadIgnoreList(folders_.root.string());
    use_split_ = split != "all";
    if (use_split_) {
      const std::string split_file = storage::aist::SplitFile(folders_.root.string(), split);
      Require(fs::is_regular_file(split_file), ErrorKind::kNotFound,
              split_file + ": no such split file (needed by --split " + split + ")");
      split_ = storage::aist::ReadNameList(split_file);
    }
  }

  const AistFolders& folders() const { return folders_; }

  // Its track, and its music the first time a track uses it, unless the ignore list or the split
  // leaves it out or its music is missing.
  void AddMotion(const fs::path& file) {
    const std::string name = file.stem().string();
    const std::string display = Display(file, folders_.root);
    const std::string id = storage::aist::MusicId(name);
    if (id.empty()) {
      corpus_.problems.push_back({display,
                                  "not an AIST++ sequence name (gXX_sXX_cXX_dXX_mXXN_chXX), "
                                  "so its music is unknown; skipped"});
      return;
    }
    wanted_music_.insert(id);
    if (ignore_.count(name)) {
      ++corpus_.ignored;
      return;
    }
    if (use_split_ && !split_.count(name)) {
      ++corpus_.outside_split;
      return;
    }
    const int music = MusicIndex(id, display);
    if (music >= 0) corpus_.tracks.push_back({name, file.string(), display, music});
  }

  // Music no motion names, even one filtered out, is reported.
  void AddAudio(const fs::path& audio) {
    if (wanted_music_.count(audio.stem().string())) return;
    corpus_.problems.push_back(
        {Display(audio, folders_.root), "music without a motion: no sequence in " +
                                            folders_.motions.string() + " uses " +
                                            audio.stem().string() + "; skipped"});
  }

  Corpus Finish() {
    SortCorpus(&corpus_);
    return std::move(corpus_);
  }

 private:
  // The corpus index of music `id`, added on first use; -1 (and a problem) when it has no file.
  int MusicIndex(const std::string& id, const std::string& display) {
    if (const auto found = music_index_.find(id); found != music_index_.end()) {
      return found->second;
    }
    const fs::path audio = storage::FindAudioFile(folders_.music.string(), id);
    if (audio.empty()) {
      corpus_.problems.push_back(
          {display,
           "motion without music: no " + (folders_.music / (id + ".wav")).string() + "; skipped"});
      return -1;
    }
    const int index = int(corpus_.music.size());
    music_index_.emplace(id, index);
    corpus_.music.push_back(
        {id, storage::aist::MusicGenre(id), audio.string(), Display(audio, folders_.root)});
    return index;
  }

  AistFolders folders_;
  Corpus corpus_;
  std::set<std::string> ignore_;
  bool use_split_ = false;
  std::set<std::string> split_;
  std::set<std::string> wanted_music_;  // every id a motion names, before filtering
  std::map<std::string, int> music_index_;
};

Corpus DiscoverAist(const CorpusOptions& options) {
  AistScan scan(CheckedAistFolders(options), options.split);
  const fs::path& motions = scan.folders().motions;
  const std::vector<fs::path> motion_files = SortedFiles(
      motions, [](const std::string& path) { return storage::LowerExtension(path) == "pkl"; });
  Require(!motion_files.empty(), ErrorKind::kInvalidInput,
          motions.string() + ": no motion files (*.pkl) to index");
  for (const fs::path& file : motion_files) scan.AddMotion(file);
  for (const fs::path& audio : SortedFiles(scan.folders().music, storage::HasAudioFileExtension)) {
    scan.AddAudio(audio);
  }
  return scan.Finish();
}

// A CSV manifest (motion,music[,name[,genre]] per line), one line at a time.
class ManifestScan {
 public:
  explicit ManifestScan(const CorpusOptions& options) : manifest_(options.manifest) {
    base_ = options.corpus.empty() ? manifest_.parent_path() : fs::path(options.corpus);
    std::error_code ec;  // a name the file system refuses (too long) is a folder not found
    Require(base_.empty() || fs::is_directory(base_, ec), ErrorKind::kNotFound,
            base_.string() + ": no such corpus folder");
    corpus_.layout = "manifest";
  }

  void AddLine(std::size_t n, const std::string& text) {
    const std::string subject = manifest_.string() + ":" + std::to_string(n + 1);
    const std::string line = Trim(text);
    if (line.empty() || line[0] == '#') return;
    std::vector<std::string> fields;
    const bool parsed = SplitCsvLine(line, &fields);
    for (std::string& f : fields) f = Trim(f);
    if (IsHeader(fields)) return;
    if (!parsed || fields.size() < 2 || fields.size() > 4 ||
        (fields[0].empty() && fields[1].empty())) {
      Problem(subject, "bad line (expected motion,music[,name[,genre]]): " + Shortened(line));
    } else if (fields[0].empty()) {
      Problem(subject, "music without a motion: " + Shortened(fields[1]) + "; skipped");
    } else if (fields[1].empty()) {
      Problem(subject, "motion without music: " + Shortened(fields[0]) + "; skipped");
    } else {
      AddTrack(n, subject, fields);
    }
  }

  Corpus Finish() {
    SortCorpus(&corpus_);
    return std::move(corpus_);
  }

 private:
  // The first line that is not blank or a comment may name the columns.
  bool IsHeader(const std::vector<std::string>& fields) {
    if (!first_) return false;
    first_ = false;
    std::string head = fields.empty() ? "" : fields[0];
    std::transform(head.begin(), head.end(), head.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return head == "motion" || head == "motion_file";
  }

  void Problem(const std::string& subject, const std::string& what) {
    corpus_.problems.push_back({subject, what});
  }

  fs::path Resolve(const std::string& field) const {
    return fs::path(field).is_absolute() ? fs::path(field) : base_ / field;
  }

  void AddTrack(std::size_t n, const std::string& subject, const std::vector<std::string>& fields) {
    const fs::path motion = Resolve(fields[0]);
    const fs::path music = Resolve(fields[1]);
    for (const auto& [path, what] : {std::pair{&motion, "motion"}, std::pair{&music, "music"}}) {
      if (const std::string problem = NotAFile(*path, what); !problem.empty()) {
        return Problem(subject, problem);
      }
    }
    const std::string name =
        fields.size() > 2 && !fields[2].empty() ? fields[2] : motion.stem().string();
    const auto [at, inserted] = name_line_.emplace(name, int(n + 1));
    if (!inserted) {
      return Problem(subject, "duplicate track name " + Shortened(name) + " (first on line " +
                                  std::to_string(at->second) + "); skipped");
    }
    const int index = MusicIndex(music);
    MusicSource& source = corpus_.music[std::size_t(index)];
    if (source.genre.empty() && fields.size() > 3) source.genre = fields[3];
    corpus_.tracks.push_back({name, motion.string(), Display(motion, base_), index});
  }

  // The corpus index of the music at `music`, added on first use under an id of its own: its
  // file name, with _2, _3 ... after a name another file took.
  int MusicIndex(const fs::path& music) {
    std::error_code ec;
    const std::string key = fs::weakly_canonical(music, ec).string();
    if (const auto found = music_by_path_.find(key); found != music_by_path_.end()) {
      return found->second;
    }
    std::string id = music.stem().string();
    for (int suffix = 2; music_ids_.count(id); ++suffix) {
      id = music.stem().string() + "_" + std::to_string(suffix);
    }
    music_ids_.insert(id);
    const int index = int(corpus_.music.size());
    music_by_path_.emplace(key, index);
    corpus_.music.push_back({id, "", music.string(), Display(music, base_)});
    return index;
  }

  fs::path manifest_, base_;
  Corpus corpus_;
  bool first_ = true;
  std::map<std::string, int> music_by_path_;  // canonical path -> index
  std::map<std::string, int> name_line_;
  std::set<std::string> music_ids_;
};

Corpus ReadManifest(const CorpusOptions& options) {
  ManifestScan scan(options);
  const std::vector<std::string> lines = Lines(storage::ReadFile(options.manifest));
  for (std::size_t n = 0; n < lines.size(); ++n) scan.AddLine(n, lines[n]);
  return scan.Finish();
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
