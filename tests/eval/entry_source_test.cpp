// eval/entry_source: the motions Evaluate pulls, with FK joints, beats and junctions attached.
#include "eval/entry_source.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/motion/forward_kinematics.h"
#include "storage/motion_io.h"
#include "tests/eval/eval_test_util.h"
#include "tests/storage/database_test_data.h"
#include "tests/support/random_motion.h"
#include "tests/support/test_support.h"

namespace choreo::eval {
namespace {

TEST(EntrySource, LoadsFilesWithTheirSongsBeatsAndTheirJunctions) {
  const std::string dir = testing::ScratchDir();
  const motion::Motion dance = testing::RandomMotion(50, 3);
  storage::WriteMotion(dir + "/a.pkl", dance);
  storage::WriteMotion(dir + "/b.pkl", testing::RandomMotion(40, 4));
  MotionEntry a = FileEntry(dir + "/a.pkl"), b = FileEntry(dir + "/b.pkl");
  a.music = "song.wav";
  a.provenance = dir + "/a.provenance.json";
  DanceProvenance p;
  p.junctions = {{10, true}, {30, false}};
  const EntrySource source({a, b}, {p}, {{"song.wav", {0, 20, 40}}});
  ASSERT_EQ(source.size(), 2);

  const metrics::EvaluationMotion m = source.Load(0);
  EXPECT_EQ(m.name, dir + "/a.pkl");
  EXPECT_EQ(m.fps, 60.0);
  const motion::JointPositions fk = motion::ForwardKinematics(storage::ReadMotion(dir + "/a.pkl"));
  EXPECT_EQ(m.joints.frames, 50);
  EXPECT_EQ(m.joints.xyz, fk.xyz);
  ASSERT_TRUE(m.music_beats && m.junctions);
  EXPECT_EQ(*m.music_beats, (std::vector<int>{0, 20, 40}));
  ASSERT_EQ(m.junctions->size(), 2u);
  EXPECT_TRUE((*m.junctions)[0].transition);

  const metrics::EvaluationMotion other = source.Load(1);  // no song, no provenance
  EXPECT_EQ(other.joints.frames, 40);
  EXPECT_FALSE(other.music_beats);
  EXPECT_FALSE(other.junctions);
}

TEST(EntrySource, DatabaseTracksCarryTheirStoredBeats) {
  const std::string dir = testing::ScratchDir();
  storage::testdata::WriteSmallDatabase(dir + "/db");
  const std::vector<MotionEntry> entries = DatabaseEntries(dir + "/db");
  const EntrySource source(entries, {}, {});
  ASSERT_EQ(source.size(), 3);
  for (int i = 0; i < source.size(); ++i) {
    const metrics::EvaluationMotion m = source.Load(i);
    const storage::TrackRecord& track = entries[std::size_t(i)].database->tracks[std::size_t(i)];
    EXPECT_EQ(m.joints.frames, track.frame_count);
    ASSERT_TRUE(m.music_beats);
    EXPECT_EQ(*m.music_beats, track.beat_frames);
  }
}

}  // namespace
}  // namespace choreo::eval
