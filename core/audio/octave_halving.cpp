#include "core/audio/octave_halving.h"

#include <soxr.h>

#include <cmath>
#include <memory>
#include <string>

#include "core/error.h"

namespace choreo::audio {

std::vector<float> HalveSampleRate(const float* samples, std::size_t count) {
  const std::size_t out_count = (count + 1) / 2;
  std::vector<float> out(out_count, 0.0f);
  if (count == 0) return out;
  const soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
  const soxr_quality_spec_t quality = soxr_quality_spec(SOXR_HQ, 0);
  soxr_error_t error = nullptr;
  const soxr_runtime_spec_t runtime = soxr_runtime_spec(1);
  std::unique_ptr<soxr, decltype(&soxr_delete)> resampler(
      soxr_create(2.0, 1.0, 1, &error, &io, &quality, &runtime), &soxr_delete);
  Require(error == nullptr && resampler != nullptr, ErrorKind::kInternal,
          std::string("soxr_create failed: ") + (error ? error : "unknown"));
  // python-soxr feeds 96000-sample chunks, then flushes; the output does not depend on chunking.
  constexpr std::size_t kChunk = 96000;
  std::size_t produced = 0;
  std::size_t consumed = 0;
  while (consumed < count && produced < out_count) {
    const std::size_t in_len = std::min(kChunk, count - consumed);
    std::size_t used = 0;
    std::size_t done = 0;
    error = soxr_process(resampler.get(), samples + consumed, in_len, &used, out.data() + produced,
                         out_count - produced, &done);
    if (error != nullptr) throw Error(ErrorKind::kInternal, std::string("soxr_process: ") + error);
    consumed += used;
    produced += done;
  }
  while (produced < out_count) {
    std::size_t done = 0;
    error = soxr_process(resampler.get(), nullptr, 0, nullptr, out.data() + produced,
                         out_count - produced, &done);
    if (error != nullptr) throw Error(ErrorKind::kInternal, std::string("soxr_process: ") + error);
    if (done == 0) break;
    produced += done;
  }
  // librosa: y /= sqrt(0.5), a float32 division.
  const float inv_scale = static_cast<float>(std::sqrt(0.5));
  for (float& v : out) v /= inv_scale;
  return out;
}

}  // namespace choreo::audio
