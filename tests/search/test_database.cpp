#include "tests/search/test_database.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/progress.h"
#include "indexer/index_builder.h"
#include "indexer/synthetic_corpus.h"
#include "tests/support/test_support.h"

namespace choreo::search::testdata {
namespace {
namespace fs = std::filesystem;

constexpr const char* kVersion = "search-testdb-v1";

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
  // The scratch area's root: the parent of a per-test scratch folder.
  const fs::path root = fs::path(choreo::testing::ScratchDir()).parent_path() / kVersion;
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
      indexer::SyntheticCorpusSettings corpus;
      corpus.plan.songs = 40;
      corpus.plan.dances_per_song = 2;
      corpus.plan.seconds = 12.0;
      corpus.plan.seed = 7;
      indexer::WriteSyntheticCorpus(t.corpus, corpus, progress);
      indexer::IndexSettings index;
      index.corpus.corpus = t.corpus;
      index.corpus.split = "train";
      index.output = t.database;
      index.codebook.clusters = 16;
      index.codebook.pca_dim = 12;
      indexer::BuildDatabase(index, progress);
      std::ofstream(root / "done") << kVersion << "\n";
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

std::string StyleOf(const std::string& music_file) {
  const std::string stem = fs::path(music_file).stem().string();  // mBR3
  return stem.size() >= 3 ? stem.substr(1, 2) : stem;
}

}  // namespace choreo::search::testdata
