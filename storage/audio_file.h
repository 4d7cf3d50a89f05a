// Audio decoding for analysis: any format libsndfile reads (MPEG audio through libmpg123 itself,
// quietly, to the same samples), mixed to mono by the channel mean,
// resampled with soxr (high quality) to the analysis rate (not resampled when already there).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/audio/analysis.h"

namespace choreo::storage {

struct DecodedAudio {
  double sample_rate = 0.0;  // of `samples`
  double source_sample_rate = 0.0;
  int source_channels = 0;
  std::size_t source_frames = 0;  // sample frames decoded from the file
  std::vector<float> samples;     // mono
};

// Decodes `path` and resamples to `target_rate` Hz (<= 0: keep the file's rate). Errors name the
// file: kNotFound (missing), kFormat (not audio libsndfile can decode, corrupt, unsupported
// rate, or a decode that ends before half of the length its header declares; after half, a
// warning), kInvalidInput (no samples, NaN/Inf samples). Streams in chunks: memory is the output
// plus ~1 MB. Rates from 1 kHz to 768 kHz are accepted.
DecodedAudio LoadAudio(const std::string& path, double target_rate);

// Mono `samples` at `source_rate` resampled to `target_rate` the way LoadAudio resamples a file
// (soxr high quality, ceil(count * target / source) samples); a copy when the rates are equal.
// `what` names the input in errors: kInvalidInput for a rate outside 1 kHz..768 kHz.
std::vector<float> ResampleAudio(const float* samples, std::size_t count, double source_rate,
                                 double target_rate, const std::string& what);

// The samples (frames x channels) `path`'s header declares (libsndfile, no decoding); 0 when the
// file cannot be opened or declares no length. What decoding a song costs, which grows with it.
std::uint64_t AudioSamples(const std::string& path);

// The file extensions (lower case, no dot) choreo takes for songs when it lists a folder or looks
// for `<name>.<ext>`, in the order it tries them: the formats of libsndfile music comes in.
const std::vector<std::string>& AudioFileExtensions();

// Whether `path` ends in one of AudioFileExtensions (any case).
bool HasAudioFileExtension(const std::string& path);

// `folder/<stem>.<ext>` for the first of AudioFileExtensions that exists as a file; "" if none.
std::string FindAudioFile(const std::string& folder, const std::string& stem);

// A file's decoded samples at the analysis rate and their whole analysis (`choreo analyze`).
struct AudioFileAnalysis {
  DecodedAudio decoded;
  audio::AnalysisResult analysis;
};

// LoadAudio at the analysis rate, then audio::Analyze (keeping the mel spectrogram if asked);
// errors of the analysis name the file.
AudioFileAnalysis AnalyzeAudioFileFully(const std::string& path,
                                        const audio::AnalysisSettings& settings, bool keep_melspec);

// LoadAudio at the analysis rate, then audio::AnalyzeSamples.
audio::MusicFeatures AnalyzeAudioFile(const std::string& path,
                                      const audio::AnalysisSettings& settings = {});

}  // namespace choreo::storage
