// Writing audio files through libsndfile. Atomic like every writer in choreo: the samples go to
// a TemporaryFile beside `path` (file_util.h), renamed over `path` only when complete.
#pragma once

#include <cstddef>
#include <string>

namespace choreo::storage {

struct AudioWriteOptions {
  int bits = 16;  // 16 or 24-bit PCM
};

// Writes `frames` frames of `channels` interleaved float samples in [-1, 1] (clipped) as a WAV
// file at `sample_rate` Hz. Throws Error(kIo) naming the file when it cannot be written, and
// Error(kInvalidInput) for a bad rate, channel count or bit depth.
void WriteWav(const std::string& path, const float* samples, std::size_t frames, int channels,
              int sample_rate, const AudioWriteOptions& options = {});

}  // namespace choreo::storage
