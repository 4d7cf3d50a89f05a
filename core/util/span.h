// A non-owning view of contiguous elements (C++17 has no std::span): the input and output type
// of choreo's kernel jobs, ozz-animation style.
#pragma once

#include <cstddef>
#include <vector>

namespace choreo::util {

template <typename T>
struct Span {
  T* data = nullptr;
  std::size_t size = 0;

  Span() = default;
  Span(T* begin, std::size_t count) : data(begin), size(count) {}
  template <typename U>
  Span(std::vector<U>& v) : data(v.data()), size(v.size()) {}  // NOLINT: implicit like std::span
  template <typename U>
  Span(const std::vector<U>& v) : data(v.data()), size(v.size()) {}  // NOLINT

  T* begin() const { return data; }
  T* end() const { return data + size; }
  T& operator[](std::size_t i) const { return data[i]; }
  bool empty() const { return size == 0; }
};

}  // namespace choreo::util
