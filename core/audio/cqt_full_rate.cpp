#include "core/audio/cqt_full_rate.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/audio/fft.h"
#include "core/audio/halfband_decimator.h"
#include "core/error.h"

namespace choreo::audio {
namespace {

// The smallest n' >= n of the form 2^a 3^b 5^c: sizes FFTW transforms fast.
int NextFftFriendly(int n) {
  for (int size = std::max(n, 1);; ++size) {
    int rest = size;
    for (int p : {2, 3, 5}) {
      while (rest % p == 0) rest /= p;
    }
    if (rest == 1) return size;
  }
}

// The band of FFT bins (of an M-point transform) a filter's spectrum is kept on.
struct Band {
  long long first = 0;
  long long count = 0;
};

// acc[r] += z[r] * g[r] over `count` complex values: z and acc interleaved, g split in re, im.
CHOREO_SIMD_CLONES
void FoldKernel(const float* z, const float* g_re, const float* g_im, int count, float* acc) {
  for (int r = 0; r < count; ++r) {
    const float zr = z[2 * r];
    const float zi = z[2 * r + 1];
    const float gr = g_re[r];
    const float gi = g_im[r];
    acc[2 * r] += zr * gr - zi * gi;
    acc[2 * r + 1] += zr * gi + zi * gr;
  }
}

// |x| * scale for `count` interleaved complex values.
CHOREO_SIMD_CLONES
void ScaledAbsKernel(const float* x, int count, float scale, float* dst) {
  for (int u = 0; u < count; ++u) {
    const float re = x[2 * u];
    const float im = x[2 * u + 1];
    dst[u] = std::sqrt(re * re + im * im) * scale;
  }
}

constexpr int kLanes = 8;

// The spectrum of one filter at bin j of an M-point DFT. For a periodic Hann of P samples
// starting at `first_sample`, times exp(i omega n):
//   G = exp(i D a) * A(a),  a = (omega - 2 pi j / M) / 2,  D = 2 first_sample + P,
//   A(a) = sin(b)^2 sin(P a) cos(a) / (2 sin(a) (sin(b)^2 - sin(a)^2)),  b = pi / P,
// which is real (the window is symmetric about its peak) and tends to P/2 at a = 0 and to P/4
// at a = +-b.
struct FilterShape {
  double omega;
  double p;
  double d;
  double sin2_b;
};

FilterShape ShapeOf(double omega, long long period, long long first_sample) {
  const double p = static_cast<double>(period);
  const double sin_b = std::sin(M_PI / p);
  return {omega, p, static_cast<double>(2 * first_sample + period), sin_b * sin_b};
}

// G at one bin straight from the formula, with the limits at the removable singularities.
std::complex<float> SpectrumAt(const FilterShape& s, long long m_total, long long j) {
  const double a = 0.5 * s.omega - M_PI * static_cast<double>(j) / static_cast<double>(m_total);
  const double sin_a = std::sin(a);
  const double gap = s.sin2_b - sin_a * sin_a;
  double amplitude;
  if (std::fabs(sin_a) <= 1e-9) {
    amplitude = 0.5 * s.p;
  } else if (std::fabs(gap) <= 1e-7 * s.sin2_b) {
    amplitude = 0.25 * s.p;
  } else {
    amplitude = s.sin2_b * std::sin(s.p * a) * std::cos(a) / (2.0 * sin_a * gap);
  }
  return {static_cast<float>(amplitude * std::cos(s.d * a)),
          static_cast<float>(amplitude * std::sin(s.d * a))};
}

// G on bins first .. first + count - 1, real and imaginary parts apart, written in whole groups
// of kLanes (both outputs have room for count rounded up). exp(i a), exp(i P a) and exp(i D a)
// advance by a fixed rotation per bin, in double, in kLanes interleaved recurrences so the loop
// vectorises; after 20,000 steps they are still good to ~1e-12. The formula is evaluated without
// guards here; the few bins next to its removable singularities are recomputed by SpectrumAt.
//
// Over the outermost Hann bin of the band (|u| from halfwidth - 1 to halfwidth, u = a P / pi)
// the spectrum is tapered to 0 by a quintic smoothstep: a hard cut would give the filter a
// slowly decaying time response that wraps around the block.
CHOREO_SIMD_CLONES_WIDE
void FilterSpectrumKernel(const FilterShape& s, long long m_total, long long first, long long count,
                          double halfwidth, float* out_re, float* out_im) {
  double er[kLanes], ei[kLanes], pr[kLanes], pi[kLanes], dr[kLanes], di[kLanes], al[kLanes];
  const double step = M_PI / static_cast<double>(m_total);  // a decreases by this per bin
  for (int l = 0; l < kLanes; ++l) {
    const double a = 0.5 * s.omega - step * static_cast<double>(first + l);
    al[l] = a;
    er[l] = std::cos(a);
    ei[l] = std::sin(a);
    pr[l] = std::cos(s.p * a);
    pi[l] = std::sin(s.p * a);
    dr[l] = std::cos(s.d * a);
    di[l] = std::sin(s.d * a);
  }
  const double big = kLanes * step;
  const double re_r = std::cos(big), re_i = -std::sin(big);
  const double rp_r = std::cos(s.p * big), rp_i = -std::sin(s.p * big);
  const double rd_r = std::cos(s.d * big), rd_i = -std::sin(s.d * big);
  const double sin2_b = s.sin2_b;
  const double u_per_a = s.p / M_PI;
  const double taper_start = halfwidth - 1.0;
  for (long long j0 = 0; j0 < count; j0 += kLanes) {
    float* dst_re = out_re + j0;
    float* dst_im = out_im + j0;
    for (int l = 0; l < kLanes; ++l) {
      const double sin_a = ei[l];
      const double amplitude = sin2_b * pi[l] * er[l] / (2.0 * sin_a * (sin2_b - sin_a * sin_a));
      const double u = std::fabs(al[l]) * u_per_a - taper_start;
      // x = clamp(u, 0, 1) by |.| alone, which keeps the loop free of branches.
      const double positive = 0.5 * (u + std::fabs(u));
      const double x = 1.0 - 0.5 * ((1.0 - positive) + std::fabs(1.0 - positive));
      const double taper = 1.0 - x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
      dst_re[l] = static_cast<float>(amplitude * taper * dr[l]);
      dst_im[l] = static_cast<float>(amplitude * taper * di[l]);
      al[l] -= big;
      const double e_r = er[l] * re_r - ei[l] * re_i;
      ei[l] = er[l] * re_i + ei[l] * re_r;
      er[l] = e_r;
      const double p_r = pr[l] * rp_r - pi[l] * rp_i;
      pi[l] = pr[l] * rp_i + pi[l] * rp_r;
      pr[l] = p_r;
      const double d_r = dr[l] * rd_r - di[l] * rd_i;
      di[l] = dr[l] * rd_i + di[l] * rd_r;
      dr[l] = d_r;
    }
  }
}

// The whole band: the kernel, then the two bins either side of each singularity (a = 0, +-b).
void FilterSpectrum(double omega, long long period, long long first_sample, long long m_total,
                    long long first, long long count, double halfwidth, float* out_re,
                    float* out_im) {
  const FilterShape shape = ShapeOf(omega, period, first_sample);
  FilterSpectrumKernel(shape, m_total, first, count, halfwidth, out_re, out_im);
  const double centre = omega / (2 * M_PI) * static_cast<double>(m_total);
  const double side = static_cast<double>(m_total) / static_cast<double>(period);
  // The singular bins are within 1.5 Hann bins of the centre, where the taper is 1.
  for (double at : {centre, centre - side, centre + side}) {
    const auto below = static_cast<long long>(std::floor(at));
    for (long long j = below - 1; j <= below + 2; ++j) {
      if (j < first || j >= first + count) continue;
      const std::complex<float> g = SpectrumAt(shape, m_total, j);
      out_re[j - first] = g.real();
      out_im[j - first] = g.imag();
    }
  }
}

}  // namespace

FullRateCqt::FullRateCqt(double sample_rate, double tuning, const CqtSettings& settings)
    : settings_(settings) {
  fmin_ = TunedFmin(settings, tuning);
  const std::vector<CqtFilter> filters = CqtFilterSet(sample_rate, fmin_, settings);
  rows_.resize(filters.size());
  for (std::size_t k = 0; k < filters.size(); ++k) {
    const CqtFilter& f = filters[k];
    // The filter librosa builds for this row in its octave (at sample_rate / 2^octave), as it
    // reads the full-rate signal: every sample 2^octave apart.
    const long long stride = 1LL << f.octave;
    Row& row = rows_[k];
    row.omega = 2.0 * M_PI * f.frequency / sample_rate;
    row.period = f.octave_count * stride;
    row.first = f.octave_first * stride;
    // librosa: L1-normalised window (sum count/2), times l / n_fft, times n_fft from the
    // FFT-domain product, then 1 / sqrt(L_k) at the original rate.
    row.scale = 2.0 * f.octave_length / static_cast<double>(f.octave_count) / std::sqrt(f.length);
    // Keeping only the band makes the filter's time response ring beyond its window: about
    // 0.5% of its L1 mass lies outside it, 0.1% more than half a window further out. Blocks
    // overlap by that much more, so the ringing never wraps around a block.
    const long long ringing = row.period / 2;
    reach_before_ = std::max(reach_before_, row.first + row.period - 1 + ringing);
    reach_after_ = std::max(reach_after_, -row.first + ringing);
  }
}

struct FullRateCqt::Plan {
  int before = 0;           // frames' worth of samples a block reads before its first centre
  int block_frames = 0;     // frames per block (the last may have fewer)
  int m = 0;                // frames of one circular convolution
  long long m_total = 0;    // its samples: hop * m
  std::vector<Band> bands;  // each row's positive-frequency band of the M-point grid
  std::size_t padded = 0;   // the widest band, in whole SIMD lanes
  long long top_bin = 0;
  bool halve = false;  // the block is decimated by 2 before its FFT
  long long fft_size = 0;
  float inv_m = 0;  // the inverse FFT's normalisation
};

// Buffers kept per thread between calls (about 10 MB at most, since blocks are capped), so
// analysing song after song does not fault fresh pages in for every one.
struct FullRateCqt::Workspace {
  AlignedVector<float> block;
  AlignedVector<std::complex<float>> spectrum;
  AlignedVector<std::complex<float>> folded;
  AlignedVector<std::complex<float>> response;
  std::vector<float> spectra;
  std::vector<float> out;
  std::vector<float> decimation;

