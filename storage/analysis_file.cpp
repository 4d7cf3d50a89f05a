#include "storage/analysis_file.h"

#include <cstdint>
#include <filesystem>
#include <string>

#include "choreo/build_info.h"
#include "core/error.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"

namespace choreo::storage {
namespace {

std::string Json(double value) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

void Describe(H5File& file, const std::string& name, const std::string& call,
              const std::string& params, const std::string& layout) {
  file.SetAttribute(name, "call", call);
  file.SetAttribute(name, "params", params);
  file.SetAttribute(name, "layout", layout);
}

}  // namespace

void WriteAnalysisFile(const std::string& path, const audio::AnalysisResult& a,
                       const std::vector<float>& audio_resampled, const AnalysisSource& source,
                       const audio::AnalysisSettings& settings, bool compress) {
  Require(!a.melspec_db.empty(), ErrorKind::kInternal,
          "WriteAnalysisFile needs the mel spectrogram (Analyze with keep_melspec)");
  EnsureParentFolder(path);
  TemporaryFile temporary(path, TemporaryFile::Open::kNameOnly);
  const auto t = static_cast<std::uint64_t>(a.frame_count);
  const DatasetOptions gzip{compress ? 4 : 0, 0};
  const std::string sr = Json(a.sample_rate);
  const std::string hop = std::to_string(audio::kHopLength);
  const std::string start_bpm = Json(settings.start_bpm);
  {
    H5File file = H5File::Create(temporary.path(), path);
    file.Write("melspec_db", a.melspec_db, {audio::kMelBands, t}, gzip);
    Describe(file, "melspec_db", "power_to_db(melspectrogram(y, sr, hop_length=512))",
             "{\"sr\": " + sr + ", \"hop_length\": " + hop +
                 ", \"n_fft\": 2048, \"window\": \"hann\", \"center\": true, \"pad_mode\": "
                 "\"constant\", \"power\": 2.0, \"n_mels\": 128, \"fmin\": 0.0, \"fmax\": " +
                 Json(a.sample_rate / 2) +
                 ", \"htk\": false, \"norm\": \"slaney\", \"power_to_db\": {\"ref\": 1.0, "
                 "\"amin\": 1e-10, \"top_db\": 80.0}}",
             "(n_mels=128, n_frames)");
    file.Write("mfcc", a.mfcc, {static_cast<std::uint64_t>(audio::kMfccCount), t}, gzip);
    Describe(file, "mfcc", "mfcc(y, sr, hop_length=512, n_mfcc=20)",
             "{\"sr\": " + sr + ", \"hop_length\": " + hop +
                 ", \"n_mfcc\": 20, \"dct_type\": 2, \"norm\": \"ortho\", \"lifter\": 0}",
             "(n_mfcc=20, n_frames)");
    file.Write("onset_env", a.onset_env, {t}, gzip);
    Describe(file, "onset_env", "onset_strength(y, sr, hop_length=512)",
             "{\"sr\": " + sr + ", \"hop_length\": " + hop +
                 ", \"lag\": 1, \"max_size\": 1, \"detrend\": false, \"center\": true, "
                 "\"aggregate\": \"mean\"}",
             "(n_frames,)");
    file.Write("onset_peaks", a.onset_peaks, {a.onset_peaks.size()}, gzip);
    Describe(file, "onset_peaks", "onset_detect(onset_envelope=onset_env, sr, hop_length=512)",
             "{\"sr\": " + sr + ", \"hop_length\": " + hop +
                 ", \"backtrack\": false, \"normalize\": true, \"units\": \"frames\"}",
             "(n_onsets,) frame indices into onset_env");
    file.Write("chroma_cens", a.chroma_cens, {static_cast<std::uint64_t>(audio::kChromaCount), t},
               gzip);
    Describe(file, "chroma_cens", "chroma_cens(y, sr, hop_length=512, n_chroma=12)",
             "{\"sr\": " + sr + ", \"hop_length\": " + hop +
                 ", \"n_chroma\": 12, \"fmin\": \"C1 (32.7032 Hz)\", \"tuning\": null, "
                 "\"n_octaves\": 7, \"bins_per_octave\": 36, \"norm\": 2, \"win_len_smooth\": 41, "
                 "\"smoothing_window\": \"hann\", \"cqt_res_type\": \"soxr_hq\"}",
             "(n_chroma=12, n_frames), row 0 = C");
    file.SetAttribute("chroma_cens", "estimated_tuning", a.estimated_tuning);
    file.SetAttribute("chroma_cens", "cqt_algorithm",
                      settings.cqt == audio::CqtAlgorithm::kFullRate
                          ? "full-rate: librosa's filters at the full rate, one FFT per block "
                            "(choreo FullRateCqt)"
                          : "librosa: octave by octave with soxr_hq halving (choreo ConstantQ)");
    const std::vector<double> tempo{a.tempo_bpm};
    file.Write("tempo", tempo, {1}, gzip);
    Describe(file, "tempo", "tempo(onset_envelope=onset_env, sr, hop_length=512)",
             "{\"sr\": " + sr + ", \"hop_length\": " + hop + ", \"start_bpm\": " + start_bpm +
                 ", \"std_bpm\": 1.0, \"ac_size\": 8.0, \"max_tempo\": 320.0, \"aggregate\": "
                 "\"mean\", \"prior\": null}",
             "(1,) BPM");
    const std::string beat_params = ", \"tightness\": 100, \"trim\": true, \"units\": \"frames\"}";
    file.Write("beats", a.beats, {a.beats.size()}, gzip);
    Describe(file, "beats",
             "beat_track(onset_envelope=onset_env, sr, hop_length=512, start_bpm=tempo[0])",
             "{\"sr\": " + sr + ", \"hop_length\": " + hop +
                 ", \"start_bpm\": " + Json(a.tempo_bpm) + beat_params,
             "(n_beats,) frame indices");
    file.SetAttribute("beats", "returned_tempo", a.beats_tempo_bpm);
    file.Write("beats_default", a.beats_default, {a.beats_default.size()}, gzip);
    Describe(file, "beats_default", "beat_track(onset_envelope=onset_env, sr, hop_length=512)",
             "{\"sr\": " + sr + ", \"hop_length\": " + hop + ", \"start_bpm\": " + start_bpm +
                 beat_params,
             "(n_beats,) frame indices");
    file.SetAttribute("beats_default", "returned_tempo", a.beats_default_tempo_bpm);
    file.Write("audio_resampled", audio_resampled, {audio_resampled.size()}, gzip);
    file.SetAttribute("audio_resampled", "dtype", "float32");
    file.SetAttribute("audio_resampled", "sr", static_cast<std::int64_t>(a.sample_rate));
    file.SetAttribute("audio_resampled", "method",
                      source.sample_rate == a.sample_rate
                          ? std::string("libsndfile decode; mono = mean of channels; no resampling")
                          : std::string("libsndfile decode; mono = mean of channels; soxr HQ "
                                        "(float32) resampling"));
    file.SetAttribute("audio_resampled", "layout", "(n_samples,) mono");

    file.SetAttribute("/", "choreo_version", CHOREO_VERSION_STRING);
    file.SetAttribute("/", "layout",
                      "librosa layout: 2-D arrays are (n_features, n_frames); 1-D onset_env is "
                      "(n_frames,); frame k is centred at sample k*hop_length (center=True), "
                      "t = k*hop_length/sr");
    file.SetAttribute("/", "fps", settings.fps);
    file.SetAttribute("/", "sr", static_cast<std::int64_t>(a.sample_rate));
    file.SetAttribute("/", "hop_length", static_cast<std::int64_t>(audio::kHopLength));
    file.SetAttribute("/", "n_frames", static_cast<std::int64_t>(a.frame_count));
    file.SetAttribute("/", "duration_s", static_cast<double>(a.sample_count) / a.sample_rate);
    file.SetAttribute("/", "start_bpm", settings.start_bpm);
    file.SetAttribute("/", "source_file", std::filesystem::path(source.file).filename().string());
    file.SetAttribute("/", "source_sr", static_cast<std::int64_t>(source.sample_rate));
    file.SetAttribute("/", "source_channels", static_cast<std::int64_t>(source.channels));
    file.SetAttribute("/", "source_frames", static_cast<std::int64_t>(source.frames));
    file.SetAttribute(
        "/", "source_duration_s",
        source.sample_rate > 0 ? static_cast<double>(source.frames) / source.sample_rate : 0.0);
    file.Close();
  }
  temporary.Commit();
}

}  // namespace choreo::storage
