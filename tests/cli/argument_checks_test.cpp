// cli/argument_checks: no command writes over its inputs or into a database, outputs have the
// extension of what is written, and numeric options are checked with readable ranges (exit 2).
#include <gtest/gtest.h>

#include <filesystem>

#include "storage/file_util.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {

namespace fs = std::filesystem;
using testing::RunChoreo;

// A dance, a song and a small database, made once per test.
struct Inputs {
  std::string dir, dance, song, database;
};

Inputs MakeInputs(bool with_database) {
  Inputs in;
  in.dir = testing::ScratchDir();
  in.dance = in.dir + "/m.pkl";
  in.song = in.dir + "/s.wav";
  testing::WriteSyntheticDance(in.dance, 120);
  testing::WriteSyntheticSong(in.song, 3.0);
  if (with_database) {
    in.database = in.dir + "/db";
    const auto synth = RunChoreo({"synth", "-q", "-o", in.dir + "/corpus", "--songs", "2",
                                  "--dances-per-song", "1", "--seconds", "3"});
    EXPECT_EQ(synth.exit_code, 0) << synth.err;
    const auto index = RunChoreo(
        {"index", "-q", in.dir + "/corpus", "-o", in.database, "--clusters", "4", "--pca", "4"});
    EXPECT_EQ(index.exit_code, 0) << index.err;
  }
  return in;
}

// Runs `args`, expects a usage error whose message holds every one of `words`, and that
// `unchanged` keeps its bytes.
void ExpectRefused(const std::vector<std::string>& args, const std::vector<std::string>& words,
                   const std::string& unchanged = "") {
  const std::string before = unchanged.empty() ? "" : storage::ReadFile(unchanged);
  const auto result = RunChoreo(args);
  std::string command;
  for (const std::string& a : args) command += a + " ";
  EXPECT_EQ(result.exit_code, 2) << command << "\n" << result.out << result.err;
  for (const std::string& w : words) {
    EXPECT_NE(result.err.find(w), std::string::npos) << command << ": " << w << " not in\n"
                                                     << result.err;
  }
  if (!unchanged.empty()) {
    EXPECT_EQ(storage::ReadFile(unchanged), before) << command;
  }
}

TEST(ArgumentChecks, AnOutputThatIsAnInputIsRefusedNamingBoth) {
  const Inputs in = MakeInputs(/*with_database=*/false);
  const std::string bvh = in.dir + "/m.bvh";
  ASSERT_EQ(RunChoreo({"convert", in.dance, bvh}).exit_code, 0);
  ExpectRefused({"convert", bvh, bvh}, {bvh, "IN"}, bvh);
  ExpectRefused({"convert", in.dance, "-o", in.dir + "/./m.pkl"}, {"m.pkl", "IN " + in.dance},
                in.dance);
  // A hard link is the same file under another name: same device and inode.
  fs::create_hard_link(bvh, in.dir + "/link.bvh");
  ExpectRefused({"convert", bvh, in.dir + "/link.bvh"}, {"link.bvh", bvh}, bvh);
}

TEST(ArgumentChecks, GenerateNeverWritesOverItsInitPoseOrIntoTheDatabase) {
  const Inputs in = MakeInputs(/*with_database=*/true);
  const std::string bvh = in.dir + "/m.bvh";
  ASSERT_EQ(RunChoreo({"convert", in.dance, bvh}).exit_code, 0);
  ExpectRefused({"generate", in.database, in.song, "-o", bvh, "--init-pose", bvh},
                {bvh, "--init-pose"}, bvh);
  ExpectRefused({"generate", in.database, in.song, "-o", bvh, "--init-pose", bvh + ":3"},
                {bvh, "--init-pose"}, bvh);
  const std::string shard = in.database + "/shard-00000.h5";
  ExpectRefused({"generate", in.database, in.song, "-o", shard}, {shard, "dance database"}, shard);
  ExpectRefused({"generate", in.database, in.song, "-o", in.dir + "/g.bvh", "--preview", in.song},
                {"--preview", ".html"}, in.song);
  ExpectRefused({"batch", in.database, in.song, "-o", in.database}, {"is the input DB"});
  ExpectRefused({"batch", in.database, in.song, "-o", in.database + "/dances"}, {"dance database"});
  ExpectRefused({"index", in.dir + "/corpus", "-o", in.database + "/inner"}, {"dance database"});
  ExpectRefused({"synth", "-o", in.database + "/corpus"}, {"dance database"});
  // Rebuilding a database where it is stays allowed.
  EXPECT_EQ(RunChoreo({"index", "-q", in.dir + "/corpus", "-o", in.database, "--clusters", "4",
                       "--pca", "4"})
                .exit_code,
            0);
}

TEST(ArgumentChecks, AnOutputMustHaveTheExtensionOfWhatIsWritten) {
  const Inputs in = MakeInputs(/*with_database=*/false);
  ExpectRefused({"analyze", in.song, "-o", in.song}, {in.song, ".h5"}, in.song);
  ExpectRefused({"render", in.dance, "-o", in.dir + "/x.jpg"}, {"x.jpg", ".png"});
  EXPECT_FALSE(fs::exists(in.dir + "/x.jpg"));
  ExpectRefused({"render", in.dance, "-o", in.dance}, {".png"}, in.dance);
  ExpectRefused({"preview", in.dance, "--song", in.song, "-o", in.song}, {".html"}, in.song);
  ExpectRefused({"eval", "--pred", in.dance, "--gt", in.dance, "--json", in.dance}, {".json"},
                in.dance);
}

TEST(ArgumentChecks, NumericOptionsStateTheirRangeReadably) {
  const Inputs in = MakeInputs(/*with_database=*/false);
  ExpectRefused({"analyze", in.song, "--bpm", "0.000001"}, {"--bpm", "10..1000", "0.000001"});
  ExpectRefused({"analyze", in.song, "--bpm", "0"}, {"--bpm", "10..1000"});
  ExpectRefused({"analyze", in.song, "--start-bpm", "1e300"}, {"--start-bpm", "10..1000"});
  const std::string out = in.dir + "/o.bvh";
  ExpectRefused({"convert", in.dance, out, "--fps", "0"}, {"--fps", "1..1000"});
  ExpectRefused({"convert", in.dance, out, "--input-fps", "0"}, {"--input-fps", "1..1000"});
  ExpectRefused({"convert", in.dance, out, "--fps", "1e-9"}, {"--fps", "1..1000"});
  EXPECT_FALSE(fs::exists(out));
  // No 300-digit bound, and a long value is echoed shortened.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"render", in.dance, "-o", in.dir + "/r.png", "--every", "0"},
        std::vector<std::string>{"render", in.dance, "-o", in.dir + "/r.png", "--fps", "-1"},
        std::vector<std::string>{"render", in.dance, "-o", in.dir + "/r.png", "--every",
                                 std::string(400, '9')}}) {
    const auto result = RunChoreo(args);
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_LT(result.err.size(), 200u) << result.err;
    EXPECT_EQ(result.err.find("0000000000"), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find("9999999999999999999999999"), std::string::npos) << result.err;
  }
}

}  // namespace
}  // namespace choreo
