// Dance assembly with beat multiples, the floor and inertialized seams, end to end through the
// generator on a database of click-track songs that all share one tempo (no dance synthesizer):
// songs at double and at half that tempo play their segments near their own speed, with the
// song's beats on unit boundaries or on the units' inner beats, and the pelvis stays on its floor.
#include "search/assembly.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "search/generator.h"
#include "storage/audio_file.h"
#include "tests/indexer/corpus_test_data.h"
#include "tests/search/test_database.h"
#include "tests/support/test_support.h"

namespace choreo::search {
namespace {

constexpr double kPieceBpm = 100.0;  // every piece of the database: 36-frame beats at 60 fps

// The database (built in the test's scratch folder, under 2 s) and its generator.
struct TempoFixture {
  std::string dir;
  testdata::ClickDatabase db;
  std::unique_ptr<Generator> generator;

  TempoFixture() : dir(testing::ScratchDir()) {
    db = testdata::MakeClickDatabase(dir, {kPieceBpm, kPieceBpm, kPieceBpm}, 2, 10.0);
    generator = std::make_unique<Generator>(db.index);
  }

  // A click song at `bpm` whose beats are exactly its clicks (the beat tracker may choose
  // another metrical level; this is about what the search does with the given beats).
  audio::MusicFeatures SongAt(double bpm, double seconds) const {
    const std::string path = dir + "/song-" + std::to_string(int(bpm)) + ".wav";
    indexer::testdata::WriteClickWav(path, seconds, bpm, 700.0);
    audio::MusicFeatures features = storage::AnalyzeAudioFile(path);
    features.beat_frames.clear();
    for (double t = 0.25; t * 60.0 < features.frame_count - 1; t += 60.0 / bpm) {
      features.beat_frames.push_back(int(std::lround(t * 60.0)));
    }
    return features;
  }
};

double FittingShare(const AssembledDance& s) {
  int fit = 0;
  for (const PlacedSegment& p : s.segments) fit += p.stretch >= kFitLow && p.stretch <= kFitHigh;
  return s.segments.empty() ? 0.0 : double(fit) / s.segments.size();
}

bool IsBeat(const storage::TrackRecord& track, int frame) {
  return std::binary_search(track.beat_frames.begin(), track.beat_frames.end(), frame);
}

TEST(Synthesizer, SongsAtDoubleAndHalfTheTempoPlaySegmentsNearTheirOwnSpeed) {
  const TempoFixture f;
  const storage::DatabaseIndex& index = f.generator->index();
  for (const double bpm : {2.0 * kPieceBpm, 0.5 * kPieceBpm}) {
    const audio::MusicFeatures features = f.SongAt(bpm, 20.0);
    const Generation g = f.generator->Generate(features, GenerateSettings{});
    const Generation paper = f.generator->Generate(features, PaperSettings());
    ASSERT_EQ(g.dance.segments.size(), g.song.beats.size() - 1);
    RecordProperty("share_" + std::to_string(int(bpm)), std::to_string(FittingShare(g.dance)));
    EXPECT_GE(FittingShare(g.dance), 0.85) << bpm << " BPM";
    EXPECT_LT(FittingShare(paper.dance), 0.5) << bpm << " BPM, the paper's method";
    for (std::size_t i = 0; i < g.dance.segments.size(); ++i) {
      const PlacedSegment& p = g.dance.segments[i];
      const storage::TrackRecord& track = index.tracks[p.track];
      // Each song beat starts an interval; a unit's first song beat plays a source beat.
      EXPECT_EQ(p.start_frame, g.song.beats[i]);
      EXPECT_EQ(p.end_frame, g.song.beats[i + 1]);
      if (p.part == 0) {
        EXPECT_TRUE(IsBeat(track, p.source_first_frame)) << "interval " << i;
      }
      // Half time (at double the pieces' tempo): the inner song beat is the source beat's middle.
      if (p.song_beats == 2) {
        EXPECT_EQ(bpm, 2.0 * kPieceBpm);
        const int first =
            p.part == 0 ? p.source_first_frame : g.dance.segments[i - 1].source_first_frame;
        const int last =
            p.part == 0 ? g.dance.segments[i + 1].source_last_frame : p.source_last_frame;
        EXPECT_TRUE(IsBeat(track, last));
        EXPECT_NEAR(p.part == 0 ? p.source_last_frame : p.source_first_frame, 0.5 * (first + last),
                    1.0);
      }
      // Double time (at half the tempo): two source beats, the inner one mid-interval.
      if (p.source_beats == 2) {
        EXPECT_EQ(bpm, 0.5 * kPieceBpm);
        EXPECT_TRUE(IsBeat(track, p.inner_source_beat));
        EXPECT_TRUE(IsBeat(track, p.source_last_frame));
        const double inner =
            p.start_frame + (p.inner_source_beat - p.source_first_frame) * p.stretch;
        EXPECT_NEAR(inner, 0.5 * (p.start_frame + p.end_frame), 2.0);
      }
    }
  }
}

// Mean joint speed (m per frame) of the dance over frames [frame - 1, frame + 1].
double SpeedAt(const motion::JointPositions& joints, int frame) {
  double sum = 0.0;
  for (int j = 0; j < motion::kJointCount; ++j) {
    sum += (joints.At(frame + 1, j) - joints.At(frame - 1, j)).norm() / 2.0;
  }
  return sum / motion::kJointCount;
}

TEST(Synthesizer, HalfTimeSlowsIntoItsMiddleBeatAsIntoItsOthers) {
  // At double the pieces' tempo most units are half time. With the accent the motion slows into
  // the middle song beat (by about the accent) and hurries between beats; the DP's choice, the
  // unit boundaries and everything else stay as with a uniform warp.
  const TempoFixture f;
  const audio::MusicFeatures features = f.SongAt(2.0 * kPieceBpm, 20.0);
  GenerateSettings uniform;
  uniform.assembly.half_time_accent = 0.0;
  const Generation plain = f.generator->Generate(features, uniform);
  const Generation accented = f.generator->Generate(features, GenerateSettings{});
  ASSERT_EQ(GenerateSettings{}.assembly.half_time_accent, kDefaultHalfTimeAccent);
  ASSERT_EQ(plain.dance.segments.size(), accented.dance.segments.size());
  const motion::JointPositions a = motion::ForwardKinematics(plain.dance.motion);
  const motion::JointPositions b = motion::ForwardKinematics(accented.dance.motion);
  double middle = 0.0, quarter = 0.0;
  int units = 0;
  for (std::size_t i = 0; i + 1 < accented.dance.segments.size(); ++i) {
    const PlacedSegment& p = accented.dance.segments[i];
    EXPECT_EQ(p.segment, plain.dance.segments[i].segment) << "interval " << i;
    if (p.song_beats != 2 || p.part != 0 || accented.dance.segments[i + 1].transition) continue;
    const int mid = p.end_frame, q = (p.start_frame + p.end_frame) / 2;
    middle += SpeedAt(b, mid) / SpeedAt(a, mid);
    quarter += SpeedAt(b, q) / SpeedAt(a, q);
    ++units;
  }
  ASSERT_GE(units, 10) << "half-time units";
  RecordProperty("middle_speed_ratio", std::to_string(middle / units));
  RecordProperty("quarter_speed_ratio", std::to_string(quarter / units));
  EXPECT_LT(middle / units, 0.7) << "the accent slows into the middle beat";
  EXPECT_GT(quarter / units, 1.3) << "and hurries between the beats";
}

// Farthest horizontal distance of the root from its first position.
double Wander(const motion::Motion& m) {
  double worst = 0.0;
  for (const Eigen::Vector3d& p : m.root_positions) {
    const Eigen::Vector3d d = p - m.root_positions.front();
    worst = std::max(worst, std::hypot(d.x(), d.z()));
  }
  return worst;
}

TEST(Synthesizer, TheDanceStaysOnItsFloorAtAnySongLength) {
  // The test dances walk forward 0.1 m/s; a minute of them wanders far without the floor.
  const TempoFixture f;
  const audio::MusicFeatures features = f.SongAt(kPieceBpm * 1.07, 60.0);
  const Generation g = f.generator->Generate(features, GenerateSettings{});
  GenerateSettings no_floor;
  no_floor.assembly.floor_radius = 0.0;
  const Generation free = f.generator->Generate(features, no_floor);
  RecordProperty("wander", std::to_string(Wander(g.dance.motion)));
  RecordProperty("wander_without_floor", std::to_string(Wander(free.dance.motion)));
  EXPECT_GT(Wander(free.dance.motion), 2.0 * kDefaultFloorRadius);
  EXPECT_LE(Wander(g.dance.motion), kDefaultFloorRadius + 0.25);
}

TEST(Synthesizer, BadSettingsNameTheirOption) {
  const auto message = [](const AssemblySettings& s) {
    try {
      s.Validate();
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  AssemblySettings s;
  s.half_life_seconds = 0.0;
  EXPECT_NE(message(s).find("--seam-half-life"), std::string::npos) << message(s);
  s = AssemblySettings{};
  s.floor_radius = -1.0;
  EXPECT_NE(message(s).find("--floor-radius"), std::string::npos) << message(s);
  s = AssemblySettings{};
  s.floor_pull = 0.0;
  EXPECT_NE(message(s).find("--floor-pull"), std::string::npos) << message(s);
  for (const double accent : {-0.1, 0.95}) {
    s = AssemblySettings{};
    s.half_time_accent = accent;
    EXPECT_NE(message(s).find("--half-time-accent"), std::string::npos) << message(s);
  }
}

}  // namespace
}  // namespace choreo::search
