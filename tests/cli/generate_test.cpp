// choreo generate and choreo batch through the binary: outputs, exit codes, messages, the
// provenance, batch summaries and reruns, and bad input.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "storage/checksum.h"
#include "storage/file_util.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunChoreo;

struct CliDatabase {
  std::string corpus, db;
  std::vector<std::string> test_songs;
};

// A small synthetic corpus and database made with the binary once for every test process.
const CliDatabase& Shared() {
  static const CliDatabase shared = [] {
    const fs::path root = fs::path(testing::ScratchRoot()) / "cli-generate-db-v1";
    fs::create_directories(root);
    CliDatabase d;
    d.corpus = (root / "corpus").string();
    d.db = (root / "db").string();
    const int fd = open((root / "lock").c_str(), O_CREAT | O_RDWR, 0644);
    flock(fd, LOCK_EX);
    if (!fs::exists(root / "done")) {
      fs::remove_all(d.corpus);
      fs::remove_all(d.db);
      const auto synth = RunChoreo({"synth", "-o", d.corpus, "--songs", "10", "--dances-per-song",
                                    "2", "--seconds", "10", "-q"});
      EXPECT_EQ(synth.exit_code, 0) << synth.err;
      const auto index = RunChoreo({"index", d.corpus, "-o", d.db, "--split", "train", "--clusters",
                                    "12", "--pca", "8", "-q"});
      EXPECT_EQ(index.exit_code, 0) << index.err;
      std::ofstream(root / "done") << "ok\n";
    }
    flock(fd, LOCK_UN);
    close(fd);
    const json manifest = json::parse(std::ifstream(fs::path(d.corpus) / "synth.json"));
    for (const json& m : manifest["music"]) {
      if (m["split"] != "train") {
        d.test_songs.push_back((fs::path(d.corpus) / m["file"].get<std::string>()).string());
      }
    }
    return d;
  }();
  return shared;
}