  void Fit(const Plan& plan, int bins) {
    // A row's spectrum is recomputed for every block rather than kept for all rows: 160 kB that
    // stay in cache instead of 9 MB that do not, for the same arithmetic on a one-block song.
    spectra.resize(2 * plan.padded);  // re then im
    block.resize(static_cast<std::size_t>(plan.fft_size));
    spectrum.resize(static_cast<std::size_t>(plan.fft_size / 2 + 1));
    folded.resize(static_cast<std::size_t>(plan.m));
    response.resize(static_cast<std::size_t>(plan.m));
    out.resize(static_cast<std::size_t>(bins) * plan.block_frames);
  }
};

FullRateCqt::Workspace& FullRateCqt::ThreadWorkspace() {
  thread_local Workspace workspace;
  return workspace;
}

// The layout depends only on the frame count, so the output does too.
FullRateCqt::Plan FullRateCqt::MakePlan(int frames) const {
  const long long hop = settings_.hop;
  // A block of F frames reads h frames' worth of samples before its first centre and e after
  // its last; an M = hop * m point circular convolution is linear over it when m >= F + h + e - 1.
  Plan plan;
  plan.before = static_cast<int>((reach_before_ + hop - 1) / hop);
  const int after = static_cast<int>((reach_after_ + 1 + hop - 1) / hop);
  const int margin = plan.before + after - 1;
  const int m_cap = std::max(2048, NextFftFriendly(4 * margin));
  const int blocks = (frames + (m_cap - margin) - 1) / (m_cap - margin);
  plan.block_frames = (frames + blocks - 1) / blocks;
  plan.m = NextFftFriendly(plan.block_frames + margin);
  plan.m_total = hop * plan.m;
  Require(plan.m_total <= (1LL << 30), ErrorKind::kInvalidInput,
          "CQT filters too long for hop " + std::to_string(hop));
  PlanBands(&plan);
  // When every band lies below the halfband filter's passband, the block is decimated by 2
  // first: the M/2-point FFT of the result holds bins 0 .. M/4 of the M-point one, halved.
  plan.halve = plan.m_total % 4 == 0 && static_cast<double>(plan.top_bin) <=
                                            kHalfbandPassband * static_cast<double>(plan.m_total);
  plan.fft_size = plan.halve ? plan.m_total / 2 : plan.m_total;
  plan.inv_m = static_cast<float>((plan.halve ? 2.0 : 1.0) / static_cast<double>(plan.m_total));
  return plan;
}

void FullRateCqt::PlanBands(Plan* plan) const {
  plan->bands.resize(rows_.size());
  long long widest = 0;
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    const Row& row = rows_[k];
    const double centre = row.omega / (2 * M_PI) * static_cast<double>(plan->m_total);
    const double half = settings_.band_halfwidth * static_cast<double>(plan->m_total) /
                        static_cast<double>(row.period);
    const long long lo = std::max<long long>(0, static_cast<long long>(std::ceil(centre - half)));
    const long long hi =
        std::min<long long>(plan->m_total / 2, static_cast<long long>(std::floor(centre + half)));
    plan->bands[k].first = lo;
    plan->bands[k].count = std::max<long long>(0, hi - lo + 1);
    plan->top_bin = std::max(plan->top_bin, hi);
    widest = std::max(widest, plan->bands[k].count);
  }
  plan->padded = static_cast<std::size_t>((widest + kLanes - 1) / kLanes * kLanes);
}

