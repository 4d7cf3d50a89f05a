// The processes of one job: a single process, or the ranks of an MPI job (mpirun, srun). Code that
// distributes work asks World() for its rank and size and exchanges bytes through it; only mpi/
// knows about MPI (docs/scale.md). Every collective is called by every rank in the same order,
// from the thread that created the communicator. Each rank keeps its own TBB threads (-j).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace choreo {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual void Barrier() = 0;
  // Every rank's `bytes`, in rank order, on every rank.
  virtual std::vector<std::string> AllGather(const std::string& bytes) = 0;
  // Every rank's `bytes` in rank order on `root`; an empty list elsewhere.
  virtual std::vector<std::string> Gather(const std::string& bytes, int root) = 0;
  // `root`'s bytes on every rank.
  virtual void Broadcast(std::string* bytes, int root) = 0;
  // Prints `message` (naming this rank) and ends every rank of the job with `exit_code`.
  [[noreturn]] virtual void Abort(const std::string& message, int exit_code) = 0;
};

// The job this process belongs to: a single process unless a CommunicatorScope installed another.
Communicator& World();

// Makes `communicator` the World() while alive (the CLI installs the MPI one under mpirun).
class CommunicatorScope {
 public:
  explicit CommunicatorScope(std::unique_ptr<Communicator> communicator);
  ~CommunicatorScope();
  CommunicatorScope(const CommunicatorScope&) = delete;
  CommunicatorScope& operator=(const CommunicatorScope&) = delete;

 private:
  std::unique_ptr<Communicator> communicator_;
  Communicator* previous_;
};

// Per-rank accounting (docs/scale.md, "Where the time goes"). With CHOREO_RANK_TIMES set in the
// environment, a RankPhase prints on destruction, for this rank, the phase's wall and process CPU
// seconds and the part of them spent inside collectives (waiting for the other ranks).
class RankPhase {
 public:
  explicit RankPhase(std::string name);
  ~RankPhase();
  RankPhase(const RankPhase&) = delete;
  RankPhase& operator=(const RankPhase&) = delete;
  // Ends this phase (printing it) and starts the next one.
  void Next(std::string name);

 private:
  void Start();
  void Print() const;
  std::string name_;
  double wall_ = 0.0, cpu_ = 0.0, wait_wall_ = 0.0, wait_cpu_ = 0.0;
};

// Times one collective call for RankPhase (a Communicator wraps each collective in one).
class CollectiveWait {
 public:
  CollectiveWait();
  ~CollectiveWait();
  CollectiveWait(const CollectiveWait&) = delete;
  CollectiveWait& operator=(const CollectiveWait&) = delete;

 private:
  double wall_, cpu_;
};

// Rank r's share of [0, count) in contiguous, balanced ranges: [begin, end).
struct RankRange {
  std::size_t begin = 0, end = 0;
};
RankRange RangeOfRank(std::size_t count, int rank, int ranks);

// The rank of each job, balanced by cost: longest processing time first (ties by job order), each
// to the rank with the least cost so far (ties to the lower rank). Depends only on the costs and
// the number of ranks.
std::vector<int> AssignByCost(const std::vector<std::uint64_t>& costs, int ranks);
// AssignByCost with each file's size as its cost (a file that cannot be sized costs 0): how
// `index` shares out its inputs (`batch` shares its songs by length, search/distributed_batch).
std::vector<int> AssignByFileSize(const std::vector<std::string>& paths, int ranks);

// Plain little-endian-as-in-memory packing of values for the collectives (both ends run the same
// binary on the same kind of machine).
class ByteWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void PutString(const std::string& text);
  template <typename T>
  void PutVector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    Put<std::uint64_t>(values.size());
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    Take(&value, sizeof(T));
    return value;
  }
  std::string GetString();
  template <typename T>
  std::vector<T> GetVector() {
    std::vector<T> values(Get<std::uint64_t>());
    Take(values.data(), values.size() * sizeof(T));
    return values;
  }
  bool done() const { return offset_ == bytes_.size(); }

 private:
  void Take(void* out, std::size_t size);
  const std::string& bytes_;
  std::size_t offset_ = 0;
};

}  // namespace choreo