TEST(GenerateCommand, WritesTheDanceAndItsProvenance) {
  const CliDatabase& d = Shared();
  ASSERT_FALSE(d.test_songs.empty());
  const std::string dir = testing::ScratchDir();
  const auto r = RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + "/dance.pkl"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("beat intervals"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dp"), std::string::npos);
  ASSERT_TRUE(fs::is_regular_file(dir + "/dance.pkl"));
  const json p = json::parse(storage::ReadFile(dir + "/dance.pkl.provenance.json"));
  EXPECT_EQ(p["song"], d.test_songs[0]);
  EXPECT_FALSE(p["segments"].empty());
  // The pickle loads in Python with the AIST++ keys and as many frames as the provenance says.
  const auto py = testing::RunShell(
      "/usr/bin/python3 -c \"import pickle; d = pickle.load(open('" + dir +
      "/dance.pkl', 'rb')); print(d['smpl_poses'].shape[0], d['smpl_trans'].shape[1])\"");
  ASSERT_EQ(py.exit_code, 0) << py.err;
  EXPECT_EQ(py.out, std::to_string(p["frames"].get<int>()) + " 3\n");
}

// The page embeds the song, the motion and the provenance's segments: its size grows with them,
// and it names the song and the source tracks.
TEST(GenerateCommand, PreviewPageHoldsTheSongAndTheSegments) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  auto r = RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + "/dance.bvh", "--preview",
                      dir + "/page.html"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(dir + "/page.html"), std::string::npos) << r.out;
  const std::string page = storage::ReadFile(dir + "/page.html");
  EXPECT_NE(page.find("<html"), std::string::npos);
  EXPECT_NE(page.find(fs::path(d.test_songs[0]).filename().string()), std::string::npos);
  EXPECT_NE(page.find("audio/ogg"), std::string::npos);  // the WAV, transcoded and embedded
  const json p = json::parse(storage::ReadFile(dir + "/dance.bvh.provenance.json"));
  EXPECT_NE(page.find(p["segments"][0]["track"].get<std::string>()), std::string::npos);
  EXPECT_EQ(page.find("http://"), std::string::npos);  // nothing fetched at view time
  EXPECT_EQ(page.find("https://"), std::string::npos);
  // A preview that is not .html is a usage error before any work.
  r = RunChoreo(
      {"generate", d.db, d.test_songs[0], "-o", dir + "/b.bvh", "--preview", dir + "/page.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("page.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/b.bvh"));
}

TEST(GenerateCommand, SameBytesAtAnyThreadCount) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  for (const char* j : {"1", "2"}) {
    const auto r = RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + "/j" + j + ".pkl",
                              "-j", j, "--init-pose", "random", "--seed", "5", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(storage::ReadFile(dir + "/j1.pkl"), storage::ReadFile(dir + "/j2.pkl"));
}

TEST(GenerateCommand, BadInputIsReportedByName) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  // Unreadable song: exit 1 naming it, no output left behind.
  storage::WriteFileAtomically(dir + "/noise.wav", "this is not a wav file");
  auto r = RunChoreo({"generate", d.db, dir + "/noise.wav", "-o", dir + "/a.pkl"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("noise.wav"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/a.pkl"));
  // An output format choreo does not write: a usage error, before any work.
  r = RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + "/a.fbx"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a.fbx"), std::string::npos) << r.err;
  // Options out of range.
  EXPECT_EQ(RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + "/a.pkl", "--n-music", "0"})
                .exit_code,
            2);
  // Not a database.
  r = RunChoreo({"generate", dir, d.test_songs[0], "-o", dir + "/a.pkl"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(dir), std::string::npos) << r.err;
  // An init pose that is not a motion file.
  storage::WriteFileAtomically(dir + "/pose.pkl", "garbage");
  r = RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + "/a.pkl", "--init-pose",
                 dir + "/pose.pkl:0"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("pose.pkl"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/a.pkl"));
}

TEST(GenerateCommand, DatabaseOfAnotherSchemaVersionIsRefused) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  fs::copy(d.db, dir + "/db", fs::copy_options::recursive);
  json manifest = json::parse(storage::ReadFile(dir + "/db/manifest.json"));
  manifest["schema_version"] = 999;
  storage::WriteFileAtomically(dir + "/db/manifest.json", manifest.dump());
  const auto r = RunChoreo({"generate", dir + "/db", d.test_songs[0], "-o", dir + "/a.pkl"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("manifest.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("schema"), std::string::npos) << r.err;
}

TEST(BatchCommand, OneBadSongDoesNotStopTheRestAndARerunSkipsFinishedSongs) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  fs::create_directories(dir + "/songs");
  for (std::size_t i = 0; i < 2 && i < d.test_songs.size(); ++i) {
    fs::copy_file(d.test_songs[i], dir + "/songs/" + fs::path(d.test_songs[i]).filename().string());
  }
  storage::WriteFileAtomically(dir + "/songs/broken.wav", "not audio at all");
  auto r = RunChoreo({"batch", d.db, dir + "/songs", "-o", dir + "/out", "--format", "pkl"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("broken.wav"), std::string::npos) << r.err;

  json summary = json::parse(storage::ReadFile(dir + "/out/batch-summary.json"));
  const int good = static_cast<int>(std::min<std::size_t>(2, d.test_songs.size()));
  EXPECT_EQ(summary["generated"], good);
  EXPECT_EQ(summary["failed"], 1);
  for (const json& s : summary["songs"]) {
    if (s["status"] == "generated") {
      EXPECT_TRUE(fs::is_regular_file(s["output"].get<std::string>()));
      for (const char* phase : {"analysis", "retrieval", "kernel", "dp", "synthesis", "writing"}) {
        EXPECT_TRUE(s["timings"].contains(phase)) << phase;
      }
    } else {
      EXPECT_NE(s["error"].get<std::string>().find("broken.wav"), std::string::npos);
    }
  }
  EXPECT_FALSE(fs::exists(dir + "/out/broken.pkl"));
  // A rerun skips the finished songs (and fails the broken one again).
  r = RunChoreo({"batch", d.db, dir + "/songs", "-o", dir + "/out", "--format", "pkl"});
  EXPECT_EQ(r.exit_code, 1);
  summary = json::parse(storage::ReadFile(dir + "/out/batch-summary.json"));
  EXPECT_EQ(summary["skipped"], good);
  EXPECT_EQ(summary["generated"], 0);
  // Other settings: generated again.
  fs::remove(dir + "/songs/broken.wav");
  r = RunChoreo(
      {"batch", d.db, dir + "/songs", "-o", dir + "/out", "--format", "pkl", "--lambda", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  summary = json::parse(storage::ReadFile(dir + "/out/batch-summary.json"));
  EXPECT_EQ(summary["generated"], good);
  // --preview: a rerun makes the missing pages (and nothing else); each is beside its dance.
  r = RunChoreo({"batch", d.db, dir + "/songs", "-o", dir + "/out", "--format", "pkl", "--lambda",
                 "2", "--preview", "-q"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  summary = json::parse(storage::ReadFile(dir + "/out/batch-summary.json"));
  EXPECT_EQ(summary["generated"], good);
  for (const json& s : summary["songs"]) {
    const fs::path page = fs::path(s["output"].get<std::string>()).replace_extension(".html");
    EXPECT_TRUE(fs::is_regular_file(page)) << page;
  }
  r = RunChoreo({"batch", d.db, dir + "/songs", "-o", dir + "/out", "--format", "pkl", "--lambda",
                 "2", "--preview", "-q"});
  summary = json::parse(storage::ReadFile(dir + "/out/batch-summary.json"));
  EXPECT_EQ(summary["skipped"], good);
}

// The pipeline's last step: `choreo eval` on dances `choreo batch` generated, against the
// database's own dances, with the songs for BeatAlign and the provenance for the seams.
TEST(BatchCommand, AZeroByteSongIsReportedOnceSayingItIsEmpty) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  storage::WriteFileAtomically(dir + "/empty.wav", "");
  const auto r = RunChoreo({"batch", d.db, dir + "/empty.wav", "-o", dir + "/out"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  std::istringstream lines(r.err);
  int reported = 0;
  for (std::string line; std::getline(lines, line);)
    reported += line.find("empty.wav") != line.npos;
  EXPECT_EQ(reported, 1) << r.err;
  EXPECT_NE(r.err.find("empty.wav: cannot decode audio: the file is empty"), std::string::npos)
      << r.err;
}

TEST(BatchCommand, GeneratedDancesEvaluateWithEveryMetric) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  ASSERT_GE(d.test_songs.size(), 2u);
  std::vector<std::string> args = {"batch", d.db};
  args.insert(args.end(), d.test_songs.begin(), d.test_songs.end());
  for (const char* a : {"-o", "", "--format", "pkl", "-q"}) args.push_back(a);
  args[args.size() - 4] = dir + "/out";
  auto r = RunChoreo(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string music = (fs::path(d.corpus) / "music").string();
  r = RunChoreo({"eval", "--pred", dir + "/out", "--gt", d.db, "--music", music, "--crop", "0",
                 "--json", dir + "/eval.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const char* word : {"FID_k", "FID_g", "Dist_k", "Dist_g", "BeatAlign", "PFC", "seams"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word << " missing from\n" << r.out;
  }
  const json j = json::parse(storage::ReadFile(dir + "/eval.json"));
  for (const char* key :
       {"fid_k", "fid_g", "dist_k", "dist_g", "dist_k_gt", "dist_g_gt", "beat_align", "pfc"}) {
    ASSERT_TRUE(j[key].is_number()) << key << " = " << j[key];
    EXPECT_TRUE(std::isfinite(j[key].get<double>())) << key;
  }
  EXPECT_EQ(j["pred"]["count"], static_cast<int>(d.test_songs.size()));
  EXPECT_EQ(j["pred"]["beat_align_count"], static_cast<int>(d.test_songs.size()));
  EXPECT_GT(j["beat_align"].get<double>(), 0.0);
  EXPECT_FALSE(j["seams"].is_null());
}

TEST(BatchCommand, MissingInputsAndBadFormatsAreUsageOrNotFound) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  auto r = RunChoreo({"batch", d.db, dir + "/nothing-here", "-o", dir + "/out"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("nothing-here"), std::string::npos) << r.err;
  r = RunChoreo({"batch", d.db, d.test_songs[0], "-o", dir + "/out", "--format", "fbx"});
  EXPECT_EQ(r.exit_code, 2);
}

// glTF outputs: generate writes a .glb whose animation extras hold the provenance written beside
// it, and batch takes --format glb / gltf.
TEST(GenerateCommand, GlbCarriesTheProvenanceAndBatchWritesGltf) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  const auto r = RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + "/dance.glb"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string glb = storage::ReadFile(dir + "/dance.glb");
  ASSERT_EQ(glb.substr(0, 4), "glTF");
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const json document = json::parse(glb.substr(20, json_length));
  json provenance = json::parse(storage::ReadFile(dir + "/dance.glb.provenance.json"));
  // The file beside it adds the size and checksum of the .glb, which cannot hold its own.
  EXPECT_TRUE(provenance.contains("output_file"));
  provenance.erase("output_file");
  EXPECT_EQ(document["animations"][0]["extras"]["provenance"], provenance);
  EXPECT_EQ(document["animations"][0]["extras"]["frames"], provenance["frames"]);
  EXPECT_EQ(document["asset"]["extras"]["song"], d.test_songs[0]);
  const auto batch =
      RunChoreo({"batch", d.db, d.test_songs[0], "-o", dir + "/out", "--format", "gltf", "-q"});
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  const std::string stem = fs::path(d.test_songs[0]).stem().string();
  EXPECT_TRUE(fs::is_regular_file(dir + "/out/" + stem + ".gltf"));
}

// Every setting of docs/architecture.md, "Beyond the paper": a bad value is a usage error (exit 2)
// naming the option, for generate and for batch, before any work.
TEST(GenerateCommand, BadValuesOfEverySettingNameTheOption) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  const std::vector<std::vector<std::string>> bad = {
      {"--tempo-weight", "-1"},     {"--tempo-weight", "fast"},     {"--fitting-candidates", "-5"},
      {"--max-music", "0"},         {"--stretch-weight", "-0.5"},   {"--seam", "crossfade"},
      {"--seam-half-life", "0"},    {"--floor-radius", "-1"},       {"--floor-pull", "0"},
      {"--stretch-weight", "nan"},  {"--foot-lock-speed", "0"},     {"--foot-lock-height", "-1"},
      {"--foot-lock-release", "0"}, {"--half-time-accent", "-0.1"}, {"--half-time-accent", "1"}};
  for (const char* command : {"generate", "batch"}) {
    for (const auto& option : bad) {
      const std::string out = dir + "/" + command + "-out" + (command[0] == 'g' ? ".pkl" : "");
      const auto r =
          RunChoreo({command, d.db, d.test_songs[0], "-o", out, option[0], option[1], "-q"});
      EXPECT_EQ(r.exit_code, 2) << command << " " << option[0] << " " << option[1] << ": " << r.err;
      EXPECT_NE(r.err.find(option[0]), std::string::npos)
          << command << " " << option[0] << " " << option[1] << ": " << r.err;
      EXPECT_FALSE(fs::exists(out)) << command << " " << option[0];
    }
  }
}

// --paper is the paper's method: retrieval by label PDF alone (n = 1), one source beat per song
// beat, the 5 + 5 -> 3 blend, no floor; other options still apply on top of it.
TEST(GenerateCommand, PaperFlagSelectsThePapersMethod) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  auto r = RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + "/paper.pkl", "--paper",
                      "--beam", "0", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json p = json::parse(storage::ReadFile(dir + "/paper.pkl.provenance.json"));
  EXPECT_EQ(p["settings"]["beat_multiples"], false);
  EXPECT_EQ(p["settings"]["stretch_weight"], 0.0);
  EXPECT_EQ(p["settings"]["tempo_weight"], 0.0);
  EXPECT_EQ(p["settings"]["seam"], "blend");
  EXPECT_EQ(p["settings"]["floor_radius"], 0.0);
  EXPECT_EQ(p["settings"]["mode"], "exact");  // --beam 0 on top of --paper
  EXPECT_EQ(p["retrieved_music"].size(), 1u);
  for (const json& s : p["segments"]) {
    EXPECT_EQ(s["song_beats"], 1);
    EXPECT_EQ(s["source_beats"], 1);
  }
  r = RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + "/new.pkl", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json n = json::parse(storage::ReadFile(dir + "/new.pkl.provenance.json"));
  EXPECT_EQ(n["settings"]["beat_multiples"], true);
  EXPECT_EQ(n["settings"]["seam"], "inertialize");
  r = RunChoreo({"batch", d.db, d.test_songs[0], "-o", dir + "/batch", "--paper", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

// Issue 17: a rerun redoes a song whose output no longer has the size and checksum its
// provenance recorded (truncated, emptied, changed), and skips the intact ones.
TEST(BatchCommand, ARerunRedoesADamagedOutput) {
  const CliDatabase& d = Shared();
  ASSERT_GE(d.test_songs.size(), 1u);
  const std::string dir = testing::ScratchDir();
  const std::string out = dir + "/out/" + fs::path(d.test_songs[0]).stem().string() + ".bvh";
  auto r = RunChoreo({"batch", d.db, d.test_songs[0], "-o", dir + "/out", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string original = storage::ReadFile(out);
  std::string changed = original;
  changed[changed.size() / 2] = changed[changed.size() / 2] == '1' ? '2' : '1';
  for (const std::string& damaged : {original.substr(0, 1000), std::string(), changed}) {
    storage::WriteFileAtomically(out, damaged);
    r = RunChoreo({"batch", d.db, d.test_songs[0], "-o", dir + "/out", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json summary = json::parse(storage::ReadFile(dir + "/out/batch-summary.json"));
    EXPECT_EQ(summary["generated"], 1) << damaged.size() << " bytes";
    EXPECT_EQ(storage::ReadFile(out), original);
  }
  r = RunChoreo({"batch", d.db, d.test_songs[0], "-o", dir + "/out", "-q"});
  EXPECT_EQ(json::parse(storage::ReadFile(dir + "/out/batch-summary.json"))["skipped"], 1);
}

// Issue 17: the HTML page of `batch --preview` is recorded in the provenance (size and
// checksum) like the dance, so a rerun redoes a song whose page is truncated, emptied or changed.
TEST(BatchCommand, ARerunRedoesADamagedPreviewPage) {
  const CliDatabase& d = Shared();
  ASSERT_GE(d.test_songs.size(), 1u);
  const std::string dir = testing::ScratchDir();
  const std::string stem = dir + "/out/" + fs::path(d.test_songs[0]).stem().string();
  const std::vector<std::string> batch = {"batch",     d.db, d.test_songs[0], "-o", dir + "/out",
                                          "--preview", "-q"};
  auto r = RunChoreo(batch);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = storage::ReadFile(stem + ".html");
  const json record = json::parse(storage::ReadFile(stem + ".bvh.provenance.json"))["preview_file"];
  EXPECT_EQ(record["bytes"], page.size());
  EXPECT_EQ(record["checksum"], storage::FileChecksum(stem + ".html"));
  std::string changed = page;
  changed[changed.size() / 2] = changed[changed.size() / 2] == 'a' ? 'b' : 'a';
  for (const std::string& damaged : {page.substr(0, 1000), std::string(), changed}) {
    storage::WriteFileAtomically(stem + ".html", damaged);
    r = RunChoreo(batch);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json summary = json::parse(storage::ReadFile(dir + "/out/batch-summary.json"));
    EXPECT_EQ(summary["generated"], 1) << damaged.size() << " bytes";
    EXPECT_EQ(storage::ReadFile(stem + ".html"), page);
  }
  r = RunChoreo(batch);
  EXPECT_EQ(json::parse(storage::ReadFile(dir + "/out/batch-summary.json"))["skipped"], 1);
}

// Issue 17: -o x.bvh and -o x.pkl each keep their own provenance.
TEST(GenerateCommand, EachOutputNameHasItsOwnProvenance) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  for (const char* name : {"/x.bvh", "/x.pkl"}) {
    const auto r = RunChoreo({"generate", d.db, d.test_songs[0], "-o", dir + name, "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* name : {"/x.bvh", "/x.pkl"}) {
    const json p = json::parse(storage::ReadFile(dir + name + ".provenance.json"));
    EXPECT_EQ(p["output"], dir + name);
  }
  EXPECT_FALSE(fs::exists(dir + "/x.provenance.json"));
}

// Mounts a small tmpfs at `dir` (root only); false when that is not possible.
bool MountSmallDisk(const std::string& dir, const char* size) {
  fs::create_directories(dir);
  return ::geteuid() == 0 &&
         testing::RunShell("mount -t tmpfs -o size=" + std::string(size) + " tmpfs '" + dir + "'")
                 .exit_code == 0;
}

// Issue 17: a full disk is an error naming the file (exit 1), no crash, no HDF5 error stack,
// nothing half-written left, in each command that writes HDF5.
TEST(GenerateCommand, AFullDiskIsAClearErrorInEveryHdf5Writer) {
  const CliDatabase& d = Shared();
  const std::string dir = testing::ScratchDir();
  const std::string disk = dir + "/disk";
  if (!MountSmallDisk(disk, "2m")) {
    if (std::getenv("CI") != nullptr && std::string(std::getenv("CI")) == "true") {
      FAIL() << "cannot mount a tmpfs (needs root), and CI=true";
    }
    GTEST_SKIP() << "cannot mount a tmpfs (needs root): the full-disk CLI test is skipped";
  }
  // Fill the disk to within about 100 KB, so each output runs out of space part way.
  testing::RunShell("dd if=/dev/zero of='" + disk + "/fill' bs=1k count=1900 2>/dev/null");
  const std::vector<std::vector<std::string>> commands = {
      {"index", d.corpus, "-o", disk + "/db", "--split", "train", "--clusters", "12", "--pca", "8",
       "-q"},
      {"analyze", d.test_songs[0], "-o", disk + "/song.h5", "-q"},
      {"generate", d.db, d.test_songs[0], "-o", disk + "/dance.h5", "-q"}};
  for (const auto& command : commands) {
    const auto r = RunChoreo(command);
    EXPECT_EQ(r.exit_code, 1) << command[0] << ": " << r.err;
    EXPECT_NE(r.err.find(disk), std::string::npos) << command[0] << ": " << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("HDF5-DIAG"), std::string::npos) << command[0] << ": " << r.err;
    EXPECT_LT(std::count(r.err.begin(), r.err.end(), '\n'), 5) << command[0] << ": " << r.err;
  }
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(disk)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp-") != std::string::npos || name == "song.h5" || name == "dance.h5" ||
        name.rfind("shard-", 0) == 0) {
      left.push_back(e.path().string());
    }
  }
  testing::RunShell("umount '" + disk + "'");
  EXPECT_TRUE(left.empty()) << left.front() << " left behind";
}

}  // namespace
}  // namespace choreo
