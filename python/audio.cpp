// choreo.analyze and choreo.music_features: core/audio's librosa-compatible analysis of a file
// (decoded as `choreo analyze` decodes it) or of a numpy array of samples.
#include <pybind11/stl.h>

#include <cmath>
#include <variant>

#include "core/audio/analysis.h"
#include "core/error.h"
#include "python/bindings.h"
#include "storage/audio_file.h"

namespace choreo::python {
namespace {

using Samples = py::array_t<float, py::array::c_style | py::array::forcecast>;

audio::AnalysisSettings Settings(double fps, const std::optional<double>& start_bpm,
                                 const std::optional<double>& bpm, const std::string& cqt) {
  audio::RequireAnalysisFps(fps, "fps");
  audio::AnalysisSettings settings;
  settings.fps = fps;
  if (start_bpm) {
    Require(*start_bpm > 0 && std::isfinite(*start_bpm), ErrorKind::kUsage,
            "start_bpm must be positive");
    settings.start_bpm = *start_bpm;
  }
  if (bpm) {
    Require(*bpm > 0 && std::isfinite(*bpm), ErrorKind::kUsage, "bpm must be positive");
    settings.fixed_bpm = *bpm;
  }
  settings.cqt = audio::ParseCqtAlgorithm(cqt);
  return settings;
}

// The input as a path, or as mono float32 samples with their rate.
struct AudioInput {
  std::optional<std::string> path;
  Samples samples;
  double sr = 0.0;
};

AudioInput Input(const py::object& audio, const std::optional<double>& sr) {
  AudioInput input;
  if (py::isinstance<py::str>(audio) || py::hasattr(audio, "__fspath__")) {
    input.path = PathString(audio);
    Require(!sr, ErrorKind::kUsage,
            *input.path + ": sr applies to an array of samples; a file states its own rate");
    return input;
  }
  Require(sr.has_value(), ErrorKind::kUsage, "sr: give the sample rate of the array (Hz)");
  input.samples = Samples::ensure(audio);
  Require(static_cast<bool>(input.samples), ErrorKind::kUsage,
          "audio must be a path or an array of samples");
  Require(input.samples.ndim() == 1, ErrorKind::kUsage,
          "audio must be a 1-D (mono) array, got " + std::to_string(input.samples.ndim()) +
              " dimensions");
  input.sr = *sr;
  return input;
}

// The analysis (the mel spectrogram kept) and the samples it ran on, at the analysis rate.
storage::AudioFileAnalysis Run(const AudioInput& input, const audio::AnalysisSettings& settings) {
  if (input.path) return storage::AnalyzeAudioFileFully(*input.path, settings, true);
  storage::AudioFileAnalysis out;
  const auto n = static_cast<std::size_t>(input.samples.size());
  out.decoded.samples = storage::ResampleAudio(input.samples.data(), n, input.sr,
                                               audio::AnalysisSampleRate(settings.fps), "array");
  out.decoded.sample_rate = audio::AnalysisSampleRate(settings.fps);
  const std::vector<float>& y = out.decoded.samples;
  try {
    out.analysis = audio::Analyze(y.data(), y.size(), settings, true);
  } catch (const Error& e) {
    throw Error(e.kind(), std::string("array: ") + e.what());
  }
  return out;
}

py::dict AnalysisDict(storage::AudioFileAnalysis&& run, const audio::AnalysisSettings& settings) {
  audio::AnalysisResult& a = run.analysis;
  const py::ssize_t t = a.frame_count;
  py::dict out;
  out["melspec_db"] = ToArray(std::move(a.melspec_db), {audio::kMelBands, t});
  out["mfcc"] = ToArray(std::move(a.mfcc), {audio::kMfccCount, t});
  out["onset_env"] = ToArray(std::move(a.onset_env));
  out["onset_peaks"] = ToArray(std::move(a.onset_peaks));
  out["chroma_cens"] = ToArray(std::move(a.chroma_cens), {audio::kChromaCount, t});
  out["tempo"] = ToArray(std::vector<double>{a.tempo_bpm});
  out["beats"] = ToArray(std::move(a.beats));
  out["beats_default"] = ToArray(std::move(a.beats_default));
  out["audio_resampled"] = ToArray(std::move(run.decoded.samples));
  out["estimated_tuning"] = a.estimated_tuning;
  out["beats_tempo"] = a.beats_tempo_bpm;
  out["beats_default_tempo"] = a.beats_default_tempo_bpm;
  out["sr"] = a.sample_rate;
  out["fps"] = settings.fps;
  out["start_bpm"] = settings.start_bpm;
  out["duration_s"] = static_cast<double>(a.sample_count) / a.sample_rate;
  return out;
}

py::dict Analyze(const py::object& audio, const std::optional<double>& sr, double fps,
                 const std::optional<double>& start_bpm, const std::optional<double>& bpm,
                 const std::string& cqt) {
  const audio::AnalysisSettings settings = Settings(fps, start_bpm, bpm, cqt);
  const AudioInput input = Input(audio, sr);
  storage::AudioFileAnalysis run;
  {
    py::gil_scoped_release release;
    run = Run(input, settings);
  }
  return AnalysisDict(std::move(run), settings);
}

py::tuple MusicFeatures(const py::object& audio, const std::optional<double>& sr, double fps,
                        const std::optional<double>& start_bpm, const std::optional<double>& bpm,
                        const std::string& cqt) {
  const audio::AnalysisSettings settings = Settings(fps, start_bpm, bpm, cqt);
  const AudioInput input = Input(audio, sr);
  audio::MusicFeatures features;
  {
    py::gil_scoped_release release;
    features = audio::ToMusicFeatures(Run(input, settings).analysis, fps);
  }
  const py::ssize_t frames = features.frame_count;
  py::array_t<float> matrix =
      ToArray(std::move(features.frames), {frames, audio::kMusicFeatureDim});
  return py::make_tuple(matrix, CopyToArray<std::int64_t>(features.beat_frames));
}

constexpr const char* kAnalyzeDoc =
    R"(Music features and beats of a song, as librosa 0.10.2 computes them.

audio: a path (any format libsndfile reads; decoded, mixed to mono and resampled with soxr as
    `choreo analyze` does) or a 1-D array of mono samples at `sr` Hz (resampled the same way).
sr: the array's sample rate; only for arrays.
fps: 60 (analysis at 30720 Hz) or 30 (15360 Hz); the hop is 512 samples.
start_bpm: centre of the tempo prior for beat tracking (default 120).
bpm: a known tempo: track beats at it instead of estimating it (librosa beat_track's bpm).
cqt: "full-rate" (fast) or "librosa" (its octave-by-octave CQT) for chroma CENS.

Returns a dict with the datasets of `choreo analyze -o OUT.h5`, same names, shapes, dtypes
(librosa's (n_features, n_frames) layout): melspec_db (128, T) float32, mfcc (20, T) float32,
onset_env (T,) float32, onset_peaks int64, chroma_cens (12, T) float32, tempo (1,) float64,
beats int64, beats_default int64, audio_resampled float32; and the scalars estimated_tuning,
beats_tempo, beats_default_tempo (the tempi beat_track returned), sr, fps, start_bpm,
duration_s. The GIL is released while it runs.)";

constexpr const char* kMusicFeaturesDoc = R"(The paper's per-frame music features and the beats.

Arguments as analyze. Returns (features, beats): features is a (T, 34) float32 array, per frame
onset strength (1), MFCC (20), chroma CENS (12), onset-peak one-hot (1); beats are the frame
indices of beat_track at start_bpm (analyze's beats_default), int64.)";

}  // namespace

void BindAudio(py::module_& m) {
  m.def("analyze", &Analyze, kAnalyzeDoc, py::arg("audio"), py::arg("sr") = py::none(),
        py::arg("fps") = 60.0, py::arg("start_bpm") = py::none(), py::arg("bpm") = py::none(),
        py::arg("cqt") = "full-rate");
  m.def("music_features", &MusicFeatures, kMusicFeaturesDoc, py::arg("audio"),
        py::arg("sr") = py::none(), py::arg("fps") = 60.0, py::arg("start_bpm") = py::none(),
        py::arg("bpm") = py::none(), py::arg("cqt") = "full-rate");
}

}  // namespace choreo::python
