// `choreo index` killed with SIGKILL mid-build: the rerun finishes the job, redoes no finished
// shard, and yields the same database as an uninterrupted build.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include "storage/database_schema.h"
#include "storage/file_util.h"
#include "tests/indexer/corpus_test_data.h"
#include "tests/support/test_support.h"

extern char** environ;

namespace choreo::indexer {
namespace {
namespace fs = std::filesystem;

pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<std::string> all = {testing::ChoreoBinary()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0);
  return pid;
}

// Finished shards (final names, with the build record written after each, without which a rerun
// rebuilds the shard) with their inode and mtime.
std::map<std::string, std::pair<ino_t, std::int64_t>> FinishedShards(const std::string& db) {
  std::map<std::string, std::pair<ino_t, std::int64_t>> shards;
  if (!fs::is_directory(db)) return shards;
  for (const auto& e : fs::directory_iterator(db)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("shard-", 0) == 0 && name.size() == 14 && e.path().extension() == ".h5" &&
        fs::exists(storage::schema::BuildRecordPath(db, std::stoi(name.substr(6, 5))))) {
      struct stat st;
      ::stat(e.path().c_str(), &st);
      shards[name] = {st.st_ino, std::int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
    }
  }
  return shards;
}

// Starts a build and SIGKILLs it as soon as `ready` holds (polled every millisecond). Returns
// false if the build finished first.
template <typename Ready>
bool KillWhen(const std::vector<std::string>& args, const std::string& db, Ready ready) {
  const pid_t pid = Spawn(args);
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return false;  // finished before the moment came
    if (ready()) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return !fs::exists(db + "/manifest.json");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  ADD_FAILURE() << "the build neither finished nor reached the kill point";
  return false;
}

TEST(Resume, SigkillMidBuildThenRerunEqualsAnUninterruptedBuild) {
  const std::string dir = testing::ScratchDir();
  const std::string corpus = dir + "/corpus";
  // Eight tracks of 8 s, one shard each: pass 2 takes a while after the first shard lands.
  testdata::WriteAistCorpus(corpus, {2, 4, 8.0});
  const auto args = [&](const std::string& db) {
    return std::vector<std::string>{"index", corpus, "-o", db,  "--clusters",     "8",
                                    "--pca", "6",    "-j", "2", "--shard-frames", "480"};
  };
  const testing::RunResult reference = testing::RunChoreo(args(dir + "/reference"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  ASSERT_EQ(FinishedShards(dir + "/reference").size(), 8u);

  const std::string db = dir + "/db";
  // Killed during pass 1 (as soon as the first cache entry exists): no shard yet.
  const bool early = KillWhen(args(db), db, [&] { return fs::exists(db + "/.cache"); });
  if (early) {
    EXPECT_TRUE(FinishedShards(db).empty());
  }
  // The rerun after that, killed right after its first shard is complete (a retry starts afresh
  // in case the machine was too quick for the poll).
  bool mid = false;
  for (int attempt = 0; attempt < 3 && !mid; ++attempt) {
    if (attempt > 0) fs::remove_all(db);
    mid = KillWhen(args(db), db, [&] { return !FinishedShards(db).empty(); });
  }
  ASSERT_TRUE(mid) << "could not catch the build between its first shard and its manifest";
  const auto finished = FinishedShards(db);
  ASSERT_FALSE(finished.empty());

  const testing::RunResult rerun = testing::RunChoreo(args(db));
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.out.find(std::to_string(finished.size()) + " kept from an earlier build"),
            std::string::npos)
      << rerun.out;
  const auto after = FinishedShards(db);
  for (const auto& [name, identity] : finished) {
    ASSERT_TRUE(after.count(name)) << name;
    EXPECT_EQ(after.at(name), identity) << name << " was redone";
  }
  ASSERT_EQ(after.size(), 8u);
  for (const auto& [name, identity] : after) {
    EXPECT_EQ(storage::ReadFile(db + "/" + name), storage::ReadFile(dir + "/reference/" + name))
        << name;
  }
  EXPECT_EQ(storage::ReadFile(db + "/manifest.json"),
            storage::ReadFile(dir + "/reference/manifest.json"));
  for (const auto& e : fs::recursive_directory_iterator(db)) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << "left behind: " << e.path();
  }
}

}  // namespace
}  // namespace choreo::indexer
