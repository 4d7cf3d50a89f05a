#include "indexer/index_builder.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "core/stats/codebook.h"
#include "storage/audio_file.h"
#include "storage/dance_database.h"
#include "storage/database_schema.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"
#include "tests/core/stats_test_data.h"
#include "tests/indexer/corpus_test_data.h"
#include "tests/support/test_support.h"

namespace choreo::indexer {
namespace {
namespace fs = std::filesystem;

IndexSettings SmallSettings(const std::string& corpus, const std::string& output) {
  IndexSettings s;
  s.corpus.corpus = corpus;
  s.output = output;
  s.codebook.clusters = 8;
  s.codebook.pca_dim = 6;
  s.shard_frames = 500;  // two tracks of 240 frames per shard
  return s;
}

IndexSummary Build(const IndexSettings& s, int threads = 2) {
  NullProgress progress;
  return stats::testdata::WithThreads(threads, [&] { return BuildDatabase(s, progress); });
}

std::vector<std::string> DatabaseFiles(const std::string& db) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(db)) {
    const std::string name = e.path().filename().string();
    if (name[0] != '.') files.push_back(name);
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool HasProblem(const IndexSummary& s, const std::string& subject, const std::string& what) {
  for (const Problem& p : s.problems) {
    if (p.subject.find(subject) != std::string::npos && p.what.find(what) != std::string::npos)
      return true;
  }
  return false;
}

TEST(IndexBuilder, BuildsAnAistCorpusThatReadsBackConsistently) {
  const std::string dir = testing::ScratchDir();
  testdata::WriteAistCorpus(dir + "/corpus");
  const IndexSettings settings = SmallSettings(dir + "/corpus", dir + "/db");
  const IndexSummary summary = Build(settings);
  EXPECT_EQ(summary.layout, "aist++");
  EXPECT_EQ(summary.tracks, 6);
  EXPECT_EQ(summary.music, 3);
  EXPECT_EQ(summary.shards, 3);
  EXPECT_EQ(summary.frames, 6 * 240);
  EXPECT_TRUE(summary.problems.empty()) << summary.problems[0].ToString();
  EXPECT_EQ(DatabaseFiles(dir + "/db"),
            (std::vector<std::string>{"manifest.json", "shard-00000.h5", "shard-00001.h5",
                                      "shard-00002.h5"}));

  const storage::DatabaseIndex index = storage::ReadDatabaseIndex(dir + "/db");
  EXPECT_EQ(index.settings["clusters"], 8);
  EXPECT_EQ(index.settings["pca_dim"], 6);
  EXPECT_EQ(index.clusters(), 8);
  ASSERT_EQ(index.music.size(), 3u);
  ASSERT_EQ(index.tracks.size(), 6u);
  EXPECT_EQ(int(index.segments.size()), summary.segments);
  for (std::size_t m = 0; m < 3; ++m) {
    const storage::MusicRecord& music = index.music[m];
    EXPECT_EQ(music.id, std::vector<std::string>({"mBR0", "mLO2", "mPO1"})[m]);  // sorted by id
    EXPECT_EQ(music.tracks, (std::vector<int>{int(2 * m), int(2 * m + 1)}));
    // Labels and PDF of the whole piece, recomputed here from the stored codebook.
    audio::AnalysisSettings analysis;
    const audio::MusicFeatures features =
        storage::AnalyzeAudioFile(dir + "/corpus/music/" + music.id + ".wav", analysis);
    EXPECT_EQ(music.frame_count, features.frame_count);
    std::vector<std::uint16_t> labels(std::size_t(features.frame_count));
    stats::LabelFrames(index.codebook, features.frames.data(), labels.size(), labels.data());
    EXPECT_EQ(music.pdf, stats::LabelPdf(labels.data(), labels.size(), 8, 0.5));
    for (int t : music.tracks) {
      const storage::TrackRecord& track = index.tracks[std::size_t(t)];
      EXPECT_EQ(track.music, int(m));
      EXPECT_NE(track.name.find(music.id), std::string::npos);
      EXPECT_EQ(track.frame_count, std::min(240, features.frame_count));
      std::vector<int> beats;
      for (int b : features.beat_frames) {
        if (b < track.frame_count) beats.push_back(b);
      }
      EXPECT_EQ(track.beat_frames, beats);
      ASSERT_GE(beats.size(), 4u) << "the click track must give beats";
      EXPECT_EQ(track.segment_count, int(beats.size()) - 1);
      const storage::TrackFrames frames = storage::ReadTrackFrames(index, t);
      EXPECT_EQ(frames.labels,
                std::vector<std::uint16_t>(labels.begin(), labels.begin() + track.frame_count));
      // FK of the source motion, stored in float.
      motion::Motion source = storage::ReadMotion(dir + "/corpus/" + track.source);
      const motion::JointPositions fk = motion::ForwardKinematics(source);
      for (std::size_t v = 0; v < frames.joints.size(); v += 17)
        ASSERT_NEAR(frames.joints[v], fk.xyz[v], 1e-5);
      for (int f = 0; f < track.frame_count; f += 31) {
        EXPECT_NEAR(frames.motion.root_positions[f].z(), source.root_positions[f].z(), 1e-6);
        EXPECT_NEAR(frames.motion.Rotation(f, 7).angularDistance(source.Rotation(f, 7)), 0.0, 1e-5);
      }
      for (int s = track.first_segment; s < track.first_segment + track.segment_count; ++s) {
        const storage::SegmentRecord& seg = index.segments[std::size_t(s)];
        EXPECT_EQ(seg.track, t);
        EXPECT_EQ(seg.first_frame, beats[std::size_t(s - track.first_segment)]);
        EXPECT_EQ(seg.last_frame, beats[std::size_t(s - track.first_segment + 1)]);
        if (s > track.first_segment) {
          EXPECT_EQ(seg.first_frame, index.segments[std::size_t(s - 1)].last_frame);
        }
        float sum = 0;
        for (int k = 0; k < 8; ++k) sum += index.SegmentHistogram(s)[k];
        EXPECT_EQ(sum, float(seg.last_frame - seg.first_frame));
        for (int v = 0; v < 72; ++v) {
          ASSERT_EQ(index.SegmentFirstJoints(s)[v],
                    frames.joints[std::size_t(seg.first_frame) * 72 + v]);
          ASSERT_EQ(index.SegmentLastJoints(s)[v],
                    frames.joints[std::size_t(seg.last_frame) * 72 + v]);
        }
      }
    }
  }
}

TEST(IndexBuilder, ByteIdenticalAtOneAndTwoThreads) {
  const std::string dir = testing::ScratchDir();
  testdata::WriteAistCorpus(dir + "/corpus");
  IndexSettings one = SmallSettings(dir + "/corpus", dir + "/one");
  IndexSettings two = SmallSettings(dir + "/corpus", dir + "/two");
  two.use_cache = false;
  Build(one, 1);
  Build(two, 2);
  const std::vector<std::string> files = DatabaseFiles(dir + "/one");
  ASSERT_EQ(files, DatabaseFiles(dir + "/two"));
  ASSERT_EQ(files.size(), 4u);
  for (const std::string& f : files) {
    EXPECT_EQ(storage::ReadFile(dir + "/one/" + f), storage::ReadFile(dir + "/two/" + f)) << f;
  }
  // A different seed gives a different codebook.
  IndexSettings seeded = SmallSettings(dir + "/corpus", dir + "/seeded");
  seeded.codebook.seed = 1;
  Build(seeded);
  EXPECT_NE(storage::ReadFile(dir + "/one/manifest.json"),
            storage::ReadFile(dir + "/seeded/manifest.json"));
}

TEST(IndexBuilder, BadInputIsReportedByNameAndTheRestIndexed) {
  const std::string dir = testing::ScratchDir();
  const std::string corpus = dir + "/corpus";
  testdata::WriteAistCorpus(corpus, {2, 2, 4.0});  // mBR0, mPO1: 4 good dances
  storage::WriteFileAtomically(corpus + "/motions/gBR_sBM_cAll_d09_mBR0_ch09.pkl", "not a pickle");
  testdata::WriteDancePickle(corpus + "/motions/gKR_sBM_cAll_d01_mKR5_ch01.pkl", 240,
                             1);                                             // no music
  storage::WriteFileAtomically(corpus + "/music/mLO2.wav", "RIFF garbage");  // corrupt audio
  testdata::WriteDancePickle(corpus + "/motions/gLO_sBM_cAll_d01_mLO2_ch01.pkl", 240, 2);
  testdata::WriteClickWav(corpus + "/music/mHO3.wav", 4.0, 120, 440, 22050, 0.0);  // silence
  testdata::WriteDancePickle(corpus + "/motions/gHO_sBM_cAll_d01_mHO3_ch01.pkl", 240, 3);
  testdata::WriteClickWav(corpus + "/music/mJS4.wav", 4.0, 120, 440);  // no dance to it
  IndexSettings settings = SmallSettings(corpus, dir + "/db");
  const IndexSummary summary = Build(settings);
  EXPECT_EQ(summary.tracks, 4);
  EXPECT_EQ(summary.music, 2);
  EXPECT_TRUE(HasProblem(summary, "gBR_sBM_cAll_d09_mBR0_ch09.pkl", "cannot read"));
  EXPECT_TRUE(HasProblem(summary, "gKR_sBM_cAll_d01_mKR5_ch01.pkl", "motion without music"));
  EXPECT_TRUE(HasProblem(summary, "music/mLO2.wav", "cannot analyse"));
  EXPECT_TRUE(HasProblem(summary, "gLO_sBM_cAll_d01_mLO2_ch01.pkl", "its music music/mLO2.wav"));
  EXPECT_TRUE(HasProblem(summary, "music/mHO3.wav", "silent"));
  EXPECT_TRUE(HasProblem(summary, "music/mJS4.wav", "music without a motion"));
  EXPECT_EQ(summary.problems.size(), 7u);  // the six above and the silent piece's dance
  EXPECT_EQ(storage::ReadDatabaseIndex(dir + "/db").tracks.size(), 4u);

  // --strict: the same corpus is refused, naming the problems, and nothing is written.
  settings.strict = true;
  settings.output = dir + "/strict";
  try {
    Build(settings);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gKR_sBM_cAll_d01_mKR5_ch01.pkl"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir + "/strict/manifest.json"));
}

TEST(IndexBuilder, AnEmptyResultIsAnError) {
  const std::string dir = testing::ScratchDir();
  const std::string corpus = dir + "/corpus";
  testdata::WriteClickWav(corpus + "/music/mHO3.wav", 4.0, 120, 440, 22050, 0.0);
  testdata::WriteDancePickle(corpus + "/motions/gHO_sBM_cAll_d01_mHO3_ch01.pkl", 240, 3);
  try {
    Build(SmallSettings(corpus, dir + "/db"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    EXPECT_NE(std::string(e.what()).find("mHO3.wav"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir + "/db/manifest.json"));
}

struct FileIdentity {
  ino_t inode;
  std::int64_t mtime_ns;
  bool operator==(const FileIdentity& o) const {
    return inode == o.inode && mtime_ns == o.mtime_ns;
  }
};
FileIdentity Identity(const std::string& path) {
  struct stat st;
  EXPECT_EQ(::stat(path.c_str(), &st), 0) << path;
  return {st.st_ino, std::int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
}

TEST(IndexBuilder, ARerunKeepsFinishedShardsAndCachedAnalyses) {
  const std::string dir = testing::ScratchDir();
  testdata::WriteAistCorpus(dir + "/corpus");
  const IndexSettings settings = SmallSettings(dir + "/corpus", dir + "/db");
  Build(settings);
  const std::string db = dir + "/db/";
  const std::string original = storage::ReadFile(db + "shard-00002.h5");
  const std::string manifest = storage::ReadFile(db + "manifest.json");
  const FileIdentity shard0 = Identity(db + "shard-00000.h5"),
                     shard1 = Identity(db + "shard-00001.h5");
  // An interrupted build: the last shard and the manifest missing, a temporary left behind.
  fs::remove(db + "shard-00002.h5");
  fs::remove(db + "manifest.json");
  storage::WriteFileAtomically(db + "shard-00002.h5.tmp-99999", "half a shard");
  const IndexSummary rerun = Build(settings);
  EXPECT_EQ(rerun.music_cached, 3);
  EXPECT_EQ(rerun.music_analysed, 0);
  EXPECT_EQ(rerun.motions_cached, 6);
  EXPECT_EQ(rerun.shards_reused, 2);
  EXPECT_EQ(Identity(db + "shard-00000.h5"), shard0) << "a finished shard was rewritten";
  EXPECT_EQ(Identity(db + "shard-00001.h5"), shard1) << "a finished shard was rewritten";
  EXPECT_EQ(storage::ReadFile(db + "shard-00002.h5"), original);
  EXPECT_EQ(storage::ReadFile(db + "manifest.json"), manifest);
  EXPECT_FALSE(fs::exists(db + "shard-00002.h5.tmp-99999"));

  // Other settings: every shard is rebuilt, and the music analysed under new tempo hints.
  IndexSettings changed = settings;
  changed.codebook.clusters = 6;
  changed.aist_tempo_hints = true;
  const IndexSummary rebuilt = Build(changed);
  EXPECT_EQ(rebuilt.shards_reused, 0);
  EXPECT_EQ(rebuilt.music_analysed, 3);
  EXPECT_EQ(storage::ReadDatabaseIndex(dir + "/db").clusters(), 6);
  EXPECT_EQ(storage::ReadDatabaseIndex(dir + "/db").settings["aist_tempo_hints"], true);
  EXPECT_EQ(storage::ReadDatabaseIndex(dir + "/db").settings["chroma_cqt"], "full-rate");
  // Another CQT: the music is analysed again (the cache keys differ) and every shard rebuilt.
  changed.cqt = audio::CqtAlgorithm::kLibrosaOctaves;
  const IndexSummary librosa = Build(changed);
  EXPECT_EQ(librosa.shards_reused, 0);
  EXPECT_EQ(librosa.music_analysed, 3);
  EXPECT_EQ(storage::ReadDatabaseIndex(dir + "/db").settings["chroma_cqt"], "librosa");
  // Fewer shards than before: the old extra shard goes.
  changed.shard_frames = 100000;
  EXPECT_EQ(Build(changed).shards, 1);
  EXPECT_EQ(DatabaseFiles(dir + "/db"),
            (std::vector<std::string>{"manifest.json", "shard-00000.h5"}));
}

TEST(IndexBuilder, TrimsToTheShorterAndRefusesAForeignFolder) {
  const std::string dir = testing::ScratchDir();
  const std::string corpus = dir + "/corpus";
  testdata::WriteAistCorpus(corpus, {1, 2, 4.0});
  testdata::WriteDancePickle(corpus + "/motions/gBR_sBM_cAll_d01_mBR0_ch01.pkl", 600, 5);  // 10 s
  const IndexSummary s = Build(SmallSettings(corpus, dir + "/db"));
  EXPECT_EQ(s.trimmed, 1);
  const storage::DatabaseIndex index = storage::ReadDatabaseIndex(dir + "/db");
  EXPECT_EQ(index.tracks[0].frame_count, index.music[0].frame_count);
  EXPECT_EQ(index.tracks[1].frame_count, 240);

  storage::WriteFileAtomically(dir + "/mine/notes.txt", "precious");
  try {
    Build(SmallSettings(corpus, dir + "/mine"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a choreo database"), std::string::npos) << e.what();
  }
  EXPECT_EQ(DatabaseFiles(dir + "/mine"), (std::vector<std::string>{"notes.txt"}));
}

// Issue 17: a rerun verifies every kept shard against the checksum its build recorded; a
// damaged one is rebuilt, not re-recorded as it is.
TEST(IndexBuilder, RerunRebuildsAKeptShardThatNoLongerMatchesItsBuildRecord) {
  const std::string dir = testing::ScratchDir();
  testdata::WriteAistCorpus(dir + "/corpus");
  const IndexSettings settings = SmallSettings(dir + "/corpus", dir + "/db");
  Build(settings);
  const std::string shard = dir + "/db/shard-00001.h5";
  const std::string original = storage::ReadFile(shard);
  std::string damaged = original;
  damaged[damaged.size() / 2] ^= 0x5a;
  storage::WriteFileAtomically(shard, damaged);
  EXPECT_THROW(storage::ReadDatabaseIndex(dir + "/db"), Error);
  const IndexSummary rerun = Build(settings);
  EXPECT_EQ(rerun.shards_reused, 2);  // shards 0 and 2
  EXPECT_EQ(storage::ReadFile(shard), original);
  EXPECT_NO_THROW(storage::ReadDatabaseIndex(dir + "/db"));
  // A shard without the record of its build (or with another build's) is not trusted either.
  fs::remove(storage::schema::BuildRecordPath(dir + "/db", 2));
  EXPECT_EQ(Build(settings).shards_reused, 2);
  EXPECT_EQ(Build(settings).shards_reused, 3);
}

// Issue 17: the cache is an optimisation; an unwritable one (DB/.cache a file) warns and the
// build goes on without it, to the same database.
TEST(IndexBuilder, BuildsWithoutTheCacheWhenItCannotBeWritten) {
  const std::string dir = testing::ScratchDir();
  testdata::WriteAistCorpus(dir + "/corpus");
  Build(SmallSettings(dir + "/corpus", dir + "/db"));
  fs::create_directories(dir + "/other");
  storage::WriteFileAtomically(dir + "/other/.cache", "a file, not a folder");
  const IndexSummary summary = Build(SmallSettings(dir + "/corpus", dir + "/other"));
  EXPECT_EQ(summary.music_cached, 0);
  for (const std::string name : {"shard-00000.h5", "shard-00001.h5", "shard-00002.h5"}) {
    EXPECT_EQ(storage::ReadFile(dir + "/other/" + name), storage::ReadFile(dir + "/db/" + name))
        << name;
  }
}

}  // namespace
}  // namespace choreo::indexer
