// Whole-file reads and atomic writes. Every writer in choreo writes through a TemporaryFile (or
// WriteFileAtomically, which uses one), so a failed or interrupted write never leaves a
// half-written file under the final name, and a name planted beside the output (a symlink to
// someone else's file, say) is never opened.
#pragma once

#include <cstdint>
#include <string>

namespace choreo::storage {

// Reads all of `path`. Throws Error(kNotFound / kIo / kFormat) naming the file; files larger
// than `max_bytes` are refused as kFormat (protects readers from hostile inputs).
std::string ReadFile(const std::string& path, std::uint64_t max_bytes = std::uint64_t{1} << 34);

// Writes `bytes` to a TemporaryFile beside `path` and renames it over `path`.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

// The temporary output of one write: "<path>.tmp-<pid>-<16 random hex digits>" beside `path`,
// an unpredictable name created exclusively (O_CREAT | O_EXCL | O_NOFOLLOW), so an existing
// file or symlink is never opened. Commit() renames it over `path` (atomic on POSIX); otherwise
// the destructor removes it, and so does SIGINT, SIGTERM or SIGHUP while it exists.
class TemporaryFile {
 public:
  enum class Open { kCreate, kNameOnly };
  // kCreate: the file is created now and fd() writes to it. kNameOnly: only the name is chosen
  // (and cleaned up on a signal); the caller creates it exclusively itself (HDF5's
  // H5F_ACC_EXCL does).
  explicit TemporaryFile(std::string final_path, Open open = Open::kCreate);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::string& path() const { return temporary_; }
  int fd() const { return fd_; }
  // Writes all of `bytes` to fd(); throws kIo naming the final file (e.g. a full disk).
  void Write(const std::string& bytes);
  // Closes fd() (reporting a failed close) without committing.
  void CloseFd();
  // Closes fd() and renames the temporary over the final path; throws kIo naming it.
  void Commit();

 private:
  std::string final_;
  std::string temporary_;
  int fd_ = -1;
  int slot_ = -1;  // in the signal-cleanup table
  bool committed_ = false;
};

// Makes sure the folder that will hold `path` exists and is writable; throws kIo naming it.
void EnsureParentFolder(const std::string& path);

// Lower-case extension without the dot: "Song.FLAC" -> "flac".
std::string LowerExtension(const std::string& path);

}  // namespace choreo::storage
