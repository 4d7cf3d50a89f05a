// `mpirun -n R choreo index` (indexer/distributed_build.h): the database is byte-identical to a
// single process for R = 1, 2, 3; a failing rank stops the job naming itself and the file, with no
// manifest, and the rerun keeps the finished shards; a killed job resumes at another R.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/mpi/mpi_run.h"
#include "tests/support/test_support.h"

namespace choreo::testing {
namespace {
namespace fs = std::filesystem;

// 10 songs of 24 s: 14 410 music frames, more than three 4096-row blocks, so at R = 3 every rank
// computes some blocks of the z-score, covariance and Lloyd reductions.
std::string MakeCorpus(const std::string& dir) {
  const std::string corpus = dir + "/corpus";
  const RunResult synth = RunChoreo({"synth", "-q", "-o", corpus, "--songs", "10",
                                     "--dances-per-song", "2", "--seconds", "24", "--seed", "3"});
  EXPECT_EQ(synth.exit_code, 0) << synth.err;
  return corpus;
}

std::string IndexArgs(const std::string& corpus, const std::string& db) {
  return " index -q '" + corpus + "' -o '" + db + "' --split all --shard-frames 1500";
}

// Gives `db` the pass-1 cache of `from`, so a test's later builds skip the music analysis.
void CopyCache(const std::string& from, const std::string& db) {
  fs::create_directories(db);
  fs::copy(from + "/.cache", db + "/.cache", fs::copy_options::recursive);
}

// The reference: one process, two threads, no MPI.
std::string SingleProcessDatabase(const std::string& dir, const std::string& corpus) {
  const std::string db = dir + "/single";
  const RunResult run = RunShell("'" + ChoreoBinary() + "'" + IndexArgs(corpus, db) + " -j 2");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return db;
}

TEST(MpiIndex, DatabaseIsByteIdenticalForOneTwoAndThreeRanks) {
  CHOREO_REQUIRE_MPIRUN();
  const std::string dir = ScratchDir(), corpus = MakeCorpus(dir);
  const std::string single = SingleProcessDatabase(dir, corpus);
  for (int ranks : {1, 2, 3}) {
    const std::string db = dir + "/ranks" + std::to_string(ranks);
    // At R = 2 the ranks analyse the music themselves; at 1 and 3 they share out cache loads.
    if (ranks != 2) CopyCache(single, db);
    // At R = 2 every rank also reports its phases (docs/scale.md), which changes no byte.
    const std::string times = ranks == 2 ? "CHOREO_RANK_TIMES=1 " : "";
    const RunResult run = RunShell(times + MpirunChoreo(ranks) + IndexArgs(corpus, db) + " -j 1");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    ExpectSameFiles(single, db);
    if (ranks != 2) continue;
    for (const char* line :
         {"rank 0 of 2: MPI_Init", "rank 1 of 2: pass 1 scan", "rank 1 of 2: pass 1 share",
          "rank 0 of 2: codebook", "rank 1 of 2: pass 2 write", "rank 0 of 2: MPI_Finalize"}) {
      EXPECT_NE(run.err.find(line), std::string::npos) << line << " missing from:\n" << run.err;
    }
  }
}

TEST(MpiIndex, FailingRankStopsTheJobWithoutManifestAndTheRerunKeepsItsShards) {
  CHOREO_REQUIRE_MPIRUN();
  const std::string dir = ScratchDir(), corpus = MakeCorpus(dir);
  const std::string single = SingleProcessDatabase(dir, corpus);
  // Shards go out in turn, so at R = 2 rank 1 writes shards 1, 3, ... in order: a folder in
  // place of shard 3 fails it after it wrote shard 1.
  const std::string db = dir + "/db";
  CopyCache(single, db);
  fs::create_directories(db + "/shard-00003.h5/blocker");
  const RunResult failed = RunShell(MpirunChoreo(2) + IndexArgs(corpus, db) + " -j 1");
  EXPECT_EQ(failed.exit_code, 1);
  EXPECT_NE(failed.err.find("rank 1 of 2"), std::string::npos) << failed.err;
  EXPECT_NE(failed.err.find("shard-00003.h5"), std::string::npos) << failed.err;
  EXPECT_FALSE(fs::exists(db + "/manifest.json"));
  EXPECT_TRUE(fs::exists(db + "/shard-00001.h5"));

  fs::remove_all(db + "/shard-00003.h5");
  const RunResult rerun = RunShell(MpirunChoreo(3) + IndexArgs(corpus, db) + " -j 1");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_EQ(rerun.out.find(" 0 kept from an earlier build"), std::string::npos) << rerun.out;
  ExpectSameFiles(single, db);
}

TEST(MpiIndex, UnreadableFileUnderStrictStopsTheJobNamingTheRankAndTheFile) {
  CHOREO_REQUIRE_MPIRUN();
  const std::string dir = ScratchDir(), corpus = dir + "/corpus", db = dir + "/db";
  ASSERT_EQ(RunChoreo({"synth", "-q", "-o", corpus, "--songs", "3", "--dances-per-song", "2",
                       "--seconds", "8", "--seed", "4"})
                .exit_code,
            0);
  std::string broken;
  for (const auto& entry : fs::directory_iterator(corpus + "/motions")) {
    broken = entry.path().string();
    break;
  }
  ASSERT_FALSE(broken.empty());
  std::ofstream(broken, std::ios::trunc) << "not a pickle";
  const RunResult run = RunShell(MpirunChoreo(2) + " index -q '" + corpus + "' -o '" + db +
                                 "' --split all --strict -j 1");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(" of 2: "), std::string::npos) << run.err;  // "rank R of 2: ..."
  EXPECT_NE(run.err.find(fs::path(broken).filename().string()), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(db + "/manifest.json"));
}

TEST(MpiIndex, KilledJobRerunWithOtherRanksGivesTheSameDatabase) {
  CHOREO_REQUIRE_MPIRUN();
  const std::string dir = ScratchDir(), corpus = MakeCorpus(dir);
  // The same settings uninterrupted, in one process.
  const std::string fresh = dir + "/fresh", db = dir + "/db";
  ASSERT_EQ(
      RunShell("'" + ChoreoBinary() + "'" + IndexArgs(corpus, fresh) + " -j 2 --gzip 9").exit_code,
      0);
  CopyCache(fresh, db);
  // SIGKILL to mpirun and its ranks at once, as a scheduler ends a job, once the first shard is
  // on disk (deflate level 9 slows pass 2 so the kill lands inside it).
  const std::string slow = IndexArgs(corpus, db) + " -j 1 --gzip 9";
  const RunResult killed =
      RunShell(MpirunChoreo(2) + slow + " & job=$!; while [ ! -e '" + db +
               "/shard-00000.h5' ] && kill -0 $job 2>/dev/null; do sleep 0.02; done; "
               "kill -9 $(pgrep -P $job) $job; wait $job");
  EXPECT_EQ(killed.exit_code, 137) << killed.err;
  ASSERT_FALSE(fs::exists(db + "/manifest.json")) << "the job finished before the kill";

  const RunResult rerun = RunShell(MpirunChoreo(3) + slow);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_EQ(rerun.out.find(" 0 kept from an earlier build"), std::string::npos) << rerun.out;
  ExpectSameFiles(fresh, db);
}

}  // namespace
}  // namespace choreo::testing
