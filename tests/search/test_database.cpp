#include "tests/search/test_database.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/progress.h"
#include "indexer/index_builder.h"
#include "synth/corpus_writer.h"
#include "synth/dance_synthesizer.h"
#include "synth/music_synthesizer.h"
#include "tests/indexer/corpus_test_data.h"
#include "tests/support/test_support.h"

namespace choreo::search::testdata {
namespace {
namespace fs = std::filesystem;

constexpr const char* kVersion = "search-testdb-v1";

// FNV-1a over bytes.
void Hash(std::uint64_t* h, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) *h = (*h ^ bytes[i]) * 1099511628211ull;
}

// The cache's name: the version and a fingerprint of what the synthesizers make now (two
// seconds of music and dance of every style, and the database schema), so a change to the
// music, the dances or the schema builds a fresh database instead of reusing a stale one.
std::string CacheName() {
  std::uint64_t h = 14695981039346656037ull;
  const int schema = storage::kDatabaseSchemaVersion;
  Hash(&h, &schema, sizeof schema);
  for (int style = 0; style < static_cast<int>(synth::MusicStyles().size()); ++style) {
    synth::SongSpec song;
    song.style = style, song.bpm = 100.0, song.seconds = 2.0, song.seed = 7;
    const synth::Song music = synth::SynthesizeSong(song);
    Hash(&h, music.samples.data(), music.samples.size() * sizeof(float));
    synth::DanceSpec dance;
    dance.style = style, dance.beat_times = music.beat_times, dance.seconds = 2.0, dance.seed = 7;
    const motion::Motion m = synth::SynthesizeDance(dance).motion;
    for (const Eigen::Vector3d& p : m.root_positions) Hash(&h, p.data(), 3 * sizeof(double));
    for (const Eigen::Quaterniond& q : m.local_rotations)
      Hash(&h, q.coeffs().data(), 4 * sizeof(double));
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string(kVersion) + "-" + hex;
}

// An exclusive lock on a file for the life of the object.
class FileLock {
 public:
  explicit FileLock(const std::string& path) : fd_(open(path.c_str(), O_CREAT | O_RDWR, 0644)) {
    if (fd_ >= 0) flock(fd_, LOCK_EX);
  }
  ~FileLock() {
    if (fd_ >= 0) {
      flock(fd_, LOCK_UN);
      close(fd_);
    }
  }

 private:
  int fd_;
};

TestDatabase Make() {
  // Shared by every test that uses it, beside the per-test scratch folders.
  const std::string name = CacheName();
  const fs::path root = fs::path(choreo::testing::ScratchRoot()) / name;
  fs::create_directories(root);
  TestDatabase t;
  t.corpus = (root / "corpus").string();
  t.database = (root / "db").string();
  {
    FileLock lock((root / "lock").string());
    if (!fs::exists(root / "done")) {
      fs::remove_all(root / "corpus");
      fs::remove_all(root / "db");
      NullProgress progress;
      synth::SyntheticCorpusSettings corpus;
      corpus.plan.songs = 40;
      corpus.plan.dances_per_song = 2;
      corpus.plan.seconds = 12.0;
      corpus.plan.seed = 7;
      synth::WriteSyntheticCorpus(t.corpus, corpus, progress);
      indexer::IndexSettings index;
      index.corpus.corpus = t.corpus;
      index.corpus.split = "train";
      index.output = t.database;
      index.codebook.clusters = 16;
      index.codebook.pca_dim = 12;
      indexer::BuildDatabase(index, progress);
      std::ofstream(root / "done") << name << "\n";
    }
  }
  const nlohmann::json manifest =
      nlohmann::json::parse(std::ifstream(fs::path(t.corpus) / "synth.json"));
  for (const auto& m : manifest["music"]) {
    const std::string file = (fs::path(t.corpus) / m["file"].get<std::string>()).string();
    (m["split"] == "train" ? t.trained : t.held_out).push_back(file);
  }
  t.index = std::make_shared<const storage::DatabaseIndex>(storage::ReadDatabaseIndex(t.database));
  return t;
}

}  // namespace

const TestDatabase& SharedDatabase() {
  static const TestDatabase database = Make();
  return database;
}

ClickDatabase MakeClickDatabase(const std::string& dir, const std::vector<double>& bpms,
                                int dances_per_song, double seconds) {
  namespace corpus = indexer::testdata;
  ClickDatabase c;
  c.corpus = dir + "/click-corpus";
  c.database = dir + "/click-db";
  for (int s = 0; s < static_cast<int>(bpms.size()); ++s) {
    const std::string song = c.corpus + "/music/" + corpus::SongId(s) + ".wav";
    corpus::WriteClickWav(song, seconds, bpms[s], 330.0 * (1 + s % 4));
    c.songs.push_back(song);
    for (int d = 0; d < dances_per_song; ++d) {
      corpus::WriteDancePickle(c.corpus + "/motions/" + corpus::DanceName(s, d) + ".pkl",
                               int(seconds * 60), s * 10 + d);
    }
  }
  NullProgress progress;
  indexer::IndexSettings index;
  index.corpus.corpus = c.corpus;
  index.output = c.database;
  index.codebook.clusters = 8;
  index.codebook.pca_dim = 6;
  indexer::BuildDatabase(index, progress);
  c.index = std::make_shared<const storage::DatabaseIndex>(storage::ReadDatabaseIndex(c.database));
  return c;
}

std::string StyleOf(const std::string& music_file) {
  const std::string stem = fs::path(music_file).stem().string();  // mBR3
  return stem.size() >= 3 ? stem.substr(1, 2) : stem;
}

const Generator& SharedGenerator() {
  static const Generator generator(SharedDatabase().index);
  return generator;
}

}  // namespace choreo::search::testdata
