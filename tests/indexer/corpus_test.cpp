#include "indexer/corpus.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "storage/file_util.h"
#include "tests/indexer/corpus_test_data.h"
#include "tests/support/test_support.h"

namespace choreo::indexer {
namespace {
namespace fs = std::filesystem;

// Motion and music files for discovery only: their content is never read here.
void Touch(const std::string& path) {
  storage::WriteFileAtomically(path, "x");
}

bool HasProblem(const Corpus& c, const std::string& subject_part, const std::string& what_part) {
  for (const Problem& p : c.problems) {
    if (p.ToString().find(subject_part) != std::string::npos &&
        p.what.find(what_part) != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST(Corpus, DiscoversTheAistLayoutWithProblemsByName) {
  const std::string root = testing::ScratchDir();
  Touch(root + "/motions/gBR_sBM_cAll_d04_mBR0_ch02.pkl");
  Touch(root + "/motions/gBR_sBM_cAll_d04_mBR0_ch01.pkl");
  Touch(root + "/motions/gPO_sBM_cAll_d10_mPO1_ch01.pkl");
  Touch(root + "/motions/gJS_sBM_cAll_d01_mJS3_ch01.pkl");  // no mJS3 music
  Touch(root + "/motions/not_an_aist_name.pkl");
  Touch(root + "/motions/readme.txt");  // not a motion: ignored
  Touch(root + "/music/mBR0.wav");
  Touch(root + "/music/mPO1.wav");
  Touch(root + "/music/mKR2.wav");         // no dance
  Touch(root + "/music/mBR0.beats.json");  // not audio: ignored

  CorpusOptions options;
  options.corpus = root;
  const Corpus c = DiscoverCorpus(options);
  EXPECT_EQ(c.layout, "aist++");
  ASSERT_EQ(c.tracks.size(), 3u);
  EXPECT_EQ(c.tracks[0].name, "gBR_sBM_cAll_d04_mBR0_ch01");  // sorted by name
  EXPECT_EQ(c.tracks[1].name, "gBR_sBM_cAll_d04_mBR0_ch02");
  EXPECT_EQ(c.tracks[0].display, "motions/gBR_sBM_cAll_d04_mBR0_ch01.pkl");
  ASSERT_EQ(c.music.size(), 2u);
  EXPECT_EQ(c.music[0].id, "mBR0");
  EXPECT_EQ(c.music[0].genre, "BR");
  EXPECT_EQ(c.music[0].display, "music/mBR0.wav");
  EXPECT_EQ(c.tracks[0].music, 0);
  EXPECT_EQ(c.tracks[1].music, 0);  // one piece shared by two dances
  EXPECT_EQ(c.tracks[2].music, 1);
  EXPECT_EQ(c.problems.size(), 3u);
  EXPECT_TRUE(HasProblem(c, "gJS_sBM_cAll_d01_mJS3_ch01.pkl", "motion without music"));
  EXPECT_TRUE(HasProblem(c, "not_an_aist_name.pkl", "not an AIST++ sequence name"));
  EXPECT_TRUE(HasProblem(c, "music/mKR2.wav", "music without a motion"));
}

TEST(Corpus, SplitsIgnoreListAndMusicFolder) {
  const std::string root = testing::ScratchDir();
  for (const char* name :
       {"gBR_sBM_cAll_d04_mBR0_ch01", "gBR_sBM_cAll_d04_mBR0_ch02", "gBR_sBM_cAll_d04_mBR0_ch03"}) {
    Touch(root + "/motions/" + std::string(name) + ".pkl");
  }
  Touch(root + "/audio/mBR0.wav");
  storage::WriteFileAtomically(root + "/ignore_list.txt", "gBR_sBM_cAll_d04_mBR0_ch03\n");
  storage::WriteFileAtomically(root + "/splits/crossmodal_train.txt",
                               "gBR_sBM_cAll_d04_mBR0_ch01\r\ngBR_sBM_cAll_d04_mBR0_ch03\n");
  storage::WriteFileAtomically(root + "/splits/crossmodal_test.txt",
                               "gBR_sBM_cAll_d04_mBR0_ch02\n");
  CorpusOptions options;
  options.corpus = root;
  // No music/ folder: it must be named.
  try {
    DiscoverCorpus(options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("music"), std::string::npos);
  }
  options.music_folder = root + "/audio";
  Corpus all = DiscoverCorpus(options);
  EXPECT_EQ(all.tracks.size(), 2u);
  EXPECT_EQ(all.ignored, 1);
  EXPECT_EQ(all.music[0].display, "audio/mBR0.wav");
  options.split = "train";
  Corpus train = DiscoverCorpus(options);
  ASSERT_EQ(train.tracks.size(), 1u);
  EXPECT_EQ(train.tracks[0].name, "gBR_sBM_cAll_d04_mBR0_ch01");
  EXPECT_EQ(train.outside_split, 1);
  options.split = "test";
  EXPECT_EQ(DiscoverCorpus(options).tracks[0].name, "gBR_sBM_cAll_d04_mBR0_ch02");
  options.split = "val";  // no such split file
  EXPECT_THROW(DiscoverCorpus(options), Error);
  options.split = "bogus";
  try {
    DiscoverCorpus(options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
  }
}

TEST(Corpus, EmptyOrMissingFoldersAreErrors) {
  const std::string root = testing::ScratchDir();
  CorpusOptions options;
  options.corpus = root + "/nowhere";
  EXPECT_THROW(DiscoverCorpus(options), Error);
  options.corpus = root;
  EXPECT_THROW(DiscoverCorpus(options), Error);  // no motions/
  fs::create_directories(root + "/motions");
  fs::create_directories(root + "/music");
  try {
    DiscoverCorpus(options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no motion files"), std::string::npos) << e.what();
  }
}

TEST(Corpus, ReadsAManifestReportingBadLinesByNumber) {
  const std::string root = testing::ScratchDir();
  Touch(root + "/m/a.pkl");
  Touch(root + "/m/b.pkl");
  Touch(root + "/m/c d.pkl");
  Touch(root + "/s/song.flac");
  Touch(root + "/t/song.flac");  // same stem, another file
  storage::WriteFileAtomically(root + "/list.csv",
                               "motion,music,name,genre\n"             // 1 header
                               "# comment\n"                           // 2
                               "m/a.pkl,s/song.flac,,pop\n"            // 3
                               "m/b.pkl,s/song.flac,bee\n"             // 4 shares the music
                               "\"m/c d.pkl\",t/song.flac,cee,rock\n"  // 5 quoted path
                               "m/missing.pkl,s/song.flac\n"           // 6 missing motion
                               "m/a.pkl,s/missing.wav,other\n"         // 7 missing music
                               "just one field\n"                      // 8 bad line
                               ",s/song.flac\n"                        // 9 music without a motion
                               "m/b.pkl,\n"                            // 10 motion without music
                               "m/b.pkl,s/song.flac,bee\n"             // 11 duplicate name
                               "\n");
  CorpusOptions options;
  options.corpus = root;
  options.manifest = root + "/list.csv";
  const Corpus c = DiscoverCorpus(options);
  EXPECT_EQ(c.layout, "manifest");
  ASSERT_EQ(c.tracks.size(), 3u);
  EXPECT_EQ(c.tracks[0].name, "a");
  EXPECT_EQ(c.tracks[1].name, "bee");
  EXPECT_EQ(c.tracks[2].name, "cee");
  EXPECT_EQ(c.tracks[2].display, "m/c d.pkl");
  ASSERT_EQ(c.music.size(), 2u);
  EXPECT_EQ(c.tracks[0].music, c.tracks[1].music);  // analysed once
  EXPECT_NE(c.tracks[0].music, c.tracks[2].music);
  EXPECT_EQ(c.music[std::size_t(c.tracks[0].music)].id, "song");
  EXPECT_EQ(c.music[std::size_t(c.tracks[0].music)].genre, "pop");
  EXPECT_EQ(c.music[std::size_t(c.tracks[2].music)].id, "song_2");
  EXPECT_EQ(c.problems.size(), 6u);
  EXPECT_TRUE(HasProblem(c, "list.csv:6", "no such motion file"));
  EXPECT_TRUE(HasProblem(c, "list.csv:7", "no such music file"));
  EXPECT_TRUE(HasProblem(c, "list.csv:8", "bad line"));
  EXPECT_TRUE(HasProblem(c, "list.csv:9", "music without a motion"));
  EXPECT_TRUE(HasProblem(c, "list.csv:10", "motion without music"));
  EXPECT_TRUE(HasProblem(c, "list.csv:11", "duplicate track name bee"));

  // Without CORPUS, paths are relative to the manifest's folder.
  options.corpus.clear();
  EXPECT_EQ(DiscoverCorpus(options).tracks.size(), 3u);
  options.manifest = root + "/absent.csv";
  EXPECT_THROW(DiscoverCorpus(options), Error);
}

// A path component longer than the file system allows (255 bytes) and a 1 MB line are bad lines
// like any other, and a message echoes them shortened.
TEST(Corpus, AnOverlongNameOrLineIsABadLineEchoedShortened) {
  const std::string root = testing::ScratchDir();
  Touch(root + "/m/a.pkl");
  Touch(root + "/s/song.wav");
  const std::string long_name(300, 'n');
  storage::WriteFileAtomically(root + "/list.csv", "m/a.pkl,s/song.wav\nm/" + long_name +
                                                       ".pkl,s/song.wav\n" +
                                                       std::string(1 << 20, 'x') + "\n");
  CorpusOptions options;
  options.manifest = root + "/list.csv";
  const Corpus c = DiscoverCorpus(options);
  EXPECT_EQ(c.tracks.size(), 1u);
  ASSERT_EQ(c.problems.size(), 2u);
  EXPECT_TRUE(HasProblem(c, "list.csv:2", "cannot be a motion file")) << c.problems[0].ToString();
  EXPECT_TRUE(HasProblem(c, "list.csv:3", "bad line"));
  for (const Problem& p : c.problems) {
    EXPECT_LT(p.ToString().size(), 600u) << p.ToString().substr(0, 600);
    EXPECT_NE(p.what.find("..."), std::string::npos) << p.what;
  }
}

TEST(Corpus, SplitsCsvLines) {
  std::vector<std::string> f;
  ASSERT_TRUE(SplitCsvLine("a,\"b,c\",\"d \"\"e\"\"\",", &f));
  EXPECT_EQ(f, (std::vector<std::string>{"a", "b,c", "d \"e\"", ""}));
  EXPECT_FALSE(SplitCsvLine("a,\"open", &f));
}

}  // namespace
}  // namespace choreo::indexer