void FullRateCqt::Magnitudes(const float* samples, std::size_t n, const BlockSink& sink) const {
  const int frames = Frames(n);
  const Plan plan = MakePlan(frames);
  Workspace& work = ThreadWorkspace();
  work.Fit(plan, bins());
  const RealFft forward(static_cast<int>(plan.fft_size), FftDirections::kForward);
  const ComplexFft inverse(plan.m);
  for (int t0 = 0; t0 < frames; t0 += plan.block_frames) {
    const int count = std::min(plan.block_frames, frames - t0);
    FillBlock(samples, n, t0, plan, work);
    forward.Forward(work.block.data(), work.spectrum.data());
    for (int k = 0; k < bins(); ++k) RowMagnitudes(k, count, plan, inverse, work);
    sink(t0, count, work.out.data());
  }
}

void FullRateCqt::FillBlock(const float* samples, std::size_t n, int t0, const Plan& plan,
                            Workspace& work) const {
  // Samples s .. s + M - 1, zero outside the signal.
  const long long hop = settings_.hop;
  const long long start =
      static_cast<long long>(t0) * hop - static_cast<long long>(plan.before) * hop;
  if (plan.halve) {
    HalfbandDecimate(samples, static_cast<long long>(n), start, plan.fft_size, work.block.data(),
                     &work.decimation);
    return;
  }
  const long long lo = std::clamp<long long>(-start, 0, plan.m_total);
  const long long hi = std::clamp<long long>(static_cast<long long>(n) - start, lo, plan.m_total);
  std::fill(work.block.begin(), work.block.begin() + lo, 0.0f);
  std::copy(samples + start + lo, samples + start + hi, work.block.begin() + lo);
  std::fill(work.block.begin() + hi, work.block.end(), 0.0f);
}

