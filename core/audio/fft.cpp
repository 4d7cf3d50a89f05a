#include "core/audio/fft.h"

#include <fftw3.h>

#include <map>
#include <mutex>
#include <utility>

#include "core/error.h"

namespace choreo::audio {
namespace {

std::mutex& PlannerMutex() {
  static std::mutex mutex;
  return mutex;
}

// Plans for each size and direction, made on first use and kept until the process exits.
struct PlanCache {
  std::map<int, fftwf_plan> forward;
  std::map<int, fftwf_plan> inverse;
  std::map<int, fftwf_plan> complex_inverse;
  ~PlanCache() {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    for (auto* plans : {&forward, &inverse, &complex_inverse}) {
      for (auto& entry : *plans) fftwf_destroy_plan(entry.second);
    }
    fftwf_cleanup();
  }
};

PlanCache& Cache() {
  PlannerMutex();  // constructed first, so destroyed after the cache
  static PlanCache cache;
  return cache;
}

// FFTW_ESTIMATE never touches the arrays it plans on, so they are left uninitialised: zeroing
// the full-rate CQT's 1.4 MB planning buffers cost a process page faults and a memset.
struct PlanningBuffers {
  float* real;
  fftwf_complex* spectrum;
  explicit PlanningBuffers(int n)
      : real(fftwf_alloc_real(static_cast<std::size_t>(n))),
        spectrum(fftwf_alloc_complex(static_cast<std::size_t>(n / 2 + 1))) {}
  ~PlanningBuffers() {
    fftwf_free(real);
    fftwf_free(spectrum);
  }
  PlanningBuffers(const PlanningBuffers&) = delete;
  PlanningBuffers& operator=(const PlanningBuffers&) = delete;
};

// The real FFT of size n in one direction; each direction is planned only when asked for (the
// planner's twiddle tables for a block-sized FFT are a large share of a short process).
fftwf_plan RealPlanFor(int n, bool forward) {
  auto& plans = forward ? Cache().forward : Cache().inverse;
  std::lock_guard<std::mutex> lock(PlannerMutex());
  auto it = plans.find(n);
  if (it != plans.end()) return it->second;
  PlanningBuffers buffers(n);
  fftwf_plan plan = forward
                        ? fftwf_plan_dft_r2c_1d(n, buffers.real, buffers.spectrum, FFTW_ESTIMATE)
                        : fftwf_plan_dft_c2r_1d(n, buffers.spectrum, buffers.real, FFTW_ESTIMATE);
  Require(plan != nullptr, ErrorKind::kInternal,
          "FFTW could not plan a real FFT of size " + std::to_string(n));
  return plans.emplace(n, plan).first->second;
}

fftwf_plan ComplexInversePlanFor(int n) {
  auto& plans = Cache().complex_inverse;
  std::lock_guard<std::mutex> lock(PlannerMutex());
  auto it = plans.find(n);
  if (it != plans.end()) return it->second;
  fftwf_complex* in = fftwf_alloc_complex(static_cast<std::size_t>(n));
  fftwf_complex* out = fftwf_alloc_complex(static_cast<std::size_t>(n));
  fftwf_plan plan = fftwf_plan_dft_1d(n, in, out, FFTW_BACKWARD, FFTW_ESTIMATE);
  fftwf_free(in);
  fftwf_free(out);
  Require(plan != nullptr, ErrorKind::kInternal,
          "FFTW could not plan a complex FFT of size " + std::to_string(n));
  return plans.emplace(n, plan).first->second;
}

}  // namespace

ComplexFft::ComplexFft(int n) : n_(n) {
  Require(n >= 1, ErrorKind::kInternal, "complex FFT size must be >= 1, got " + std::to_string(n));
  inverse_ = ComplexInversePlanFor(n);
}

void ComplexFft::Inverse(const std::complex<float>* in, std::complex<float>* out) const {
  fftwf_execute_dft(static_cast<fftwf_plan>(inverse_),
                    reinterpret_cast<fftwf_complex*>(const_cast<std::complex<float>*>(in)),
                    reinterpret_cast<fftwf_complex*>(out));
}

RealFft::RealFft(int n, FftDirections directions) : n_(n) {
  Require(n >= 2 && n % 2 == 0, ErrorKind::kInternal,
          "real FFT size must be even and >= 2, got " + std::to_string(n));
  forward_ = RealPlanFor(n, true);
  inverse_ = directions == FftDirections::kBoth ? RealPlanFor(n, false) : nullptr;
}

void RealFft::Forward(const float* in, std::complex<float>* out) const {
  fftwf_execute_dft_r2c(static_cast<fftwf_plan>(forward_), const_cast<float*>(in),
                        reinterpret_cast<fftwf_complex*>(out));
}

void RealFft::Inverse(std::complex<float>* in, float* out) const {
  Require(inverse_ != nullptr, ErrorKind::kInternal,
          "real FFT of size " + std::to_string(n_) + " was made forward-only");
  fftwf_execute_dft_c2r(static_cast<fftwf_plan>(inverse_), reinterpret_cast<fftwf_complex*>(in),
                        out);
}

}  // namespace choreo::audio
