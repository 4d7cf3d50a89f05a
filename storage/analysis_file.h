// The HDF5 file `choreo analyze` writes: the datasets, shapes, dtypes and (n_features, n_frames)
// layout of the librosa references in ../shared/refs/librosa/ (REFERENCE.md section 3):
//   melspec_db (128,T) f32, mfcc (20,T) f32, onset_env (T,) f32, onset_peaks (n,) i64,
//   chroma_cens (12,T) f32 [attr estimated_tuning], tempo (1,) f64, beats (n,) i64,
//   beats_default (n,) i64 [attr returned_tempo], audio_resampled (N,) f32.
// Written to a temporary name and renamed, so a failed write leaves nothing under `path`.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/audio/analysis.h"

namespace choreo::storage {

struct AnalysisSource {
  std::string file;          // as given on the command line
  double sample_rate = 0.0;  // of the file
  int channels = 0;
  std::size_t frames = 0;  // sample frames in the file
};

// Datasets are stored uncompressed (fast: gzip took more time than the analysis); `compress`
// deflates them (gzip 4 with shuffle), files about half the size.
void WriteAnalysisFile(const std::string& path, const audio::AnalysisResult& analysis,
                       const std::vector<float>& audio_resampled, const AnalysisSource& source,
                       const audio::AnalysisSettings& settings, bool compress = false);

}  // namespace choreo::storage
