// Provenance: the JSON beside a generated dance says, for every beat interval, what the synthesis
// placed there (source track, frames, stretch, transition, beat mapping), with the song's beats,
// the settings and the retrieved music; equal runs write equal bytes.
#include "search/provenance.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "storage/checksum.h"
#include "storage/file_util.h"
#include "tests/search/test_database.h"
#include "tests/support/test_support.h"

namespace choreo::search {
namespace {

using nlohmann::json;
using testdata::SharedGenerator;

struct Generated {
  Generation generation;
  json provenance;
};

Generated Generate(const GenerateSettings& settings) {
  const std::string song = testdata::SharedDatabase().held_out.front();
  Generated g{SharedGenerator().GenerateForFile(song, settings), {}};
  g.provenance = ProvenanceJson(g.generation, SharedGenerator(), settings, song, "out.bvh");
  return g;
}

TEST(Provenance, RecordsEveryBeatIntervalAsTheSynthesisPlacedIt) {
  const Generated g = Generate(GenerateSettings{});
  const json& p = g.provenance;
  EXPECT_EQ(p["format"], "choreo-provenance");
  EXPECT_EQ(p["version"], kProvenanceVersion);
  EXPECT_EQ(p["frames"], g.generation.dance.motion.FrameCount());
  EXPECT_EQ(p["beat_frames"].get<std::vector<int>>(), g.generation.song.beats);
  const storage::DatabaseIndex& index = SharedGenerator().index();
  const std::vector<PlacedSegment>& placed = g.generation.dance.segments;
  ASSERT_EQ(p["segments"].size(), placed.size());
  ASSERT_GT(placed.size(), 4u);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const json& s = p["segments"][i];
    EXPECT_EQ(s["start_frame"], placed[i].start_frame);
    EXPECT_EQ(s["end_frame"], placed[i].end_frame);
    EXPECT_EQ(s["track"], index.tracks[placed[i].track].name);
    EXPECT_EQ(s["music"], index.music[index.tracks[placed[i].track].music].id);
    EXPECT_EQ(s["source_first_frame"], placed[i].source_first_frame);
    EXPECT_EQ(s["source_last_frame"], placed[i].source_last_frame);
    EXPECT_EQ(s["stretch"], placed[i].stretch);
    EXPECT_EQ(s["transition"], placed[i].transition);
    EXPECT_EQ(s["song_beats"], placed[i].song_beats);
    EXPECT_EQ(s["source_beats"], placed[i].source_beats);
    EXPECT_EQ(s["segment"], placed[i].segment);
  }
  ASSERT_EQ(p["retrieved_music"].size(), g.generation.music.size());
  EXPECT_EQ(p["retrieved_music"][0]["id"], index.music[g.generation.music[0].index].id);
  EXPECT_EQ(p["candidates"], g.generation.pool.size());
}

TEST(Provenance, SettingsSayWhichMethodMadeTheDance) {
  const json ours = SettingsJson(SharedGenerator(), GenerateSettings{});
  const json paper = SettingsJson(SharedGenerator(), PaperSettings());
  EXPECT_NE(ours, paper);
  EXPECT_EQ(ours, SettingsJson(SharedGenerator(), GenerateSettings{}));
  EXPECT_EQ(Generate(GenerateSettings{}).provenance["settings"], ours);
}

TEST(Provenance, EqualRunsWriteEqualBytes) {
  const std::string dir = testing::ScratchDir();
  const std::string a = dir + "/a.provenance.json", b = dir + "/b.provenance.json";
  const std::string motion = dir + "/dance.bvh";
  storage::WriteFileAtomically(motion, "the motion file, as written");
  WriteProvenance(a, Generate(GenerateSettings{}).provenance, motion);
  WriteProvenance(b, Generate(GenerateSettings{}).provenance, motion);
  const auto read = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  ASSERT_FALSE(read(a).empty());
  EXPECT_EQ(read(a), read(b));
  json written = json::parse(read(a));
  EXPECT_EQ(written["output_file"]["bytes"], 27);
  EXPECT_EQ(written["output_file"]["checksum"],
            storage::BytesChecksum("the motion file, as written"));
  EXPECT_TRUE(OutputFileMatches(storage::ReadProvenance(a), motion));
  written.erase("output_file");
  EXPECT_EQ(written, Generate(GenerateSettings{}).provenance);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "a.provenance.json" || name == "b.provenance.json" || name == "dance.bvh")
        << name << " left";
  }
}

// Issue 17: the recorded size and checksum tell a damaged output (truncated, emptied, changed).
TEST(Provenance, OutputFileMatchesOnlyTheOutputAsWritten) {
  const std::string dir = testing::ScratchDir();
  const std::string motion = dir + "/dance.pkl";
  storage::WriteFileAtomically(motion, "0123456789");
  WriteProvenance(ProvenancePath(motion), Generate(GenerateSettings{}).provenance, motion);
  const storage::Provenance p = storage::ReadProvenance(ProvenancePath(motion));
  EXPECT_TRUE(OutputFileMatches(p, motion));
  for (const std::string damaged : {"01234", "", "0123456788"}) {
    storage::WriteFileAtomically(motion, damaged);
    EXPECT_FALSE(OutputFileMatches(p, motion)) << "'" << damaged << "'";
  }
  std::filesystem::remove(motion);
  EXPECT_FALSE(OutputFileMatches(p, motion));
  // Named after the whole output name: two formats of one stem keep their own.
  EXPECT_EQ(ProvenancePath(dir + "/x.bvh"), dir + "/x.bvh.provenance.json");
  EXPECT_NE(ProvenancePath(dir + "/x.bvh"), ProvenancePath(dir + "/x.pkl"));
}

}  // namespace
}  // namespace choreo::search
