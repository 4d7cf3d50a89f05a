#include "core/audio/fft.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <complex>

namespace choreo::audio {
namespace {

TEST(AudioFft, ForwardMatchesTheDftAndInverseRoundTrips) {
  const int n = 48;  // not a power of two
  const RealFft fft(n);
  EXPECT_EQ(fft.bins(), 25);
  AlignedVector<float> x(n);
  for (int i = 0; i < n; ++i) x[i] = static_cast<float>(std::sin(0.7 * i) + 0.25 * (i % 5));
  AlignedVector<std::complex<float>> spectrum(fft.bins());
  fft.Forward(x.data(), spectrum.data());
  for (int k = 0; k < fft.bins(); ++k) {
    std::complex<double> sum = 0;
    for (int i = 0; i < n; ++i) sum += double(x[i]) * std::polar(1.0, -2 * M_PI * k * i / n);
    EXPECT_NEAR(spectrum[k].real(), sum.real(), 1e-4) << k;
    EXPECT_NEAR(spectrum[k].imag(), sum.imag(), 1e-4) << k;
  }
  AlignedVector<float> back(n);
  fft.Inverse(spectrum.data(), back.data());
  for (int i = 0; i < n; ++i) EXPECT_NEAR(back[i] / n, x[i], 1e-5) << i;
  EXPECT_THROW(RealFft(7), std::exception);
}

TEST(AudioFft, ForwardOnlyGivesTheSameSpectrumAndRefusesTheInverse) {
  // A size planned forward-only first, then with both directions: the forward plans agree.
  const int n = 4410;
  AlignedVector<float> x(n);
  for (int i = 0; i < n; ++i) x[i] = static_cast<float>(std::sin(0.003 * i * i) + 0.25 * (i % 7));
  const RealFft forward_only(n, FftDirections::kForward);
  AlignedVector<std::complex<float>> a(n / 2 + 1);
  forward_only.Forward(x.data(), a.data());
  const RealFft both(n);
  AlignedVector<std::complex<float>> b(n / 2 + 1);
  both.Forward(x.data(), b.data());
  for (int k = 0; k < n / 2 + 1; ++k) ASSERT_EQ(a[k], b[k]) << k;
  AlignedVector<float> back(n);
  both.Inverse(b.data(), back.data());
  for (int i = 0; i < n; ++i) EXPECT_NEAR(back[i] / n, x[i], 1e-5) << i;
  EXPECT_THROW(forward_only.Inverse(a.data(), back.data()), std::exception);
}

TEST(AudioFft, PlansAreSharedAndSafeFromManyThreads) {
  // Planning under the mutex and executing on new arrays from several threads gives the same
  // spectrum everywhere.
  AlignedVector<float> x(1024);
  for (int i = 0; i < 1024; ++i) x[i] = static_cast<float>(std::cos(0.01 * i * i));
  AlignedVector<std::complex<float>> expected(513);
  RealFft(1024).Forward(x.data(), expected.data());
  tbb::parallel_for(0, 64, [&](int task) {
    const RealFft fft(task % 2 ? 1024 : 512 + 2 * task);  // new sizes plan concurrently
    if (fft.size() != 1024) return;
    AlignedVector<std::complex<float>> out(513);
    fft.Forward(x.data(), out.data());
    for (int k = 0; k < 513; ++k) ASSERT_EQ(out[k], expected[k]);
  });
}

}  // namespace
}  // namespace choreo::audio
