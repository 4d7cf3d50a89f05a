#include "storage/numpy_array.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.h"

namespace choreo::storage {
namespace {

std::uint64_t LoadUnsigned(const unsigned char* p, int size, bool big_endian) {
  std::uint64_t v = 0;
  for (int i = 0; i < size; ++i) {
    const int shift = 8 * (big_endian ? size - 1 - i : i);
    v |= std::uint64_t{p[i]} << shift;
  }
  return v;
}

double HalfToDouble(std::uint16_t h) {
  const int sign = (h >> 15) & 1;
  const int exponent = (h >> 10) & 0x1f;
  const int mantissa = h & 0x3ff;
  double v;
  if (exponent == 0) {
    v = std::ldexp(mantissa, -24);
  } else if (exponent == 31) {
    v = mantissa ? std::numeric_limits<double>::quiet_NaN()
                 : std::numeric_limits<double>::infinity();
  } else {
    v = std::ldexp(mantissa + 1024, exponent - 25);
  }
  return sign ? -v : v;
}

double DecodeOne(const NumpyDtype& dtype, const unsigned char* p) {
  const std::uint64_t bits = LoadUnsigned(p, dtype.item_size, dtype.big_endian);
  switch (dtype.kind) {
    case 'f':
      if (dtype.item_size == 2) return HalfToDouble(static_cast<std::uint16_t>(bits));
      if (dtype.item_size == 4) {
        const auto narrow = static_cast<std::uint32_t>(bits);
        float f;
        std::memcpy(&f, &narrow, 4);
        return f;
      } else {
        double d;
        std::memcpy(&d, &bits, 8);
        return d;
      }
    case 'u': return static_cast<double>(bits);
    case 'b': return bits != 0 ? 1.0 : 0.0;
    default: {  // 'i': sign-extend
      const int unused = 64 - 8 * dtype.item_size;
      const auto value = static_cast<std::int64_t>(bits << unused) >> unused;
      return static_cast<double>(value);
    }
  }
}

}  // namespace

std::string NumpyDtype::Name() const {
  switch (kind) {
    case 'f': return "float" + std::to_string(8 * item_size);
    case 'i': return "int" + std::to_string(8 * item_size);
    case 'u': return "uint" + std::to_string(8 * item_size);
    default: return "bool";
  }
}

std::string NumpyDtype::Descr() const {
  const char order = item_size == 1 ? '|' : (big_endian ? '>' : '<');
  return std::string(1, order) + kind + std::to_string(item_size);
}

std::optional<NumpyDtype> ParseNumpyDtype(std::string_view descr) {
  NumpyDtype dtype;
  if (!descr.empty() &&
      (descr[0] == '<' || descr[0] == '>' || descr[0] == '|' || descr[0] == '=')) {
    dtype.big_endian = descr[0] == '>';
    descr.remove_prefix(1);
  }
  if (descr.size() != 2 || descr[1] < '1' || descr[1] > '8') return std::nullopt;
  dtype.kind = descr[0];
  dtype.item_size = descr[1] - '0';
  const int size = dtype.item_size;
  switch (dtype.kind) {
    case 'f':
      if (size != 2 && size != 4 && size != 8) return std::nullopt;
      break;
    case 'i':
    case 'u':
      if (size != 1 && size != 2 && size != 4 && size != 8) return std::nullopt;
      break;
    case 'b':
      if (size != 1) return std::nullopt;
      break;
    default: return std::nullopt;
  }
  if (size == 1) dtype.big_endian = false;
  return dtype;
}

std::string NumpyArray::Describe() const {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    text += (i ? ", " : "") + std::to_string(shape[i]);
  }
  if (shape.size() == 1) text += ",";
  return text + ") " + dtype.Name();
}

std::optional<std::uint64_t> ElementCount(const std::vector<std::int64_t>& shape,
                                          std::uint64_t limit) {
  std::uint64_t count = 1;
  bool empty = false;
  for (std::int64_t d : shape) {
    if (d < 0) return std::nullopt;
    if (d == 0) empty = true;
  }
  if (empty) return 0;
  for (std::int64_t d : shape) {
    const auto dim = static_cast<std::uint64_t>(d);
    if (count > limit / dim) return std::nullopt;
    count *= dim;
  }
  return count;
}

NumpyArray DecodeNumpyArray(const NumpyDtype& dtype, const std::vector<std::int64_t>& shape,
                            bool fortran, std::string_view raw, const std::string& what) {
  const std::uint64_t available = raw.size() / static_cast<std::uint64_t>(dtype.item_size);
  const auto count = ElementCount(shape, available);
  NumpyArray array;
  array.dtype = dtype;
  array.shape = shape;
  if (!count || *count * dtype.item_size != raw.size()) {
    // Say how much the shape needs, unless even that overflows.
    const auto needed = ElementCount(shape, ~std::uint64_t{0} / 8);
    throw Error(ErrorKind::kFormat, what + ": array " + array.Describe() + " needs " +
                                        (needed ? std::to_string(*needed * dtype.item_size)
                                                : std::string("over 2^64")) +
                                        " bytes of data, found " + std::to_string(raw.size()));
  }
  array.values.resize(*count);
  const auto* bytes = reinterpret_cast<const unsigned char*>(raw.data());
  const std::size_t n = *count;
  if (!fortran || shape.size() < 2) {
    for (std::size_t i = 0; i < n; ++i)
      array.values[i] = DecodeOne(dtype, bytes + i * dtype.item_size);
    return array;
  }
  // Column-major source: walk it in storage order while tracking the C-order destination index.
  const std::size_t rank = shape.size();
  std::vector<std::size_t> c_stride(rank, 1);
  for (std::size_t d = rank - 1; d > 0; --d) c_stride[d - 1] = c_stride[d] * shape[d];
  std::vector<std::int64_t> index(rank, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t destination = 0;
    for (std::size_t d = 0; d < rank; ++d) destination += index[d] * c_stride[d];
    array.values[destination] = DecodeOne(dtype, bytes + i * dtype.item_size);
    for (std::size_t d = 0; d < rank; ++d) {  // first index varies fastest
      if (++index[d] < shape[d]) break;
      index[d] = 0;
    }
  }
  return array;
}

std::string EncodeFloats(const std::vector<double>& values, int item_size) {
  Require(item_size == 4 || item_size == 8, ErrorKind::kInternal, "EncodeFloats: item size");
  std::string raw(values.size() * item_size, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint64_t bits;
    if (item_size == 4) {
      const float f = static_cast<float>(values[i]);
      std::uint32_t narrow;
      std::memcpy(&narrow, &f, 4);
      bits = narrow;
    } else {
      std::memcpy(&bits, &values[i], 8);
    }
    for (int b = 0; b < item_size; ++b) raw[i * item_size + b] = static_cast<char>(bits >> (8 * b));
  }
  return raw;
}

}  // namespace choreo::storage
