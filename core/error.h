// choreo::Error: the one exception type library code throws. Its message names the file (or the
// argument) and what is wrong; only cli/ turns an Error into an exit code.
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>

namespace choreo {

enum class ErrorKind {
  kUsage,           // a bad argument or option value (exit code 2)
  kNotFound,        // a file or folder that does not exist
  kIo,              // the operating system refused a read or a write
  kFormat,          // a file exists but its content is malformed or unsupported
  kInvalidInput,    // well-formed input that the algorithm cannot use (NaN, too short, ...)
  kSchemaMismatch,  // a database or archive of another schema version, or a bad checksum
  kInternal,        // a bug in choreo
};

const char* ToString(ErrorKind kind);

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

// Throws Error(kind, message) unless `condition` holds.
inline void Require(bool condition, ErrorKind kind, const std::string& message) {
  if (!condition) throw Error(kind, message);
}

// The same for checks inside loops over data: `make_message` (a callable returning the message)
// runs only when the check fails, so a passing check costs a comparison, not a string.
template <typename MakeMessage,
          typename = std::enable_if_t<std::is_invocable_r_v<std::string, MakeMessage>>>
inline void Require(bool condition, ErrorKind kind, MakeMessage&& make_message) {
  if (!condition) throw Error(kind, make_message());
}

}  // namespace choreo
