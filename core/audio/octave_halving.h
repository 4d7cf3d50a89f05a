// Halving the sample rate for the CQT's octave loop, as librosa.resample(orig_sr=2, target_sr=1,
// res_type="soxr_hq", scale=True, fix=True) (REFERENCE.md section 2.11): libsoxr HQ, float32 I/O,
// output length ceil(n / 2), scaled by sqrt(2).
#pragma once

#include <cstddef>
#include <vector>

namespace choreo::audio {

std::vector<float> HalveSampleRate(const float* samples, std::size_t count);

}  // namespace choreo::audio
