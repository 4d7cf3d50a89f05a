#include "storage/file_util.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "core/error.h"

namespace choreo::storage {
namespace fs = std::filesystem;

namespace {

// Temporaries that exist right now, for the signal handler to remove. Fixed-size and lock-free
// so that the handler only reads atomics and calls unlink (both async-signal-safe).
constexpr int kCleanupSlots = 256;
constexpr std::size_t kMaxCleanupPath = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kInUse = 2 };
// No initialiser on `state`: a static array is zeroed (kFree) for free, where `{kFree}` made GCC
// write all 256 slots at start-up, faulting in a megabyte in every choreo process.
struct CleanupSlot {
  std::atomic<int> state;
  char path[kMaxCleanupPath];
};
CleanupSlot g_cleanup[kCleanupSlots];
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void RemoveTemporariesAndDie(int signal_number) {
  for (CleanupSlot& slot : g_cleanup) {
    if (slot.state.load(std::memory_order_acquire) == kInUse) ::unlink(slot.path);
  }
  // Die of the same signal, so the parent sees what happened (exit status 128 + signal).
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

// Once per process: a signal whose action is the default (death) removes the temporaries first;
// an ignored signal (nohup's SIGHUP) or a caller's own handler is left alone.
void InstallCleanupHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int signal_number : kCleanupSignals) {
      struct sigaction current {};
      if (::sigaction(signal_number, nullptr, &current) != 0 || current.sa_handler != SIG_DFL) {
        continue;
      }
      struct sigaction action {};
      action.sa_handler = RemoveTemporariesAndDie;
      sigemptyset(&action.sa_mask);
      for (int other : kCleanupSignals) sigaddset(&action.sa_mask, other);
      ::sigaction(signal_number, &action, nullptr);
    }
  });
}

int RegisterForCleanup(const std::string& path) {
  if (path.size() >= kMaxCleanupPath) return -1;  // too long to keep: only the destructor cleans
  InstallCleanupHandlers();
  for (int i = 0; i < kCleanupSlots; ++i) {
    int expected = kFree;
    if (g_cleanup[i].state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_cleanup[i].path, path.c_str(), path.size() + 1);
      g_cleanup[i].state.store(kInUse, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

void UnregisterForCleanup(int slot) {
  if (slot >= 0) g_cleanup[slot].state.store(kFree, std::memory_order_release);
}

// 16 hex digits from the kernel's random source: a name another user cannot guess in advance.
std::string RandomHex() {
  std::uint64_t value = 0;
  if (::getrandom(&value, sizeof value, 0) != static_cast<ssize_t>(sizeof value)) {
    throw Error(ErrorKind::kIo,
                std::string("no random bytes for a temporary name: ") + std::strerror(errno));
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

}  // namespace

std::string ReadFile(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  Require(fs::exists(path, ec), ErrorKind::kNotFound, path + ": no such file");
  Require(!fs::is_directory(path, ec), ErrorKind::kFormat, path + ": is a folder, not a file");
  const std::uint64_t size = fs::file_size(path, ec);
  Require(!ec, ErrorKind::kIo, path + ": cannot read size: " + ec.message());
  Require(size <= max_bytes, ErrorKind::kFormat,
          path + ": file too large (" + std::to_string(size) + " bytes)");
  std::ifstream in(path, std::ios::binary);
  Require(in.good(), ErrorKind::kIo, path + ": cannot open: " + std::strerror(errno));
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  Require(static_cast<std::uint64_t>(in.gcount()) == size, ErrorKind::kIo, path + ": short read");
  return bytes;
}

TemporaryFile::TemporaryFile(std::string final_path, Open open) : final_(std::move(final_path)) {
  const std::string prefix = final_ + ".tmp-" + std::to_string(::getpid()) + "-";
  for (int attempt = 0; attempt < 16; ++attempt) {
    temporary_ = prefix + RandomHex();
    slot_ = RegisterForCleanup(temporary_);  // before creating: a signal in between is harmless
    if (open == Open::kNameOnly) return;
    fd_ = ::open(temporary_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd_ >= 0) return;
    const int error = errno;
    UnregisterForCleanup(slot_);
    slot_ = -1;
    if (error != EEXIST) {
      throw Error(ErrorKind::kIo, final_ + ": cannot write: " + std::strerror(error));
    }
  }
  throw Error(ErrorKind::kIo, final_ + ": cannot create a temporary file beside it");
}

TemporaryFile::~TemporaryFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(temporary_.c_str());
  UnregisterForCleanup(slot_);
}

void TemporaryFile::Write(const std::string& bytes) {
  Require(fd_ >= 0, ErrorKind::kInternal, final_ + ": temporary file is not open");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    Require(n > 0, ErrorKind::kIo, final_ + ": cannot write: " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

void TemporaryFile::CloseFd() {
  if (fd_ < 0) return;
  const int closed = ::close(fd_);
  fd_ = -1;
  Require(closed == 0, ErrorKind::kIo, final_ + ": cannot write: " + std::strerror(errno));
}

void TemporaryFile::Commit() {
  CloseFd();
  Require(!committed_, ErrorKind::kInternal, final_ + ": committed twice");
  Require(std::rename(temporary_.c_str(), final_.c_str()) == 0, ErrorKind::kIo,
          final_ + ": cannot write: " + std::strerror(errno));
  committed_ = true;
}

void EnsureParentFolder(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  Require(fs::is_directory(parent), ErrorKind::kIo,
          parent.string() + ": cannot create folder" + (ec ? ": " + ec.message() : std::string()));
  Require(::access(parent.c_str(), W_OK) == 0, ErrorKind::kIo,
          parent.string() + ": folder is not writable");
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  EnsureParentFolder(path);
  TemporaryFile temporary(path);
  temporary.Write(bytes);
  temporary.Commit();
}

std::string LowerExtension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  if (!extension.empty() && extension[0] == '.') extension.erase(0, 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace choreo::storage
