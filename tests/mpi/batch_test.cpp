// `mpirun -n R choreo batch` (search/distributed_batch.h): the songs' outputs are byte-identical
// to one process for R = 1, 2, 3, one batch-summary.json lists every song in order, and a rerun
// at another R skips every finished song.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "tests/mpi/mpi_run.h"
#include "tests/support/test_support.h"

namespace choreo::testing {
namespace {
namespace fs = std::filesystem;

nlohmann::json SummaryOf(const std::string& folder) {
  return nlohmann::json::parse(FileBytes(fs::path(folder) / "batch-summary.json"));
}

TEST(MpiBatch, OutputsAreByteIdenticalForOneTwoAndThreeRanksAndRerunsSkip) {
  CHOREO_REQUIRE_MPIRUN();
  const std::string dir = ScratchDir(), corpus = dir + "/corpus", db = dir + "/db";
  ASSERT_EQ(RunChoreo({"synth", "-q", "-o", corpus, "--songs", "5", "--dances-per-song", "2",
                       "--seconds", "10", "--seed", "5"})
                .exit_code,
            0);
  ASSERT_EQ(RunChoreo({"index", "-q", corpus, "-o", db, "--split", "all"}).exit_code, 0);
  // Provenance names the output path, so every run writes to the same folder, moved aside after.
  const std::string out = dir + "/out";
  const std::string batch = " batch -q '" + db + "' '" + corpus + "/music' -o '" + out + "'";
  const RunResult single = RunShell("'" + ChoreoBinary() + "'" + batch + " -j 2");
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const nlohmann::json expected = SummaryOf(out);
  ASSERT_EQ(expected["generated"], 5);
  fs::rename(out, dir + "/single");
  fs::remove(dir + "/single/batch-summary.json");  // timings differ from run to run

  for (int ranks : {1, 2, 3}) {
    const RunResult run = RunShell(MpirunChoreo(ranks) + batch + " -j 1");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json summary = SummaryOf(out);
    EXPECT_EQ(summary["generated"], 5) << ranks << " ranks";
    ASSERT_EQ(summary["songs"].size(), expected["songs"].size());
    for (std::size_t i = 0; i < summary["songs"].size(); ++i) {
      EXPECT_EQ(summary["songs"][i]["song"], expected["songs"][i]["song"]);
      EXPECT_EQ(summary["songs"][i]["frames"], expected["songs"][i]["frames"]);
    }
    if (ranks == 3) {  // a rerun at another number of ranks has nothing left to do
      const RunResult rerun = RunShell(MpirunChoreo(2) + batch + " -j 1");
      ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
      EXPECT_EQ(SummaryOf(out)["skipped"], 5);
      EXPECT_EQ(SummaryOf(out)["generated"], 0);
    }
    fs::remove(out + "/batch-summary.json");
    ExpectSameFiles(dir + "/single", out);
    fs::remove_all(out);
  }
}

}  // namespace
}  // namespace choreo::testing
