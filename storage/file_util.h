// Whole-file reads and atomic writes. Every writer in choreo goes through WriteFileAtomically
// (or writes "<path>.tmp-<pid>" and calls CommitFile), so a failed or interrupted write never
// leaves a half-written file under the final name.
#pragma once

#include <cstdint>
#include <string>

namespace choreo::storage {

// Reads all of `path`. Throws Error(kNotFound / kIo / kFormat) naming the file; files larger
// than `max_bytes` are refused as kFormat (protects readers from hostile inputs).
std::string ReadFile(const std::string& path, std::uint64_t max_bytes = std::uint64_t{1} << 34);

// Writes `bytes` to a temporary file beside `path`, flushes it, and renames it over `path`.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

// The temporary name to write before CommitFile(path): "<path>.tmp-<pid>".
std::string TemporaryPathFor(const std::string& path);
// Renames TemporaryPathFor(path) to `path` (atomic on POSIX).
void CommitFile(const std::string& path);
// Makes sure the folder that will hold `path` exists and is writable; throws kIo naming it.
void EnsureParentFolder(const std::string& path);

// Lower-case extension without the dot: "Song.FLAC" -> "flac".
std::string LowerExtension(const std::string& path);

}  // namespace choreo::storage