void FullRateCqt::RowMagnitudes(int k, int count, const Plan& plan, const ComplexFft& inverse,
                                Workspace& work) const {
  const Row& row = rows_[k];
  const Band& band = plan.bands[k];
  float* g_re = work.spectra.data();
  float* g_im = work.spectra.data() + plan.padded;
  FilterSpectrum(row.omega, row.period, row.first, plan.m_total, band.first, band.count,
                 settings_.band_halfwidth, g_re, g_im);
  // The band times the block's spectrum, folded modulo m: the response sampled at every hop.
  const float* z = reinterpret_cast<const float*>(work.spectrum.data());
  std::fill(work.folded.begin(), work.folded.end(), std::complex<float>(0.0f, 0.0f));
  for (long long j = 0; j < band.count;) {
    const long long bin = band.first + j;
    const long long r = bin % plan.m;
    const long long run = std::min<long long>(band.count - j, plan.m - r);
    FoldKernel(z + 2 * bin, g_re + j, g_im + j, static_cast<int>(run),
               reinterpret_cast<float*>(work.folded.data()) + 2 * r);
    j += run;
  }
  inverse.Inverse(work.folded.data(), work.response.data());
  ScaledAbsKernel(reinterpret_cast<const float*>(work.response.data() + plan.before), count,
                  static_cast<float>(row.scale) * plan.inv_m,
                  work.out.data() + static_cast<std::size_t>(k) * count);
}

std::vector<float> FullRateCqt::Magnitudes(const float* samples, std::size_t n) const {
  const int frames = Frames(n);
  std::vector<float> all(static_cast<std::size_t>(bins()) * frames);
  Magnitudes(samples, n, [&](int t0, int count, const float* data) {
    for (int k = 0; k < bins(); ++k) {
      std::copy(data + static_cast<std::size_t>(k) * count,
                data + static_cast<std::size_t>(k + 1) * count,
                all.begin() + static_cast<std::ptrdiff_t>(k) * frames + t0);
    }
  });
  return all;
}

}  // namespace choreo::audio
