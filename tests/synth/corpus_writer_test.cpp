// The synthetic corpus on disk: the AIST++ layout, pickles that Python loads with AIST++'s keys,
// shapes and dtypes, readable WAVs with their beats, music-disjoint splits, the same bytes at
// any thread count, clean replacement of an earlier corpus, and no half-written files.
#include "synth/corpus_writer.h"

#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "core/parallel.h"
#include "storage/audio_file.h"
#include "storage/file_util.h"
#include "tests/support/test_support.h"

namespace choreo::synth {
namespace {
namespace fs = std::filesystem;

SyntheticCorpusSettings Small(int songs = 3, int dances = 2, double seconds = 4.0) {
  SyntheticCorpusSettings s;
  s.plan.songs = songs;
  s.plan.dances_per_song = dances;
  s.plan.seconds = seconds;
  s.plan.seed = 5;
  return s;
}

std::set<std::string> Lines(const fs::path& path) {
  std::ifstream in(path);
  std::set<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.insert(line);
  return lines;
}

std::vector<std::string> AllFiles(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir).string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class RecordingProgress : public ProgressSink {
 public:
  void Begin(const std::string& phase, std::size_t total) override {
    std::lock_guard<std::mutex> lock(mutex_);
    phases.push_back({phase, total});
  }
  void Advance(std::size_t done) override {
    std::lock_guard<std::mutex> lock(mutex_);
    last_done = std::max(last_done, done);
  }
  void End() override {}
  std::vector<std::pair<std::string, std::size_t>> phases;
  std::size_t last_done = 0;

 private:
  std::mutex mutex_;
};

TEST(SyntheticCorpus, WritesTheAistLayout) {
  const fs::path dir = testing::ScratchDir() + "/corpus";
  RecordingProgress progress;
  const SyntheticCorpusSummary summary = WriteSyntheticCorpus(dir.string(), Small(), progress);
  EXPECT_EQ(summary.songs, 3);
  EXPECT_EQ(summary.dances, 6);
  EXPECT_NEAR(summary.dance_seconds, 24.0, 1e-9);
  ASSERT_EQ(progress.phases.size(), 2u);
  EXPECT_EQ(progress.phases[0].second, 3u);
  EXPECT_EQ(progress.phases[1].second, 6u);
  EXPECT_EQ(progress.last_done, 6u);

  const synth::CorpusPlan plan = synth::PlanCorpus(Small().plan);
  std::set<std::string> sequences;
  for (const synth::DancePlan& d : plan.dances) {
    sequences.insert(d.name);
    EXPECT_TRUE(fs::is_regular_file(dir / "motions" / (d.name + ".pkl"))) << d.name;
  }
  for (const synth::SongPlan& s : plan.songs) {
    EXPECT_TRUE(fs::is_regular_file(dir / "music" / (s.music_id + ".wav"))) << s.music_id;
    const auto beats =
        nlohmann::json::parse(std::ifstream(dir / "music" / (s.music_id + ".beats.json")));
    EXPECT_EQ(beats["music_id"], s.music_id);
    EXPECT_EQ(beats["bpm"].get<double>(), s.spec.bpm);
    const auto times = beats["beat_times"].get<std::vector<double>>();
    ASSERT_GE(times.size(), 4u);
    EXPECT_NEAR(times[0], s.spec.first_beat_s, 1e-3);
    EXPECT_NEAR(times[1] - times[0], 60.0 / s.spec.bpm, 2e-3);
    EXPECT_LT(times.back(), 4.0);
  }
  // Splits: every sequence in exactly one, and no music in two.
  std::set<std::string> seen;
  std::map<std::string, std::string> split_of_music;
  for (const char* split : {"train", "val", "test"}) {
    for (const std::string& name :
         Lines(dir / "splits" / (std::string("crossmodal_") + split + ".txt"))) {
      EXPECT_TRUE(sequences.count(name)) << name;
      EXPECT_TRUE(seen.insert(name).second) << name << " in two splits";
      const std::string music = name.substr(name.find("_m") + 1, 4);
      auto [it, inserted] = split_of_music.emplace(music, split);
      EXPECT_EQ(it->second, split) << music << " is in two splits";
    }
  }
  EXPECT_EQ(seen, sequences);
  EXPECT_TRUE(fs::is_regular_file(dir / "ignore_list.txt"));
  EXPECT_EQ(fs::file_size(dir / "ignore_list.txt"), 0u);
  // The manifest describes it.
  const auto manifest = nlohmann::json::parse(std::ifstream(dir / "synth.json"));
  EXPECT_EQ(manifest["seed"], 5);
  EXPECT_EQ(manifest["songs"], 3);
  EXPECT_EQ(manifest["sequences"].size(), 6u);
  EXPECT_EQ(manifest["styles"].size(), 10u);
  EXPECT_EQ(manifest["music"][0]["id"], plan.songs[0].music_id);
  EXPECT_FALSE(manifest["sequences"][0]["moves"].empty());
  for (const std::string& f : AllFiles(dir)) EXPECT_EQ(f.find(".tmp-"), std::string::npos) << f;
}

TEST(SyntheticCorpus, PicklesLoadInPythonWithTheAistKeysShapesAndDtypes) {
  const fs::path dir = testing::ScratchDir() + "/corpus";
  NullProgress progress;
  WriteSyntheticCorpus(dir.string(), Small(2, 2, 3.0), progress);
  const std::string script =
      "import pickle, numpy as np, sys, glob, os\n"
      "files = sorted(glob.glob(os.path.join(sys.argv[1], 'motions', '*.pkl')))\n"
      "assert len(files) == 4, files\n"
      "for f in files:\n"
      "    d = pickle.load(open(f, 'rb'))\n"
      "    assert sorted(d) == ['smpl_loss', 'smpl_poses', 'smpl_scaling', 'smpl_trans'], "
      "sorted(d)\n"
      "    p, t, s = d['smpl_poses'], d['smpl_trans'], d['smpl_scaling']\n"
      "    assert p.shape == (180, 72) and p.dtype == np.float32, (p.shape, p.dtype)\n"
      "    assert t.shape == (180, 3) and t.dtype == np.float32\n"
      "    assert s.shape == (1,) and s.dtype == np.float32\n"
      "    assert 85 < s[0] < 105, s  # AIST++-like scaling: trans is in AIST++ units\n"
      "    root = t / s\n"
      "    assert 0.6 < root[:, 1].min() and root[:, 1].max() < 1.1, root[:, 1]\n"
      "    assert np.isfinite(p).all() and np.linalg.norm(p.reshape(-1, 24, 3), axis=2).max() <= "
      "np.pi + 1e-4\n"
      "    assert p.std(axis=0).max() > 0.01  # it moves\n"
      "print('ok')\n";
  const auto result = testing::RunPython(script, {dir.string()});
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_EQ(result.out, "ok\n");
}

TEST(SyntheticCorpus, PicklesHaveTheStructureOfARealAistPlusPlusPickle) {
  CHOREO_REQUIRE_SHARED();
  const fs::path dir = testing::ScratchDir() + "/corpus";
  NullProgress progress;
  WriteSyntheticCorpus(dir.string(), Small(1, 1, 2.0), progress);
  const std::string script =
      "import pickle, sys, glob, os\n"
      "real = pickle.load(open(sys.argv[1], 'rb'))\n"
      "ours = pickle.load(open(glob.glob(os.path.join(sys.argv[2], 'motions', '*.pkl'))[0], "
      "'rb'))\n"
      "assert sorted(real) == sorted(ours), (sorted(real), sorted(ours))\n"
      "for k in real:\n"
      "    assert type(real[k]) == type(ours[k]), k\n"
      "    if hasattr(real[k], 'dtype'):\n"
      "        assert real[k].dtype == ours[k].dtype and real[k].ndim == ours[k].ndim, k\n"
      "        assert real[k].shape[1:] == ours[k].shape[1:], k\n"
      "print('ok')\n";
  const std::string real =
      testing::SharedDir() + "/data/motions/aistpp/gBR_sBM_cAll_d04_mBR2_ch08.pkl";
  const auto result = testing::RunPython(script, {real, dir.string()});
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
}

TEST(SyntheticCorpus, WavsAreReadableAt44100Hz) {
  const fs::path dir = testing::ScratchDir() + "/corpus";
  NullProgress progress;
  WriteSyntheticCorpus(dir.string(), Small(2, 1, 3.0), progress);
  for (const auto& e : fs::directory_iterator(dir / "music")) {
    if (e.path().extension() != ".wav") continue;
    SF_INFO info{};
    SNDFILE* f = sf_open(e.path().c_str(), SFM_READ, &info);
    ASSERT_NE(f, nullptr) << e.path();
    EXPECT_EQ(info.samplerate, 44100);
    EXPECT_EQ(info.channels, 1);
    EXPECT_EQ(info.frames, 3 * 44100);
    std::vector<float> samples(info.frames);
    sf_readf_float(f, samples.data(), info.frames);
    sf_close(f);
    float peak = 0.0f;
    for (float x : samples) peak = std::max(peak, std::abs(x));
    EXPECT_NEAR(peak, 0.89f, 1e-3);
  }
}

TEST(SyntheticCorpus, SameBytesAtAnyThreadCount) {
  const fs::path root = testing::ScratchDir();
  NullProgress progress;
  {
    ThreadLimit one(1);
    WriteSyntheticCorpus((root / "one").string(), Small(3, 2, 3.0), progress);
  }
  {
    ThreadLimit two(2);
    WriteSyntheticCorpus((root / "two").string(), Small(3, 2, 3.0), progress);
  }
  const std::vector<std::string> files = AllFiles(root / "one");
  ASSERT_EQ(files, AllFiles(root / "two"));
  EXPECT_EQ(files.size(), 6u + 6u + 3u + 1u + 1u);  // pkl, wav + beats, splits, ignore, manifest
  for (const std::string& f : files) {
    EXPECT_EQ(storage::ReadFile((root / "one" / f).string()),
              storage::ReadFile((root / "two" / f).string()))
        << f;
  }
}

TEST(SyntheticCorpus, ReplacesAnEarlierCorpusAndLeavesOtherFilesAlone) {
  const fs::path dir = testing::ScratchDir() + "/corpus";
  NullProgress progress;
  WriteSyntheticCorpus(dir.string(), Small(4, 2, 2.0), progress);
  std::ofstream(dir / "notes.txt") << "mine";
  SyntheticCorpusSettings smaller = Small(2, 1, 2.0);
  smaller.replace_other_settings = true;
  const SyntheticCorpusSummary second = WriteSyntheticCorpus(dir.string(), smaller, progress);
  EXPECT_EQ(second.removed_stale, (4 * 2 - 2) + (4 - 2) * 2);
  std::size_t pickles = 0, wavs = 0;
  for (const auto& e : fs::directory_iterator(dir / "motions"))
    pickles += e.path().extension() == ".pkl";
  for (const auto& e : fs::directory_iterator(dir / "music"))
    wavs += e.path().extension() == ".wav";
  EXPECT_EQ(pickles, 2u);
  EXPECT_EQ(wavs, 2u);
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
}

TEST(SyntheticCorpus, RefusesAFolderOfOtherFilesAndResumesAnInterruptedRun) {
  const fs::path root = testing::ScratchDir();
  const fs::path dir = root / "corpus";
  fs::create_directories(dir / "music");
  fs::create_directories(dir / "splits");
  std::ofstream(dir / "music" / "mBR0.wav") << "the user's song";
  NullProgress progress;
  try {
    WriteSyntheticCorpus(dir.string(), Small(2, 1, 2.0), progress);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("not an earlier `choreo synth` corpus"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(storage::ReadFile((dir / "music" / "mBR0.wav").string()), "the user's song");
  EXPECT_EQ(AllFiles(dir), std::vector<std::string>{"music/mBR0.wav"});
  // A run interrupted after it set the earlier synth.json aside still counts as a synth corpus.
  const fs::path other = root / "other";
  WriteSyntheticCorpus(other.string(), Small(2, 1, 2.0), progress);
  fs::rename(other / "synth.json", other / ".synth.json.partial");
  WriteSyntheticCorpus(other.string(), Small(2, 1, 2.0), progress);
  EXPECT_TRUE(fs::exists(other / "synth.json"));
  EXPECT_FALSE(fs::exists(other / ".synth.json.partial"));
}

std::map<std::string, std::string> Contents(const fs::path& dir) {
  std::map<std::string, std::string> contents;
  for (const std::string& f : AllFiles(dir)) contents[f] = storage::ReadFile((dir / f).string());
  return contents;
}

TEST(SyntheticCorpus, RefusesAnEarlierCorpusOfOtherSettingsUnlessAskedAndRedoesTheSame) {
  const fs::path dir = testing::ScratchDir() + "/corpus";
  NullProgress progress;
  WriteSyntheticCorpus(dir.string(), Small(3, 1, 2.0), progress);
  const auto before = Contents(dir);
  // Other settings: a usage error naming the folder and each setting that differs; nothing moves.
  SyntheticCorpusSettings other = Small(2, 1, 3.0);
  other.plan.seed = 6;
  try {
    WriteSyntheticCorpus(dir.string(), other, progress);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    const std::string what = e.what();
    for (const char* part : {"made with other settings", "--songs 2 (it has 3)",
                             "--seconds 3.0 (it has 2.0)", "--seed 6 (it has 5)", "--force"}) {
      EXPECT_NE(what.find(part), std::string::npos) << part << " in: " << what;
    }
    EXPECT_EQ(what.rfind(dir.string(), 0), 0u) << what;
    EXPECT_EQ(what.find("dances-per-song"), std::string::npos) << "it is the same: " << what;
  }
  EXPECT_EQ(Contents(dir), before);
  // The same settings again: the same corpus, byte for byte.
  WriteSyntheticCorpus(dir.string(), Small(3, 1, 2.0), progress);
  EXPECT_EQ(Contents(dir), before);
  // A run of other settings that was asked for and interrupted (its partial manifest left) is
  // resumed by the same settings, refused for the first ones, and leaves no file of either.
  other.replace_other_settings = true;
  WriteSyntheticCorpus(dir.string(), other, progress);
  const auto other_corpus = Contents(dir);
  fs::remove(dir / "synth.json");
  storage::WriteFileAtomically((dir / ".synth.json.partial").string(),
                               nlohmann::json{{"seed", 6},
                                              {"songs", 2},
                                              {"dances_per_song", 1},
                                              {"seconds", 3.0},
                                              {"sample_rate", 44100.0},
                                              {"fps", 60.0},
                                              {"floor_height_m", 0.0},
                                              {"files", {"music/mBR0.wav", "music/mZZ9.wav"}}}
                                   .dump());
  std::ofstream(dir / "music" / "mZZ9.wav") << "written by the interrupted run";
  const auto interrupted = Contents(dir);
  EXPECT_THROW(WriteSyntheticCorpus(dir.string(), Small(3, 1, 2.0), progress), Error);
  EXPECT_EQ(Contents(dir), interrupted);
  other.replace_other_settings = false;
  WriteSyntheticCorpus(dir.string(), other, progress);
  EXPECT_EQ(Contents(dir), other_corpus);
  EXPECT_FALSE(fs::exists(dir / "music" / "mZZ9.wav")) << "listed as synth's, not in the corpus";
}

TEST(SyntheticCorpus, UnwritableFolderIsAnIoErrorAndWritesNothing) {
  const fs::path root = testing::ScratchDir();
  std::ofstream(root / "file") << "a file, not a folder";
  NullProgress progress;
  try {
    WriteSyntheticCorpus((root / "file" / "corpus").string(), Small(), progress);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIo);
    EXPECT_NE(std::string(e.what()).find((root / "file").string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(AllFiles(root), std::vector<std::string>{"file"});
  // Bad counts are usage errors, found before anything is written.
  SyntheticCorpusSettings bad = Small();
  bad.plan.songs = 0;
  try {
    WriteSyntheticCorpus((root / "never").string(), bad, progress);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
  }
  EXPECT_FALSE(fs::exists(root / "never"));
}

// Beat F-measure of `found` against `truth` (frames at 60 fps), both limited to the inside of a
// song of `seconds`, where librosa's edge rules (the first beat after a lead-in, the trimmed
// last beats) do not apply. The window is +-70 ms (mir_eval's default): 4 frames.
double BeatFMeasure(const std::vector<int>& found_all, const std::vector<double>& truth_seconds,
                    double seconds) {
  auto interior = [seconds](const std::vector<int>& frames) {
    std::vector<int> inside;
    for (int f : frames) {
      if (f > 60 && f < (seconds - 1.5) * 60) inside.push_back(f);
    }
    return inside;
  };
  std::vector<int> truth;
  for (double t : truth_seconds) truth.push_back(static_cast<int>(std::lround(t * 60)));
  truth = interior(truth);
  const std::vector<int> found = interior(found_all);
  auto matched = [](const std::vector<int>& a, const std::vector<int>& b) {
    int n = 0;
    for (int x : a) {
      n += std::any_of(b.begin(), b.end(), [x](int y) { return std::abs(x - y) <= 4; });
    }
    return n;
  };
  if (found.empty() || truth.empty()) return 0.0;
  const double precision = double(matched(found, truth)) / found.size();
  const double recall = double(matched(truth, found)) / truth.size();
  return precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0.0;
}

TEST(SyntheticCorpus, ChoreosBeatTrackerFindsTheTrueBeats) {
  // The real path: the WAV decoded and resampled to 30720 Hz and choreo's librosa beat tracker,
  // against beats.json; with the AIST++ tempo hint of the music id (`choreo index
  // --aist-tempo-hints`) and with librosa's default prior (120 BPM), which is what `choreo
  // generate` uses for a user's song. One song of each style, at tempos 80-170 BPM.
  constexpr double kSeconds = 10.0;
  const fs::path dir = testing::ScratchDir() + "/corpus";
  NullProgress progress;
  SyntheticCorpusSettings settings = Small(10, 1, kSeconds);
  settings.plan.songs = 30;
  settings.plan.dances_per_song = 1;
  const synth::CorpusPlan plan = synth::PlanCorpus(settings.plan);
  WriteSyntheticCorpus(dir.string(), settings, progress);
  for (const synth::SongPlan& song : plan.songs) {
    SCOPED_TRACE(song.music_id + " at " + std::to_string(song.spec.bpm) + " BPM");
    const auto beats =
        nlohmann::json::parse(std::ifstream(dir / "music" / (song.music_id + ".beats.json")));
    const auto truth = beats["beat_times"].get<std::vector<double>>();
    const std::string wav = (dir / "music" / (song.music_id + ".wav")).string();
    for (const bool hinted : {true, false}) {
      audio::AnalysisSettings analysis;
      if (hinted) analysis.start_bpm = song.spec.bpm;  // digit * 10 + 80 (digit * 5 + 110 mHO)
      const audio::MusicFeatures features = storage::AnalyzeAudioFile(wav, analysis);
      const double f = BeatFMeasure(features.beat_frames, truth, kSeconds);
      std::printf("PROBE %s bpm %.0f hinted %d F %.3f tempo %.1f\n", song.music_id.c_str(),
                  song.spec.bpm, hinted, f, features.tempo_bpm);
      EXPECT_GE(f, 0.9) << (hinted ? "hinted" : "unhinted") << ", tempo " << features.tempo_bpm;
      EXPECT_NEAR(features.tempo_bpm, song.spec.bpm, 0.03 * song.spec.bpm)
          << (hinted ? "hinted" : "unhinted");
    }
  }
}

}  // namespace
}  // namespace choreo::synth
