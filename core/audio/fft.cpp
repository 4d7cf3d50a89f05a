#include "core/audio/fft.h"

#include <fftw3.h>

#include <map>
#include <mutex>
#include <utility>

#include "core/error.h"

namespace choreo::audio {
namespace {

struct PlanPair {
  fftwf_plan forward = nullptr;
  fftwf_plan inverse = nullptr;
};

std::mutex& PlannerMutex() {
  static std::mutex mutex;
  return mutex;
}

// Plans for each size, made on first use and kept until the process exits.
struct PlanCache {
  std::map<int, PlanPair> plans;
  std::map<int, fftwf_plan> complex_inverse;
  ~PlanCache() {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    for (auto& entry : plans) {
      fftwf_destroy_plan(entry.second.forward);
      fftwf_destroy_plan(entry.second.inverse);
    }
    for (auto& entry : complex_inverse) fftwf_destroy_plan(entry.second);
    fftwf_cleanup();
  }
};

PlanCache& Cache() {
  PlannerMutex();  // constructed first, so destroyed after the cache
  static PlanCache cache;
  return cache;
}

const PlanPair& PlansFor(int n) {
  auto& plans = Cache().plans;
  std::lock_guard<std::mutex> lock(PlannerMutex());
  auto it = plans.find(n);
  if (it != plans.end()) return it->second;
  AlignedVector<float> real(static_cast<std::size_t>(n));
  AlignedVector<std::complex<float>> spectrum(static_cast<std::size_t>(n / 2 + 1));
  auto* complex_data = reinterpret_cast<fftwf_complex*>(spectrum.data());
  PlanPair pair;
  pair.forward = fftwf_plan_dft_r2c_1d(n, real.data(), complex_data, FFTW_ESTIMATE);
  pair.inverse = fftwf_plan_dft_c2r_1d(n, complex_data, real.data(), FFTW_ESTIMATE);
  Require(pair.forward != nullptr && pair.inverse != nullptr, ErrorKind::kInternal,
          "FFTW could not plan a real FFT of size " + std::to_string(n));
  return plans.emplace(n, pair).first->second;
}

fftwf_plan ComplexInversePlanFor(int n) {
  auto& plans = Cache().complex_inverse;
  std::lock_guard<std::mutex> lock(PlannerMutex());
  auto it = plans.find(n);
  if (it != plans.end()) return it->second;
  AlignedVector<std::complex<float>> in(static_cast<std::size_t>(n));
  AlignedVector<std::complex<float>> out(static_cast<std::size_t>(n));
  fftwf_plan plan =
      fftwf_plan_dft_1d(n, reinterpret_cast<fftwf_complex*>(in.data()),
                        reinterpret_cast<fftwf_complex*>(out.data()), FFTW_BACKWARD, FFTW_ESTIMATE);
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

RealFft::RealFft(int n) : n_(n) {
  Require(n >= 2 && n % 2 == 0, ErrorKind::kInternal,
          "real FFT size must be even and >= 2, got " + std::to_string(n));
  const PlanPair& pair = PlansFor(n);
  forward_ = pair.forward;
  inverse_ = pair.inverse;
}

void RealFft::Forward(const float* in, std::complex<float>* out) const {
  fftwf_execute_dft_r2c(static_cast<fftwf_plan>(forward_), const_cast<float*>(in),
                        reinterpret_cast<fftwf_complex*>(out));
}

void RealFft::Inverse(std::complex<float>* in, float* out) const {
  fftwf_execute_dft_c2r(static_cast<fftwf_plan>(inverse_), reinterpret_cast<fftwf_complex*>(in),
                        out);
}

}  // namespace choreo::audio
