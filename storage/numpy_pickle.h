// A safe reader for the numpy pickles motion datasets ship: a dict of str -> ndarray or number,
// pickle protocols 2 to 5, as written by numpy 1.x (numpy.core) and 2.x (numpy._core).
//
// It is a real pickle virtual machine for a subset of the opcodes, with an allow-list of exactly
// the callables numpy uses to rebuild arrays (multiarray._reconstruct, ndarray, dtype,
// multiarray.scalar, numeric._frombuffer, _codecs.encode). Everything else - other globals,
// protocol 0/1 text opcodes, out-of-band buffers, object arrays - is an Error(kFormat) naming the
// file, the byte offset and what was found. Declared sizes are checked against the bytes present
// before anything is allocated, and the number of objects is bounded, so hostile files cannot
// crash it or exhaust memory.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "storage/numpy_array.h"

namespace choreo::storage {

// Parses a pickle whose top-level object is a dict with str keys.
NumpyDict ParseNumpyPickle(std::string_view bytes, const std::string& name_for_errors);

}  // namespace choreo::storage
