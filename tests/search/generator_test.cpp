// Generation end to end on a synthetic database: retrieval of the right style, the length and
// beat grid of the output, smooth seams, determinism, and bad input.
#include "search/generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/metrics/beat_align.h"
#include "core/metrics/kinematic_beats.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/pose_alignment.h"
#include "core/parallel.h"
#include "search/provenance.h"
#include "storage/audio_file.h"
#include "storage/checksum.h"
#include "storage/file_util.h"
#include "tests/indexer/corpus_test_data.h"
#include "tests/search/test_database.h"
#include "tests/support/test_support.h"

namespace choreo::search {
namespace {
namespace fs = std::filesystem;
using testdata::SharedDatabase;
using testdata::SharedGenerator;

// Largest per-frame joint displacement between frames f and f + 1.
double MaxJointStep(const motion::JointPositions& joints, int f) {
  double worst = 0.0;
  for (int j = 0; j < motion::kJointCount; ++j) {
    worst = std::max(worst, (joints.At(f + 1, j) - joints.At(f, j)).norm());
  }
  return worst;
}

// The 99th percentile of every joint's displacement between consecutive frames of the
// database's dances.
double SourceStep99(const Generator& generator) {
  std::vector<double> steps;
  const storage::DatabaseIndex& index = generator.index();
  for (int t = 0; t < static_cast<int>(index.tracks.size()); ++t) {
    const motion::JointPositions joints = motion::ForwardKinematics(*generator.tracks().Motion(t));
    for (int f = 0; f + 1 < joints.frames; ++f) {
      for (int j = 0; j < motion::kJointCount; ++j) {
        steps.push_back((joints.At(f + 1, j) - joints.At(f, j)).norm());
      }
    }
  }
  std::sort(steps.begin(), steps.end());
  return steps[steps.size() * 99 / 100];
}

TEST(Generator, RetrievesTheStyleOfHeldOutSongs) {
  const Generator& generator = SharedGenerator();
  int right = 0, total = 0;
  for (const std::string& song : SharedDatabase().held_out) {
    const audio::MusicFeatures features = storage::AnalyzeAudioFile(song);
    const SongAnalysis analysis =
        AnalyzeSong(features, generator.index().codebook, generator.pdf_epsilon());
    const auto best = generator.retriever().Query(analysis.pdf.data(), 1);
    ASSERT_EQ(best.size(), 1u);
    const std::string genre = generator.index().music[best[0].index].genre;
    right += genre == testdata::StyleOf(song);
    ++total;
  }
  ASSERT_GE(total, 10);
  RecordProperty("held_out_songs", total);
  RecordProperty("retrieved_their_style", right);
  EXPECT_GE(double(right) / total, 0.9) << right << " of " << total << " held-out songs";
}

TEST(Generator, DanceIsAsLongAsTheSongAndIntervalsSitOnTheBeats) {
  const Generator& generator = SharedGenerator();
  const std::string song = SharedDatabase().held_out.front();
  const Generation g = generator.GenerateForFile(song, GenerateSettings{});
  const audio::MusicFeatures features = storage::AnalyzeAudioFile(song);
  EXPECT_EQ(g.dance.motion.FrameCount(), std::lround(features.duration_seconds * 60.0));
  EXPECT_EQ(g.dance.motion.fps, 60.0);
  ASSERT_GE(g.song.beats.size(), 8u);
  ASSERT_EQ(g.dance.segments.size(), g.song.beats.size() - 1);
  const storage::DatabaseIndex& index = generator.index();
  for (std::size_t i = 0; i < g.dance.segments.size(); ++i) {
    const PlacedSegment& p = g.dance.segments[i];
    EXPECT_EQ(p.start_frame, g.song.beats[i]);
    EXPECT_EQ(p.end_frame, g.song.beats[i + 1]);
    // The source segment runs beat to beat in its own dance.
    const storage::TrackRecord& track = index.tracks[p.track];
    EXPECT_TRUE(std::binary_search(track.beat_frames.begin(), track.beat_frames.end(),
                                   p.source_first_frame));
    EXPECT_TRUE(std::binary_search(track.beat_frames.begin(), track.beat_frames.end(),
                                   p.source_last_frame));
    EXPECT_NEAR(p.stretch,
                double(p.end_frame - p.start_frame) / (p.source_last_frame - p.source_first_frame),
                1e-12);
    EXPECT_GE(p.stretch, 0.5);
    EXPECT_LE(p.stretch, 2.0);
    // Where no transition was blended, the beat frame shows the source's beat pose.
    if (!p.transition && (i == 0 || !g.dance.segments[i - 1].transition)) {
      std::vector<double> out(72);
      motion::ForwardKinematicsPose(
          g.dance.motion.root_positions[p.start_frame],
          g.dance.motion.local_rotations.data() + std::size_t(p.start_frame) * 24, out.data());
      const float* source = index.SegmentFirstJoints(p.segment);
      const std::vector<double> src(source, source + 72);
      EXPECT_LT(motion::PoseDistance(out.data(), src.data()), 1e-3) << "interval " << i;
    }
  }
  // Fills cover the rest, and nothing overlaps or is left out.
  int covered = 0;
  for (const PlacedSegment& f : g.dance.fills) covered += f.end_frame - f.start_frame + 1;
  covered += g.song.beats.back() - g.song.beats.front() + 1;
  EXPECT_EQ(covered, g.dance.motion.FrameCount());
}

TEST(Generator, SeamsJumpNoFurtherThanTheSourceDances) {
  const Generator& generator = SharedGenerator();
  const double limit = SourceStep99(generator);
  int seams = 0;
  for (std::size_t s = 0; s < 3; ++s) {
    const Generation g =
        generator.GenerateForFile(SharedDatabase().held_out[s], GenerateSettings{});
    const motion::JointPositions joints = motion::ForwardKinematics(g.dance.motion);
    for (const PlacedSegment& p : g.dance.segments) {
      if (!p.transition) continue;
      ++seams;
      for (int f = std::max(0, p.start_frame - 4);
           f < std::min(joints.frames - 1, p.start_frame + 4); ++f) {
        EXPECT_LE(MaxJointStep(joints, f), limit) << "seam at frame " << p.start_frame;
      }
    }
  }
  RecordProperty("seams", seams);
  RecordProperty("source_step_p99", std::to_string(limit));
}

// BeatAlign (REFERENCE.md 1.5, Bailando's direction) of a motion against music beats.
double BeatAlign(const motion::Motion& m, const std::vector<int>& music_beats) {
  const motion::JointPositions joints = motion::ForwardKinematics(m);
  const metrics::KinematicBeats dance = metrics::DetectKinematicBeats(joints);
  const std::vector<int> beats = metrics::BeatsBefore(music_beats, joints.frames - 1);
  return beats.empty() ? 0.0 : metrics::BeatAlignScore(beats, dance.beats);
}

TEST(Generator, BeatAlignIsAtLeastThatOfTheSourceDances) {
  const Generator& generator = SharedGenerator();
  const storage::DatabaseIndex& index = generator.index();
  double source = 0.0;
  for (int t = 0; t < static_cast<int>(index.tracks.size()); ++t) {
    source += BeatAlign(*generator.tracks().Motion(t), index.tracks[t].beat_frames);
  }
  source /= double(index.tracks.size());
  double generated = 0.0;
  const std::vector<std::string>& songs = SharedDatabase().held_out;
  for (const std::string& song : songs) {
    const Generation g = generator.GenerateForFile(song, GenerateSettings{});
    generated += BeatAlign(g.dance.motion, g.song.beats);
  }
  generated /= double(songs.size());
  RecordProperty("beat_align_source", std::to_string(source));
  RecordProperty("beat_align_generated", std::to_string(generated));
  EXPECT_GE(generated, source) << "generated " << generated << ", source dances " << source;
}

TEST(Generator, ByteIdenticalAcrossThreadCountsAndRuns) {
  const Generator& generator = SharedGenerator();
  const std::string song = SharedDatabase().held_out[1];
  const std::string dir = testing::ScratchDir();
  const auto run = [&](int threads, const std::string& name) {
    ThreadLimit limit(threads);
    Generation g = generator.GenerateForFile(song, GenerateSettings{});
    WriteGeneration(dir + "/" + name + ".pkl", song, GenerateSettings{}, &g, generator);
    return storage::ReadFile(dir + "/" + name + ".pkl");
  };
  const std::string one = run(1, "a");
  EXPECT_EQ(run(2, "b"), one);
  EXPECT_EQ(run(2, "c"), one);
  // The provenance differs only in the output name it records.
  nlohmann::json pa = nlohmann::json::parse(storage::ReadFile(dir + "/a.pkl.provenance.json"));
  nlohmann::json pb = nlohmann::json::parse(storage::ReadFile(dir + "/b.pkl.provenance.json"));
  pa.erase("output");
  pb.erase("output");
  EXPECT_EQ(pa, pb);
}

TEST(Generator, ProvenanceHasTheKeysThePreviewReads) {
  const Generator& generator = SharedGenerator();
  const std::string song = SharedDatabase().held_out[2];
  const std::string dir = testing::ScratchDir();
  Generation g = generator.GenerateForFile(song, GenerateSettings{});
  WriteGeneration(dir + "/dance.pkl", song, GenerateSettings{}, &g, generator);
  const nlohmann::json p =
      nlohmann::json::parse(storage::ReadFile(dir + "/dance.pkl.provenance.json"));
  EXPECT_EQ(p["song"], song);
  EXPECT_EQ(p["fps"], 60.0);
  EXPECT_EQ(p["frames"], g.dance.motion.FrameCount());
  ASSERT_TRUE(p["segments"].is_array());
  ASSERT_EQ(p["segments"].size(), g.dance.segments.size());
  for (const auto& s : p["segments"]) {
    for (const char* key : {"start_frame", "end_frame", "track", "source_first_frame",
                            "source_last_frame", "stretch", "transition"}) {
      EXPECT_TRUE(s.contains(key)) << key;
    }
    EXPECT_TRUE(s["track"].is_string());
    EXPECT_TRUE(s["transition"].is_boolean());
  }
  EXPECT_EQ(p["beat_frames"].size(), g.song.beats.size());
  EXPECT_EQ(p["database"]["schema_version"], storage::kDatabaseSchemaVersion);
  EXPECT_EQ(p["settings"]["n_music"], kDefaultMusicPieces);
  // At least n_music pieces, more while too few segments fit the song's beat, at most max_music.
  EXPECT_EQ(p["retrieved_music"].size(), g.music.size());
  EXPECT_GE(g.music.size(), std::size_t(kDefaultMusicPieces));
  EXPECT_LE(g.music.size(), std::size_t(kDefaultMaxMusic));
  for (const auto& m : p["retrieved_music"]) {
    EXPECT_TRUE(m["tempo_term"].is_number());
    EXPECT_GT(m["beat_frames"].get<double>(), 0.0);
  }
  for (const auto& s : p["segments"]) {
    for (const char* key : {"song_beats", "source_beats", "part"}) EXPECT_TRUE(s.contains(key));
  }
}

TEST(Generator, InitialPoseStartsTheDance) {
  const Generator& generator = SharedGenerator();
  const InitialPose pose = generator.LoadInitialPose("random", 3);
  const Generation g =
      generator.GenerateForFile(SharedDatabase().held_out[0], GenerateSettings{}, &pose);
  ASSERT_GT(g.song.beats.front(), 0);
  std::vector<double> first(72);
  motion::ForwardKinematicsPose(g.dance.motion.root_positions[0],
                                g.dance.motion.local_rotations.data(), first.data());
  for (int k = 0; k < 72; ++k) EXPECT_NEAR(first[k], pose.joints[k], 1e-5);
  // It eases in from the pose through the first segment's own lead-in, so the first beat is no
  // seam; the paper's method bridges to the first beat with a spline (a fill of no track).
  ASSERT_FALSE(g.dance.fills.empty());
  EXPECT_EQ(g.dance.fills.front().start_frame, 0);
  EXPECT_EQ(g.dance.fills.front().track, g.dance.segments.front().track);
  EXPECT_FALSE(g.dance.segments.front().transition);
  const Generation paper =
      generator.GenerateForFile(SharedDatabase().held_out[0], PaperSettings(), &pose);
  EXPECT_EQ(paper.dance.fills.front().track, -1);
  EXPECT_TRUE(paper.dance.segments.front().transition);
  // The same seed gives the same pose; another seed (very likely) another.
  const InitialPose again = generator.LoadInitialPose("random", 3);
  EXPECT_EQ(again.joints, pose.joints);
}

// Mean horizontal distance between the feet (ankles and toes) of two poses of 24 x 3 values.
double FeetApart(const double* a, const double* b) {
  double sum = 0.0;
  for (const int j :
       {motion::kLeftAnkle, motion::kLeftToes, motion::kRightAnkle, motion::kRightToes})
    sum += std::hypot(a[3 * j] - b[3 * j], a[3 * j + 2] - b[3 * j + 2]);
  return sum / 4.0;
}

// World joints (24 x 3) of frame f of a motion.
std::vector<double> JointsAt(const motion::Motion& m, int f) {
  std::vector<double> joints(3 * motion::kJointCount);
  motion::ForwardKinematicsPose(
      m.root_positions[f], &m.local_rotations[std::size_t(f) * motion::kJointCount], joints.data());
  return joints;
}

// `joints` moved by t.
std::vector<double> Placed(const motion::HorizontalTransform& t, std::vector<double> joints) {
  for (std::size_t j = 0; j < joints.size(); j += 3) {
    const Eigen::Vector3d q = t.Apply(Eigen::Vector3d(joints[j], joints[j + 1], joints[j + 2]));
    for (int k = 0; k < 3; ++k) joints[j + k] = q[k];
  }
  return joints;
}

TEST(Generator, FromAnInitialPoseTheFirstSegmentStandsWhereThePoseStands) {
  // With feet locked (the default) the first segment is placed by its feet, not by its whole
  // body, so the foot lock has nothing to carry once the lead-in is over. The initial poses twist
  // the torso 70 degrees over the hips: aligning whole bodies would turn the segment's feet away
  // from the pose's. Where the first interval ends, the dance's feet are the segment's own as the
  // feet-only placement put them.
  const Generator& generator = SharedGenerator();
  static constexpr int kFeet[] = {motion::kLeftAnkle, motion::kLeftToes, motion::kRightAnkle,
                                  motion::kRightToes};
  double to_feet_placed = 0.0, to_body_placed = 0.0, feet_apart = 0.0, body_apart = 0.0;
  constexpr int kSeeds = 6;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    InitialPose pose = generator.LoadInitialPose("random", seed);
    pose.rotations[motion::kBelly] =
        Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitY()) * pose.rotations[motion::kBelly];
    std::vector<double> start(3 * motion::kJointCount);
    motion::ForwardKinematicsPose(pose.root, pose.rotations.data(), start.data());
    pose.joints.assign(start.begin(), start.end());
    const Generation g =
        generator.GenerateForFile(SharedDatabase().held_out[1], GenerateSettings{}, &pose);
    const PlacedSegment& first_interval = g.dance.segments.front();
    const float* f = generator.index().SegmentFirstJoints(first_interval.segment);
    const std::vector<double> first(f, f + 3 * motion::kJointCount);
    const motion::PoseAlignment feet = motion::AlignJoints(start.data(), first.data(), kFeet, 4);
    const motion::PoseAlignment body = motion::AlignPoses(start.data(), first.data());
    feet_apart += FeetApart(Placed(feet.transform, first).data(), start.data()) / kSeeds;
    body_apart += FeetApart(Placed(body.transform, first).data(), start.data()) / kSeeds;
    const std::vector<double> source = JointsAt(*generator.tracks().Motion(first_interval.track),
                                                first_interval.source_last_frame);
    const std::vector<double> out = JointsAt(g.dance.motion, first_interval.end_frame);
    to_feet_placed += FeetApart(out.data(), Placed(feet.transform, source).data()) / kSeeds;
    to_body_placed += FeetApart(out.data(), Placed(body.transform, source).data()) / kSeeds;
  }
  RecordProperty("pose_feet_to_segment_feet_placed_by_feet_m", std::to_string(feet_apart));
  RecordProperty("pose_feet_to_segment_feet_placed_by_body_m", std::to_string(body_apart));
  RecordProperty("dance_feet_to_feet_placed_m", std::to_string(to_feet_placed));
  RecordProperty("dance_feet_to_body_placed_m", std::to_string(to_body_placed));
  ASSERT_GT(body_apart, 2.0 * feet_apart);  // the twist separates the two placements
  EXPECT_LT(to_feet_placed, 0.25 * to_body_placed);
}

