// Real FFTs on FFTW single precision. Plans are made once per size with FFTW_ESTIMATE (never
// MEASURE: results must not depend on timing) under one mutex, because FFTW's planner is not
// thread-safe; executing a plan on new arrays is, so one plan serves every thread.
#pragma once

#include <complex>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace choreo::audio {

// 64-byte aligned storage, so every buffer has the alignment the FFTW plans were made for.
template <typename T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <typename U>
  AlignedAllocator(const AlignedAllocator<U>&) {}  // NOLINT: allocator conversion
  T* allocate(std::size_t n) {
    const std::size_t bytes = ((n * sizeof(T) + 63) / 64) * 64;
    void* p = std::aligned_alloc(64, bytes == 0 ? 64 : bytes);
    if (p == nullptr) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
  template <typename U>
  bool operator==(const AlignedAllocator<U>&) const {
    return true;
  }
  template <typename U>
  bool operator!=(const AlignedAllocator<U>&) const {
    return false;
  }
};

template <typename T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

enum class FftDirections { kForward, kBoth };

// A forward real-to-complex FFT of size n (bins 0..n/2) and, unless made kForward, its inverse.
// Cheap to copy: the plans are shared and live for the whole process.
class RealFft {
 public:
  explicit RealFft(int n, FftDirections directions = FftDirections::kBoth);
  int size() const { return n_; }
  int bins() const { return n_ / 2 + 1; }
  // in: n floats; out: n/2+1 complex. Both must come from AlignedVector (64-byte aligned).
  void Forward(const float* in, std::complex<float>* out) const;
  // in: n/2+1 complex (destroyed); out: n floats, unnormalised (n times the inverse DFT).
  void Inverse(std::complex<float>* in, float* out) const;

 private:
  int n_;
  void* forward_;
  void* inverse_;
};

// A complex FFT of size n, backward (inverse) direction only: what the full-rate CQT needs.
class ComplexFft {
 public:
  explicit ComplexFft(int n);
  int size() const { return n_; }
  // in, out: n complex from AlignedVector, distinct; unnormalised (n times the inverse DFT).
  void Inverse(const std::complex<float>* in, std::complex<float>* out) const;

 private:
  int n_;
  void* inverse_;
};

}  // namespace choreo::audio
