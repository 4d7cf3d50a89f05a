// Numeric numpy arrays as choreo reads them from pickles and .npy files: a dtype (bool, signed or
// unsigned integers, float16/32/64, either byte order), a shape and the values converted to double
// in C order. Shared by the pickle reader and the NPZ reader/writer.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace choreo::storage {

struct NumpyDtype {
  char kind = 'f';  // 'f' float, 'i' signed, 'u' unsigned, 'b' bool
  int item_size = 8;
  bool big_endian = false;

  // numpy's name: "float32", "int64", "bool".
  std::string Name() const;
  // The array-protocol type string: "<f4", ">i8", "|b1".
  std::string Descr() const;
};

// Parses a type string such as "<f4", "f8", ">i2", "|u1", "b1" (byte order optional).
// Returns nullopt for anything else (structured, object, complex, unicode dtypes...).
std::optional<NumpyDtype> ParseNumpyDtype(std::string_view descr);

struct NumpyArray {
  NumpyDtype dtype;
  std::vector<std::int64_t> shape;  // empty for a 0-d array (a number)
  std::vector<double> values;       // C order

  std::size_t size() const { return values.size(); }
  // "(576, 72) float32"
  std::string Describe() const;
};

// The contents of a pickled dict or an .npz archive: numeric arrays by key.
struct NumpyDict {
  // Numeric entries: arrays, and numbers (Python float/int/bool, numpy scalars) as 0-d arrays.
  std::map<std::string, NumpyArray> arrays;
  // Keys whose values are something else (strings, None, lists, ...): present but not numeric.
  std::vector<std::string> other_keys;
};

// Number of elements of `shape`, or nullopt if a dimension is negative or the product exceeds
// `limit` (so hostile shapes cannot overflow or make the caller allocate).
std::optional<std::uint64_t> ElementCount(const std::vector<std::int64_t>& shape,
                                          std::uint64_t limit);

// Decodes `raw` (exactly product(shape) * item_size bytes) into an array. `fortran` = the bytes
// are in column-major order; the values come back in C order. Throws Error(kFormat) mentioning
// `what` if the byte count does not match the shape.
NumpyArray DecodeNumpyArray(const NumpyDtype& dtype, const std::vector<std::int64_t>& shape,
                            bool fortran, std::string_view raw, const std::string& what);

// Little-endian float32 or float64 bytes of `values` (the inverse of DecodeNumpyArray).
std::string EncodeFloats(const std::vector<double>& values, int item_size);

}  // namespace choreo::storage
