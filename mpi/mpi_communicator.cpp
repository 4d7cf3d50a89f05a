#include "mpi/mpi_communicator.h"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/error.h"

namespace choreo::mpi {
namespace {

void Check(int status, const char* call) {
  if (status == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(status, text, &length);
  throw Error(ErrorKind::kIo,
              std::string("MPI: ") + call + " failed: " + std::string(text, length));
}

int CountOf(std::size_t bytes) {
  Require(bytes <= std::size_t(std::numeric_limits<int>::max()), ErrorKind::kInternal,
          "MPI: a message of " + std::to_string(bytes) + " bytes is above MPI's 2 GB count");
  return int(bytes);
}

// Open MPI tells each rank how many ranks share its node.
bool AllRanksOnThisNode() {
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const char* world = std::getenv("OMPI_COMM_WORLD_SIZE");
  return local && world && std::string(local) == world;
}

class MpiWorld final : public Communicator {
 public:
  MpiWorld() {
    // A rank waiting in a collective yields its core instead of spinning (unless the user chose):
    // choreo's collectives are few and coarse, and on a shared or oversubscribed machine the
    // spinning would take the core a working rank needs.
    ::setenv("OMPI_MCA_mpi_yield_when_idle", "1", /*overwrite=*/0);
    // A job whose ranks all run on this node needs no network transport: Open MPI's shared-memory
    // path (pml ob1) starts in 0.1 s, where probing UCX took 0.3 s of every rank's MPI_Init
    // (docs/scale.md). Across nodes, or when the user chose a pml, Open MPI chooses as usual.
    if (AllRanksOnThisNode()) ::setenv("OMPI_MCA_pml", "ob1", /*overwrite=*/0);
    int provided = 0;
    Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiWorld() override {
    const RankPhase phase("MPI_Finalize");
    MPI_Finalize();
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void Barrier() override {
    const CollectiveWait wait;
    Check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
  }

  std::vector<std::string> AllGather(const std::string& bytes) override {
    const CollectiveWait wait;
    std::vector<int> counts(static_cast<std::size_t>(size_)), offsets;
    const int mine = CountOf(bytes.size());
    Check(MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
          "MPI_Allgather");
    std::string all(Offsets(counts, &offsets), '\0');
    Check(MPI_Allgatherv(bytes.data(), mine, MPI_BYTE, all.data(), counts.data(), offsets.data(),
                         MPI_BYTE, MPI_COMM_WORLD),
          "MPI_Allgatherv");
    return Split(all, counts, offsets);
  }

  std::vector<std::string> Gather(const std::string& bytes, int root) override {
    const CollectiveWait wait;
    std::vector<int> counts(static_cast<std::size_t>(size_)), offsets;
    const int mine = CountOf(bytes.size());
    Check(MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, root, MPI_COMM_WORLD),
          "MPI_Gather");
    std::string all(rank_ == root ? Offsets(counts, &offsets) : 0, '\0');
    Check(MPI_Gatherv(bytes.data(), mine, MPI_BYTE, all.data(), counts.data(), offsets.data(),
                      MPI_BYTE, root, MPI_COMM_WORLD),
          "MPI_Gatherv");
    return rank_ == root ? Split(all, counts, offsets) : std::vector<std::string>{};
  }

  void Broadcast(std::string* bytes, int root) override {
    const CollectiveWait wait;
    std::uint64_t size = bytes->size();
    Check(MPI_Bcast(&size, 1, MPI_UINT64_T, root, MPI_COMM_WORLD), "MPI_Bcast");
    bytes->resize(size);
    Check(MPI_Bcast(bytes->data(), CountOf(size), MPI_BYTE, root, MPI_COMM_WORLD), "MPI_Bcast");
  }

  [[noreturn]] void Abort(const std::string& message, int exit_code) override {
    std::fprintf(stderr, "choreo: rank %d of %d: %s\n", rank_, size_, message.c_str());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, exit_code);
    std::exit(exit_code);  // MPI_Abort does not return; this satisfies [[noreturn]]
  }

 private:
  static std::size_t Offsets(const std::vector<int>& counts, std::vector<int>* offsets) {
    std::size_t total = 0;
    for (int c : counts) {
      offsets->push_back(CountOf(total));
      total += std::size_t(c);
    }
    return total;
  }
  static std::vector<std::string> Split(const std::string& all, const std::vector<int>& counts,
                                        const std::vector<int>& offsets) {
    std::vector<std::string> parts;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      parts.push_back(all.substr(std::size_t(offsets[r]), std::size_t(counts[r])));
    }
    return parts;
  }

  int rank_ = 0, size_ = 1;
};

}  // namespace

bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(name)) return true;
  }
  return false;
}

std::unique_ptr<Communicator> MakeMpiCommunicator() {
  return std::make_unique<MpiWorld>();
}

}  // namespace choreo::mpi
