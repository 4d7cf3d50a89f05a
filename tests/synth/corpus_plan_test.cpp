// The corpus plan: AIST++ names, AIST++'s tempo rule, music-disjoint splits, bad counts.
#include "synth/corpus_plan.h"

#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <set>

#include "core/error.h"

namespace choreo::synth {
namespace {

CorpusPlan Plan(int songs, int dances, std::uint64_t seed = 1) {
  CorpusPlanSettings s;
  s.songs = songs;
  s.dances_per_song = dances;
  s.seconds = 10.0;
  s.seed = seed;
  return PlanCorpus(s);
}

TEST(SynthCorpusPlan, AistPlusPlusSizedCorpusHasAistNamesAndTempos) {
  const CorpusPlan plan = Plan(60, 23);
  ASSERT_EQ(plan.songs.size(), 60u);
  ASSERT_EQ(plan.dances.size(), 60u * 23u);
  std::set<std::string> names, music_ids;
  for (const SongPlan& s : plan.songs) {
    EXPECT_TRUE(music_ids.insert(s.music_id).second) << s.music_id;
    const MusicStyle& style = MusicStyles()[s.style];
    EXPECT_EQ(s.music_id.substr(1, 2), style.code);
    EXPECT_EQ(FindMusicStyle(s.music_id), s.style);
    // AIST++'s start_bpm from the name (REFERENCE.md section 5) is the true tempo.
    const int digit = s.music_id[3] - '0';
    EXPECT_LE(digit, 5);  // the first 60 songs are mXX0 .. mXX5
    const double hint = s.music_id.substr(1, 2) == "HO" ? digit * 5 + 110 : digit * 10 + 80;
    EXPECT_DOUBLE_EQ(s.spec.bpm, hint);
    EXPECT_GE(s.spec.bpm, 80.0);
    EXPECT_LE(s.spec.bpm, 160.0);
  }
  EXPECT_EQ(music_ids.size(), 60u);
  for (const DancePlan& d : plan.dances) {
    // gXX_sBM_cAll_dNN_mXXN_chNN: genre, situation, camera, dancer, music, choreography.
    ASSERT_EQ(d.name.size(), 26u) << d.name;
    const std::string genre = d.name.substr(1, 2), situation = d.name.substr(5, 2);
    const std::string music = d.name.substr(17, 4);
    EXPECT_EQ(d.name[0], 'g') << d.name;
    EXPECT_EQ(d.name.substr(3, 2), "_s") << d.name;
    EXPECT_EQ(d.name.substr(7, 6), "_cAll_") << d.name;
    EXPECT_EQ(d.name.substr(13, 1), "d") << d.name;
    EXPECT_EQ(d.name.substr(16, 1), "_") << d.name;
    EXPECT_EQ(d.name.substr(21, 3), "_ch") << d.name;
    for (const int at : {14, 15, 20, 24, 25}) EXPECT_TRUE(std::isdigit(d.name[at])) << d.name;
    for (const int at : {1, 2, 18, 19}) EXPECT_TRUE(std::isupper(d.name[at])) << d.name;
    EXPECT_TRUE(names.insert(d.name).second) << d.name;
    EXPECT_EQ(genre, music.substr(1, 2)) << "genre and music id agree: " << d.name;
    EXPECT_EQ(music, plan.songs[d.song].music_id);
    EXPECT_TRUE(situation == "BM" || situation == "FM") << d.name;
    EXPECT_EQ(situation == "BM", d.basic);
    const int dancer = std::stoi(d.name.substr(14, 2));
    EXPECT_GE(dancer, 1);
    EXPECT_LE(dancer, 30);
  }
}

TEST(SynthCorpusPlan, SplitsAreByMusicAndCoverEveryGenre) {
  const CorpusPlan plan = Plan(60, 2);
  std::map<std::string, std::set<Split>> splits_of_music;
  std::set<int> test_styles;
  int val = 0, test = 0;
  for (const SongPlan& s : plan.songs) {
    val += s.split == Split::kVal;
    test += s.split == Split::kTest;
    if (s.split == Split::kTest) test_styles.insert(s.style);
  }
  EXPECT_GE(val, 6);
  EXPECT_GE(test, 6);
  EXPECT_GE(test_styles.size(), 6u);
  // A small corpus still gets a validation and a test song.
  for (int songs : {3, 5, 10}) {
    const CorpusPlan small = Plan(songs, 1);
    int v = 0, t = 0;
    for (const SongPlan& s : small.songs) v += s.split == Split::kVal, t += s.split == Split::kTest;
    EXPECT_GE(v, 1) << songs;
    EXPECT_GE(t, 1) << songs;
  }
  EXPECT_EQ(Plan(1, 1).songs[0].split, Split::kTrain);
}

TEST(SynthCorpusPlan, LargestCorpusUsesEveryTempoOnce) {
  const CorpusPlan plan = Plan(kMaxSongs, 1);
  std::set<std::string> ids;
  for (const SongPlan& s : plan.songs) {
    ids.insert(s.music_id);
    EXPECT_LE(s.spec.bpm, 160.0);
  }
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(kMaxSongs));
}

TEST(SynthCorpusPlan, DeterministicForASeed) {
  const CorpusPlan a = Plan(12, 3, 7), b = Plan(12, 3, 7), c = Plan(12, 3, 8);
  bool differs = false;
  for (std::size_t i = 0; i < a.songs.size(); ++i) {
    EXPECT_EQ(a.songs[i].spec.tonic, b.songs[i].spec.tonic);
    EXPECT_EQ(a.songs[i].spec.seed, b.songs[i].spec.seed);
    differs |= a.songs[i].spec.seed != c.songs[i].spec.seed;
  }
  for (std::size_t i = 0; i < a.dances.size(); ++i) EXPECT_EQ(a.dances[i].seed, b.dances[i].seed);
  EXPECT_TRUE(differs);
}

TEST(SynthCorpusPlan, BadCountsAreUsageErrors) {
  for (auto [songs, dances, seconds] :
       {std::tuple{0, 1, 10.0}, std::tuple{91, 1, 10.0}, std::tuple{5, 0, 10.0},
        std::tuple{5, 100, 10.0}, std::tuple{5, 1, 1.0}, std::tuple{5, 1, 700.0}}) {
    CorpusPlanSettings s;
    s.songs = songs, s.dances_per_song = dances, s.seconds = seconds;
    try {
      PlanCorpus(s);
      ADD_FAILURE() << songs << " " << dances << " " << seconds << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      EXPECT_NE(std::string(e.what()).find("--"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace choreo::synth