TEST(Generator, SongsWithoutBeatsGetADanceOfTheirLength) {
  const Generator& generator = SharedGenerator();
  for (const bool silent : {true, false}) {
    audio::MusicFeatures features = storage::AnalyzeAudioFile(SharedDatabase().held_out[0]);
    // Silence: no beats at all. A song shorter than one beat: one beat at most.
    features.beat_frames.resize(silent ? 0 : 1);
    const Generation g = generator.Generate(features, GenerateSettings{});
    EXPECT_EQ(g.dance.motion.FrameCount(), std::lround(features.duration_seconds * 60.0));
    EXPECT_TRUE(g.dance.segments.empty());
    ASSERT_FALSE(g.warnings.empty());
    EXPECT_NO_THROW(g.dance.motion.Validate("generated"));
  }
}

TEST(Generator, BadInputGivesClearErrors) {
  const Generator& generator = SharedGenerator();
  const std::string dir = testing::ScratchDir();
  // An unreadable song.
  storage::WriteFileAtomically(dir + "/broken.wav", "RIFF? not audio");
  try {
    generator.GenerateForFile(dir + "/broken.wav", GenerateSettings{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.wav"), std::string::npos) << e.what();
  }
  EXPECT_THROW(generator.GenerateForFile(dir + "/missing.wav", GenerateSettings{}), Error);
  // An init pose that is not a motion of the SMPL skeleton.
  storage::WriteFileAtomically(dir + "/pose.pkl", "not a pickle");
  EXPECT_THROW(generator.LoadInitialPose(dir + "/pose.pkl", 0), Error);
  EXPECT_THROW(generator.LoadInitialPose(dir + "/nowhere.pkl:3", 0), Error);
  // Bad settings.
  GenerateSettings bad;
  bad.n_music = 0;
  EXPECT_THROW(generator.GenerateForFile(SharedDatabase().held_out[0], bad), Error);
  // Features at another frame rate than the database.
  audio::MusicFeatures features = storage::AnalyzeAudioFile(SharedDatabase().held_out[0]);
  features.fps = 30.0;
  EXPECT_THROW(generator.Generate(features, GenerateSettings{}), Error);
}

TEST(Generator, ExactAndBeamModesBothGiveValidDances) {
  const Generator& generator = SharedGenerator();
  GenerateSettings exact;
  exact.dp.beam = 0;
  const std::string song = SharedDatabase().held_out[3];
  const Generation a = generator.GenerateForFile(song, exact);
  const Generation b = generator.GenerateForFile(song, GenerateSettings{});
  EXPECT_EQ(a.dance.motion.FrameCount(), b.dance.motion.FrameCount());
  EXPECT_LE(b.solution.cost, a.solution.cost * 1.01);
}

// XXH64 of everything a generation outputs: every frame's root and rotations, and every beat
// interval's provenance.
std::string GenerationDigest(const Generation& g) {
  storage::Xxh64 h;
  const motion::Motion& m = g.dance.motion;
  for (const Eigen::Vector3d& p : m.root_positions) h.Update(p.data(), 3 * sizeof(double));
  for (const Eigen::Quaterniond& q : m.local_rotations)
    h.Update(q.coeffs().data(), 4 * sizeof(double));
  for (const PlacedSegment& p : g.dance.segments) {
    const int ints[] = {p.start_frame,        p.end_frame,         p.segment,
                        p.source_first_frame, p.source_last_frame, int(p.transition)};
    h.Update(ints, sizeof ints);
    h.Update(&p.stretch, sizeof p.stretch);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h.Digest()));
  return hex;
}

// The paper's method as choreo implemented it before the tempo-aware defaults, recorded on a
// database that does not depend on the dance synthesizer: PaperSettings() must keep reproducing it
// byte for byte.
TEST(Generator, PaperSettingsReproduceThePaperMethodExactly) {
  const std::string dir = testing::ScratchDir();
  const testdata::ClickDatabase db = testdata::MakeClickDatabase(dir, {96.0, 110.0, 124.0, 150.0});
  const Generator generator(db.index);
  const std::string song = dir + "/song.wav";
  indexer::testdata::WriteClickWav(song, 12.0, 132.0, 520.0);
  GenerateSettings paper = PaperSettings();
  paper.seed = 2;
  const InitialPose pose = generator.LoadInitialPose("random", paper.seed);
  const Generation plain = generator.GenerateForFile(song, paper);
  const Generation posed = generator.GenerateForFile(song, paper, &pose);
  paper.dp.beam = 0;
  const Generation exact = generator.GenerateForFile(song, paper, &pose);
  ASSERT_GE(plain.dance.segments.size(), 10u);
  // Recorded with the code of commit e924ede (GenerateSettings{} then), before the tempo-aware
  // defaults.
  EXPECT_EQ(GenerationDigest(plain), "a83b76919c6db7db") << "plain";
  EXPECT_EQ(GenerationDigest(posed), "5bda77bcc9a277b5") << "from a random pose";
  EXPECT_EQ(GenerationDigest(exact), "5bda77bcc9a277b5") << "exact mode";
  // The default method is another one.
  EXPECT_NE(GenerationDigest(generator.GenerateForFile(song, GenerateSettings{}, &pose)),
            "5bda77bcc9a277b5");
}

}  // namespace
}  // namespace choreo::search
