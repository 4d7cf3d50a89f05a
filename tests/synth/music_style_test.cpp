// The style table: patterns fit the meter, tempos stay in 80-160 BPM, names resolve.
#include "synth/music_style.h"

#include <gtest/gtest.h>

#include <set>

#include "synth/dance_moves.h"
#include "synth/dance_style.h"

namespace choreo::synth {
namespace {

TEST(SynthMusicStyle, PatternsFitTheMeter) {
  const auto& styles = MusicStyles();
  ASSERT_EQ(styles.size(), 10u);
  std::set<std::string_view> genres;
  for (const MusicStyle& s : styles) {
    SCOPED_TRACE(std::string(s.genre));
    EXPECT_TRUE(genres.insert(s.genre).second);
    EXPECT_EQ(s.genre.substr(1), s.code);
    const std::size_t steps = s.StepsPerBar();
    for (std::string_view p : {s.drums.kick, s.drums.snare, s.drums.clap, s.drums.closed_hat,
                               s.drums.open_hat, s.drums.ride}) {
      if (!p.empty()) {
        EXPECT_EQ(p.size(), steps) << p;
      }
      EXPECT_EQ(p.find_first_not_of("Xxo."), std::string_view::npos) << p;
    }
    EXPECT_EQ(s.bass_line.size(), steps);
    EXPECT_EQ(s.chord_rhythm.size(), steps);
    EXPECT_EQ(s.bass_line.find_first_not_of("Rr357A-."), std::string_view::npos);
    EXPECT_EQ(s.chord_rhythm.find_first_not_of("x-."), std::string_view::npos);
    // Something sounds on every beat, so the beat is there to be found.
    for (int beat = 0; beat < s.beats_per_bar; ++beat) {
      const std::size_t step = beat * s.steps_per_beat;
      const bool drum = (!s.drums.kick.empty() && s.drums.kick[step] != '.') ||
                        (!s.drums.snare.empty() && s.drums.snare[step] != '.') ||
                        (!s.drums.clap.empty() && s.drums.clap[step] != '.') ||
                        (!s.drums.ride.empty() && s.drums.ride[step] != '.');
      const bool pitched =
          s.chord_rhythm[step] == 'x' ||
          std::string_view("Rr357A").find(s.bass_line[step]) != std::string_view::npos;
      EXPECT_TRUE(drum || pitched) << "beat " << beat + 1 << " is silent";
    }
    for (int digit = 0; digit <= 8; ++digit) {
      EXPECT_GE(s.TempoForDigit(digit), 80.0);
      EXPECT_LE(s.TempoForDigit(digit), 160.0);
    }
  }
  EXPECT_EQ(styles[9].beats_per_bar, 3) << "ballet jazz is a waltz";
  EXPECT_EQ(styles[8].steps_per_beat, 3) << "street jazz swings in triplets";
  EXPECT_EQ(styles[5].drums.kick, "X...X...X...X...") << "house is four on the floor";
}

TEST(SynthMusicStyle, NamesResolve) {
  EXPECT_EQ(FindMusicStyle("gHO"), 5);
  EXPECT_EQ(FindMusicStyle("HO"), 5);
  EXPECT_EQ(FindMusicStyle("mJB3"), 9);
  EXPECT_EQ(FindMusicStyle("mXX1"), -1);
  EXPECT_EQ(KeyName(9, true), "A minor");
  EXPECT_EQ(KeyName(13, false), "C# major");
  EXPECT_EQ(ChordPitchClasses(0, {7, ChordQuality::kDominant7}), (std::vector<int>{7, 11, 2, 5}));
  EXPECT_EQ(ChordPitchClasses(9, {0, ChordQuality::kMinor}), (std::vector<int>{9, 0, 4}));
}

TEST(SynthMusicStyle, EveryDanceStyleUsesKnownMovesThatFitItsMeter) {
  ASSERT_EQ(DanceStyles().size(), MusicStyles().size());
  for (std::size_t i = 0; i < DanceStyles().size(); ++i) {
    const DanceStyle& d = DanceStyles()[i];
    EXPECT_EQ(d.genre, MusicStyles()[i].genre);
    for (const auto& [name, weight] : d.moves) {
      const MoveSpec* move = FindMove(name);
      ASSERT_NE(move, nullptr) << name;
      const int meter = MusicStyles()[i].beats_per_bar;
      EXPECT_EQ(move->beats % (meter == 3 ? 3 : 2), 0) << name << " does not fit " << meter << "/4";
      EXPECT_GT(weight, 0.0);
    }
    for (std::string_view name : d.basic_moves) {
      bool listed = false;
      for (const auto& [move, weight] : d.moves) listed |= move == name;
      EXPECT_TRUE(listed) << d.genre << " basic move " << name << " is not in its vocabulary";
    }
  }
}

}  // namespace
}  // namespace choreo::synth
