// eval/seam_junctions: one rule for which piece starts are junctions and which needed a
// transition, from in-process pieces and from a provenance file.
#include "eval/seam_junctions.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "tests/eval/eval_test_util.h"
#include "tests/support/test_support.h"

namespace choreo::eval {
namespace {
using nlohmann::json;
using testutil::ExpectError;

storage::ProvenancePiece Piece(int start, std::string track, int first, int last, int transition) {
  storage::ProvenancePiece p;
  p.start_frame = start;
  p.track = std::move(track);
  p.source_first_frame = first;
  p.source_last_frame = last;
  p.transition = transition;
  return p;
}

// Which junctions are seams is storage::IsSeam (tests/storage/provenance_test.cpp); here, that
// every piece start after the first is a junction, once, in output order.
TEST(SeamJunctions, EveryPieceStartAfterTheFirstIsAJunctionMarkedByTheSeamRule) {
  const std::vector<metrics::Junction> j = JunctionsOf({
      Piece(300, "b", 50, 80, -1),                           // given out of order: sorted by start
      Piece(0, "a", 0, 20, -1), Piece(20, "a", 20, 40, -1),  // continues a: shared boundary frame
      Piece(40, "a", 41, 60, -1),                            // skips a frame of a
      Piece(60, "b", 60, 80, -1),                            // another track
      Piece(60, "b", 60, 80, -1),                            // the same start again: one junction
      Piece(80, "", -1, -1, -1),   // source unknown, not stated: no transition
      Piece(100, "", -1, -1, 1),   // stated
      Piece(200, "b", 80, 90, 0),  // stated false, the source before it unknown
  });
  ASSERT_EQ(j.size(), 7u);
  const int frames[] = {20, 40, 60, 80, 100, 200, 300};
  const bool transition[] = {false, true, true, false, true, false, true};
  for (std::size_t i = 0; i < j.size(); ++i) {
    EXPECT_EQ(j[i].frame, frames[i]) << i;
    EXPECT_EQ(j[i].transition, transition[i]) << i;
  }
  EXPECT_TRUE(JunctionsOf({}).empty());
  EXPECT_TRUE(JunctionsOf({Piece(0, "a", 0, 10, 1)}).empty());
}

TEST(SeamJunctions, ReadsAProvenanceFileAndItsSongBesideIt) {
  const std::string dir = testing::ScratchDir();
  std::filesystem::create_directories(dir + "/out");
  const json provenance = {
      {"song", "../song-that-is-not-in-the-current-folder.wav"},
      {"segments",
       {{{"start_frame", 10},
         {"track", "x"},
         {"source_first_frame", 10},
         {"source_last_frame", 30}},
        {{"start_frame", 30},
         {"track", "x"},
         {"source_first_frame", 30},
         {"source_last_frame", 50}},
        {{"start_frame", 50},
         {"track", "y"},
         {"source_first_frame", 0},
         {"source_last_frame", 9}}}},
      {"fills", {{{"start_frame", 0}, {"track", nullptr}, {"transition", false}}}}};
  std::ofstream(dir + "/out/d.provenance.json") << provenance.dump();
  const DanceProvenance p = ReadDanceProvenance(dir + "/out/d.provenance.json");
  EXPECT_EQ(p.song, dir + "/out/../song-that-is-not-in-the-current-folder.wav");
  ASSERT_EQ(p.junctions.size(), 3u);
  EXPECT_EQ(p.junctions[0].frame, 10);
  EXPECT_FALSE(p.junctions[0].transition);  // after the fill, source unknown
  EXPECT_FALSE(p.junctions[1].transition);
  EXPECT_TRUE(p.junctions[2].transition);
}

TEST(SeamJunctions, MalformedProvenanceNamesTheFileAndTheKey) {
  const std::string dir = testing::ScratchDir();
  std::ofstream(dir + "/a.json") << "[1, 2]";
  ExpectError([&] { ReadDanceProvenance(dir + "/a.json"); }, ErrorKind::kFormat, "a.json");
  std::ofstream(dir + "/b.json") << R"({"segments": {"start_frame": 1}})";
  ExpectError([&] { ReadDanceProvenance(dir + "/b.json"); }, ErrorKind::kFormat, "\"segments\"");
  std::ofstream(dir + "/c.json")
      << R"({"segments": [], "fills": [{"start_frame": 0}, {"track": 1}]})";
  ExpectError([&] { ReadDanceProvenance(dir + "/c.json"); }, ErrorKind::kFormat, "fills[1]");
}

}  // namespace
}  // namespace choreo::eval
