// bench_audio: music analysis speed. For each 30 s clip of ../shared/data/music at
// 60 fps on one thread: the time of every stage and of the whole analysis (decode to beats),
// medians of several runs; then the throughput of analysing the folder on all cores.
//   bench_audio [--runs N] [--music DIR]      the table
//   bench_audio --hour [--keep]              peak memory of an hour-long file (1 h, 44.1 kHz)
// Target: the analysis of a 30 s clip in <= 10 ms on one thread; librosa 0.10.2 takes
// 0.36-0.44 s warm on one thread with OpenBLAS (refs/librosa/timing_openblas.json).
// Baseline in the same run: the CQT stage with librosa's octave-by-octave algorithm
// (`cqt-lib`, what --cqt librosa runs) next to the default full-rate one (`cqt`).
#include <sndfile.h>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/quality/shared_folder.h"
#include "core/audio/analysis.h"
#include "core/parallel.h"
#include "core/util/median.h"
#include "core/util/timing.h"
#include "storage/audio_file.h"

namespace {

namespace fs = std::filesystem;
using choreo::audio::AnalysisSettings;
using choreo::audio::AnalysisTimings;
using choreo::audio::CqtAlgorithm;
using choreo::util::Clock;
using choreo::util::Median;
using choreo::util::Since;

// CPU time of the calling thread: the machine may be shared, and a single-threaded stage's CPU
// time is what it would take on an idle core.
double ThreadCpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Clip {
  std::string path;
  double seconds = 0;
};

std::vector<Clip> Clips(const std::string& folder, double min_seconds) {
  std::vector<Clip> clips;
  if (!fs::is_directory(folder)) return clips;
  for (const auto& entry : fs::directory_iterator(folder)) {
    SF_INFO info{};
    SNDFILE* f = sf_open(entry.path().c_str(), SFM_READ, &info);
    if (f == nullptr) continue;
    sf_close(f);
    const double seconds = static_cast<double>(info.frames) / info.samplerate;
    if (seconds >= min_seconds) clips.push_back({entry.path().string(), seconds});
  }
  std::sort(clips.begin(), clips.end(),
            [](const Clip& a, const Clip& b) { return a.path < b.path; });
  return clips;
}

// librosa's warm time for the same clip, one thread, numpy on OpenBLAS as pip installs it:
// refs/librosa/timing_openblas.json (the timing_run* attributes of the .h5 references were taken
// on Debian's reference BLAS, about 3x slower, and would overstate the speed-up). 0 if absent.
double LibrosaSeconds(const std::string& clip_path) {
  static const nlohmann::json timings = [] {
    const fs::path file =
        fs::path(choreo::bench::SharedFolder()) / "refs" / "librosa" / "timing_openblas.json";
    std::ifstream in(file);
    if (!in) return nlohmann::json::object();
    return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  }();
  const std::string key = fs::path(clip_path).stem().string() + ".fps60.h5";
  if (!timings.is_object() || !timings.contains("warm_s")) return 0;
  const nlohmann::json& warm = timings["warm_s"];
  return warm.contains(key) && warm[key].is_number() ? warm[key].get<double>() : 0;
}

// One clip's row of the table (medians of `runs`, one thread); false if a stage failed.
struct ClipFigures {
  double total = 0.0, analysis = 0.0, cqt_speedup = 0.0;  // seconds, seconds, ratio
};
bool ClipRow(const Clip& clip, const AnalysisSettings& settings, double rate, int runs,
             ClipFigures* figures) {
  std::vector<double> decode, resample, total, analysis, wall, librosa_cqt;
  std::vector<AnalysisTimings> stages;
  for (int r = 0; r < runs; ++r) {
    const auto w0 = Clock::now();
    double c0 = ThreadCpu();
    const auto native = choreo::storage::LoadAudio(clip.path, 0.0);  // no resampling
    decode.push_back(ThreadCpu() - c0);
    c0 = ThreadCpu();
    const auto decoded = choreo::storage::LoadAudio(clip.path, rate);
    const double load = ThreadCpu() - c0;
    resample.push_back(std::max(0.0, load - decode.back()));
    AnalysisTimings timings;
    c0 = ThreadCpu();
    const auto result = choreo::audio::Analyze(decoded.samples.data(), decoded.samples.size(),
                                               settings, false, &timings);
    const double analyse = ThreadCpu() - c0;
    analysis.push_back(analyse);
    total.push_back(load + analyse);
    wall.push_back(Since(w0));
    stages.push_back(timings);
    if (result.frame_count <= 0 || native.samples.empty()) return false;
    // The baseline: the same CQT stage (filters, transform, fold to chroma) as librosa does it.
    c0 = ThreadCpu();
    const std::vector<float> chroma =
        choreo::audio::CqtChroma(decoded.samples.data(), decoded.samples.size(), rate,
                                 result.estimated_tuning, CqtAlgorithm::kLibrosaOctaves);
    librosa_cqt.push_back(ThreadCpu() - c0);
    if (chroma.empty()) return false;
  }
  auto med = [&](double AnalysisTimings::*field) {
    std::vector<double> v;
    for (const auto& s : stages) v.push_back(s.*field);
    return 1e3 * Median(v);
  };
  const double librosa = LibrosaSeconds(clip.path);
  figures->total = Median(total);
  figures->analysis = Median(analysis);
  figures->cqt_speedup = 1e3 * Median(librosa_cqt) / med(&AnalysisTimings::cqt);
  std::printf(
      "%-26s %6.1f %6.1f %6.2f %6.2f %6.2f %6.2f %6.2f %6.2f %6.2f %7.2f %6.2f %6.1f %7.1f "
      "%7.1f %8.0f %6.0fx\n",
      fs::path(clip.path).filename().string().substr(0, 26).c_str(), 1e3 * Median(decode),
      1e3 * Median(resample), med(&AnalysisTimings::spectrogram), med(&AnalysisTimings::mfcc),
      med(&AnalysisTimings::onset), med(&AnalysisTimings::tempo), med(&AnalysisTimings::beats),
      med(&AnalysisTimings::tuning), med(&AnalysisTimings::cqt), 1e3 * Median(librosa_cqt),
      med(&AnalysisTimings::cens), 1e3 * figures->analysis, 1e3 * figures->total,
      1e3 * Median(wall), 1e3 * librosa, librosa > 0 ? librosa / figures->analysis : 0.0);
  return true;
}

// Folder throughput on all cores: every clip analysed `copies` times, one task per file.
void FolderThroughput(const std::vector<Clip>& clips, const AnalysisSettings& settings, int runs) {
  const int threads = choreo::HardwareThreads();
  const int copies = std::max(4, 4 * threads);
  std::vector<std::string> jobs;
  double audio_seconds = 0;
  for (int c = 0; c < copies; ++c) {
    for (const Clip& clip : clips) {
      jobs.push_back(clip.path);
      audio_seconds += clip.seconds;
    }
  }
  auto run_folder = [&](int workers) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, workers);
    const auto t0 = Clock::now();
    tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
      const auto features = choreo::storage::AnalyzeAudioFile(jobs[i], settings);
      if (features.frame_count <= 0) std::abort();
    });
    return Since(t0);
  };
  std::vector<double> one_thread, all_threads;
  for (int r = 0; r < std::max(3, runs / 2); ++r) {
    one_thread.push_back(run_folder(1));
    all_threads.push_back(run_folder(threads));
  }
  const double t1 = Median(one_thread);
  const double tn = Median(all_threads);
  std::printf("\nfolder throughput (%zu files, decode to beats, AnalyzeAudioFile):\n", jobs.size());
  std::printf("  1 thread : %7.1f files/s, %7.0fx real time\n", jobs.size() / t1,
              audio_seconds / t1);
  std::printf("  %d threads: %7.1f files/s, %7.0fx real time, speed-up %.2f\n", threads,
              jobs.size() / tn, audio_seconds / tn, t1 / tn);
}

