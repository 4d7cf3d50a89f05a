#include "core/error.h"

namespace choreo {

const char* ToString(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kUsage: return "usage error";
    case ErrorKind::kNotFound: return "not found";
    case ErrorKind::kIo: return "I/O error";
    case ErrorKind::kFormat: return "format error";
    case ErrorKind::kInvalidInput: return "invalid input";
    case ErrorKind::kSchemaMismatch: return "schema mismatch";
    case ErrorKind::kInternal: return "internal error";
  }
  return "error";
}

}  // namespace choreo
