// storage/file_util: atomic writes through exclusive, unpredictable temporaries (a planted name or
// symlink is never opened), removed on SIGINT, SIGTERM and SIGHUP, and a full disk (a real
// file-size limit: RLIMIT_FSIZE, EFBIG) reported by name with nothing left behind.
#include "storage/file_util.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "core/error.h"
#include "storage/hdf5_file.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {
namespace fs = std::filesystem;

std::set<std::string> Names(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// Runs `body` in a child process and returns its wait status.
template <typename Body>
int InChild(Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(FileUtil, WritesAtomicallyAndLeavesNoTemporary) {
  const std::string dir = testing::ScratchDir();
  WriteFileAtomically(dir + "/sub/a.txt", "first");
  WriteFileAtomically(dir + "/sub/a.txt", "second");
  EXPECT_EQ(ReadFile(dir + "/sub/a.txt"), "second");
  EXPECT_EQ(Names(dir + "/sub"), (std::set<std::string>{"a.txt"}));
}

TEST(FileUtil, TemporaryNamesAreUnpredictableAndCreatedExclusively) {
  const std::string dir = testing::ScratchDir();
  const std::string out = dir + "/out.bin";
  // The name an old choreo used, planted as a symlink to a file the writer must not touch.
  WriteFileAtomically(dir + "/victim", "precious");
  fs::create_symlink(dir + "/victim", out + ".tmp-" + std::to_string(::getpid()));
  TemporaryFile a(out), b(out);
  EXPECT_NE(a.path(), b.path());
  EXPECT_EQ(a.path().rfind(out + ".tmp-", 0), 0u) << a.path();
  EXPECT_GE(a.path().size(), out.size() + 5 + 16);
  a.Write("new");
  a.Commit();
  EXPECT_EQ(ReadFile(out), "new");
  EXPECT_EQ(ReadFile(dir + "/victim"), "precious");
  // HDF5 is created exclusively too: a symlink at its name is refused, not followed.
  fs::create_symlink(dir + "/victim", dir + "/planted.h5");
  EXPECT_THROW(H5File::Create(dir + "/planted.h5"), Error);
  EXPECT_EQ(ReadFile(dir + "/victim"), "precious");
}

TEST(FileUtil, AnUncommittedTemporaryIsRemoved) {
  const std::string dir = testing::ScratchDir();
  {
    TemporaryFile t(dir + "/x.bin");
    t.Write("half");
    EXPECT_TRUE(fs::exists(t.path()));
  }
  EXPECT_TRUE(Names(dir).empty());
  {
    TemporaryFile t(dir + "/y.h5", TemporaryFile::Open::kNameOnly);
    H5File file = H5File::Create(t.path(), dir + "/y.h5");
    file.Write("/v", std::vector<double>{1, 2, 3});
    file.Close();
  }
  EXPECT_TRUE(Names(dir).empty());
}

// Issue 17: SIGTERM and SIGHUP remove the temporaries as SIGINT does, and the process still dies
// of the signal.
TEST(FileUtil, SignalsRemoveTemporaries) {
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    const std::string dir = testing::ScratchDir() + "/" + std::to_string(signal_number);
    fs::create_directories(dir);
    const int status = InChild([&] {
      TemporaryFile file(dir + "/dance.bvh");
      file.Write("half a dance");
      TemporaryFile hdf5(dir + "/dance.h5", TemporaryFile::Open::kNameOnly);
      H5File h5 = H5File::Create(hdf5.path(), dir + "/dance.h5");
      ::raise(signal_number);
      ::_exit(3);  // not reached
    });
    ASSERT_TRUE(WIFSIGNALED(status)) << "signal " << signal_number << ", status " << status;
    EXPECT_EQ(WTERMSIG(status), signal_number);
    EXPECT_TRUE(Names(dir).empty())
        << "signal " << signal_number << " left " << *Names(dir).begin();
  }
}

// A write past the file-size limit fails with EFBIG (SIGXFSZ ignored), as a full disk fails with
// ENOSPC: the same error paths, in a child so the limit does not outlive the test.
TEST(FileUtil, AFullDiskIsAnErrorNamingTheFileWithNothingLeft) {
  const std::string dir = testing::ScratchDir();
  const int status = InChild([&] {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{64 * 1024, 64 * 1024};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(10);
    try {
      WriteFileAtomically(dir + "/big.bin", std::string(1 << 20, 'x'));
      ::_exit(11);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::kIo || std::string(e.what()).find(dir + "/big.bin") != 0) {
        ::_exit(12);
      }
    }
    try {
      TemporaryFile t(dir + "/big.h5", TemporaryFile::Open::kNameOnly);
      H5File file = H5File::Create(t.path(), dir + "/big.h5");
      file.Write("/v", std::vector<double>(1 << 17, 1.0));
      file.Close();
      ::_exit(13);
    } catch (const Error& e) {
      const std::string what = e.what();
      if (e.kind() != ErrorKind::kIo || what.find(dir + "/big.h5") != 0 ||
          what.find("File too large") == std::string::npos) {
        std::fprintf(stderr, "%s\n", e.what());
        ::_exit(14);
      }
    }
    std::exit(0);  // runs HDF5's exit path too: it must not crash on the file it could not close
  });
  ASSERT_TRUE(WIFEXITED(status)) << "crashed: status " << status;
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(Names(dir).empty()) << *Names(dir).begin() << " left behind";
}

}  // namespace
}  // namespace choreo::storage