int RunTable(const std::string& folder, int runs) {
  const std::vector<Clip> clips = Clips(folder, 20.0);
  if (clips.empty()) {
    std::fprintf(stderr, "bench_audio: no clips of >= 20 s in %s\n", folder.c_str());
    return 1;
  }
  const AnalysisSettings settings;  // 60 fps
  const double rate = choreo::audio::AnalysisSampleRate(settings.fps);
  std::printf(
      "music analysis, 60 fps, one thread, median of %d runs, ms of thread CPU time\n"
      "(total = decode + resample + analysis; wall = its wall time on this machine now;\n"
      " librosa = its warm wall time for the whole feature set, one thread, OpenBLAS\n"
      "   (refs/librosa/timing_openblas.json);\n"
      " ratio = librosa / analysis; cqt = the default full-rate CQT stage, cqt-lib = the same\n"
      " stage with librosa's octave-by-octave algorithm (--cqt librosa), the baseline)\n\n",
      runs);
  std::printf("%-26s %6s %6s %6s %6s %6s %6s %6s %6s %6s %7s %6s %6s %7s %7s %8s %6s\n", "clip",
              "decode", "resamp", "spect", "mfcc", "onset", "tempo", "beats", "tuning", "cqt",
              "cqt-lib", "cens", "analy", "total", "wall", "librosa", "ratio");
  std::vector<double> totals, analyses, cqt_speedups;
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    for (const Clip& clip : clips) {
      ClipFigures f;
      if (!ClipRow(clip, settings, rate, runs, &f)) return 1;
      totals.push_back(f.total), analyses.push_back(f.analysis);
      cqt_speedups.push_back(f.cqt_speedup);
    }
  }
  std::printf(
      "\nmedian over clips: analysis %.1f ms, decode-to-beats %.1f ms per clip "
      "(target <= 10 ms analysis); full-rate CQT %.2fx faster than librosa's octave CQT\n",
      1e3 * Median(analyses), 1e3 * Median(totals), Median(cqt_speedups));
  FolderThroughput(clips, settings, runs);
  return 0;
}

long PeakRssKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

int RunHour(bool keep) {
  const std::string path = (fs::temp_directory_path() / "choreo_bench_hour.wav").string();
  const int sr = 44100;
  const long long frames = 3600LL * sr;
  if (!fs::exists(path)) {
    SF_INFO info{};
    info.samplerate = sr;
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
    if (f == nullptr) return 1;
    std::vector<short> chunk(sr);
    for (long long s = 0; s < frames; s += sr) {
      for (int i = 0; i < sr; ++i) {
        const double t = static_cast<double>(s + i) / sr;
        const double beat = std::fmod(t, 0.5);
        const double click = beat < 0.01 ? std::sin(2 * M_PI * 1000 * t) : 0.0;
        chunk[i] = static_cast<short>(8000 * (click + 0.2 * std::sin(2 * M_PI * 220 * t)));
      }
      sf_write_short(f, chunk.data(), sr);
    }
    sf_close(f);
  }
  const long before = PeakRssKb();
  const auto t0 = Clock::now();
  const auto features = choreo::storage::AnalyzeAudioFile(path, AnalysisSettings{});
  const double seconds = Since(t0);
  const long after = PeakRssKb();
  const double decoded_mb = 3600.0 * 30720 * 4 / 1e6;
  std::printf("hour-long file: %d frames, %zu beats, %.1f s to analyse\n", features.frame_count,
              features.beat_frames.size(), seconds);
  std::printf(
      "peak RSS %.0f MB (before: %.0f MB); decoded samples at 30720 Hz: %.0f MB; "
      "ratio %.2f (target about 2)\n",
      after / 1e3, before / 1e3, decoded_mb, (after - before) / 1e3 / decoded_mb);
  if (!keep) fs::remove(path);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 7;
  std::string folder = choreo::bench::SharedFolder() + "/data/music";
  bool hour = false;
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--music") && i + 1 < argc)
      folder = argv[++i];
    else if (!std::strcmp(argv[i], "--hour"))
      hour = true;
    else if (!std::strcmp(argv[i], "--keep"))
      keep = true;
    else {
      std::fprintf(stderr, "usage: bench_audio [--runs N] [--music DIR] | --hour [--keep]\n");
      return 2;
    }
  }
  return hour ? RunHour(keep) : RunTable(folder, runs);
}
