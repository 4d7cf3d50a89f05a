#include "core/communicator.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numeric>

#include "core/error.h"

namespace choreo {
namespace {

class SingleProcess final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void Barrier() override {}
  std::vector<std::string> AllGather(const std::string& bytes) override { return {bytes}; }
  std::vector<std::string> Gather(const std::string& bytes, int) override { return {bytes}; }
  void Broadcast(std::string*, int) override {}
  [[noreturn]] void Abort(const std::string& message, int exit_code) override {
    std::fprintf(stderr, "choreo: %s\n", message.c_str());
    std::exit(exit_code);
  }
};

Communicator* current = nullptr;

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU seconds of every thread of this process: a rank that spins in a collective shows here.
double CpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Wall and CPU seconds spent inside collectives so far.
double waited_wall = 0.0, waited_cpu = 0.0;

bool RankTimesWanted() {
  static const bool wanted = [] {
    const char* value = std::getenv("CHOREO_RANK_TIMES");
    return value && *value && std::string(value) != "0";
  }();
  return wanted;
}

}  // namespace

Communicator& World() {
  static SingleProcess single;
  return current ? *current : single;
}

CommunicatorScope::CommunicatorScope(std::unique_ptr<Communicator> communicator)
    : communicator_(std::move(communicator)), previous_(current) {
  current = communicator_.get();
}

CommunicatorScope::~CommunicatorScope() {
  communicator_.reset();  // still World() while it finalises (its RankPhase names the rank)
  current = previous_;
}

RankPhase::RankPhase(std::string name) : name_(std::move(name)) {
  Start();
}

RankPhase::~RankPhase() {
  Print();
}

void RankPhase::Next(std::string name) {
  Print();
  name_ = std::move(name);
  Start();
}

void RankPhase::Start() {
  if (!RankTimesWanted()) return;
  wall_ = WallSeconds();
  cpu_ = CpuSeconds();
  wait_wall_ = waited_wall;
  wait_cpu_ = waited_cpu;
}

void RankPhase::Print() const {
  if (!RankTimesWanted()) return;
  std::fprintf(stderr,
               "choreo: rank %d of %d: %-16s wall %7.3f s  CPU %7.3f s  in collectives: wall "
               "%7.3f s, CPU %7.3f s\n",
               World().rank(), World().size(), name_.c_str(), WallSeconds() - wall_,
               CpuSeconds() - cpu_, waited_wall - wait_wall_, waited_cpu - wait_cpu_);
}

CollectiveWait::CollectiveWait() : wall_(WallSeconds()), cpu_(CpuSeconds()) {}

CollectiveWait::~CollectiveWait() {
  waited_wall += WallSeconds() - wall_;
  waited_cpu += CpuSeconds() - cpu_;
}

RankRange RangeOfRank(std::size_t count, int rank, int ranks) {
  const std::size_t r = std::size_t(rank), n = std::size_t(ranks);
  return {count * r / n, count * (r + 1) / n};
}

std::vector<int> AssignByCost(const std::vector<std::uint64_t>& costs, int ranks) {
  std::vector<std::size_t> order(costs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return costs[a] > costs[b]; });
  std::vector<std::uint64_t> load(std::size_t(ranks), 0);
  std::vector<int> owner(costs.size(), 0);
  for (std::size_t job : order) {
    const int rank = int(std::min_element(load.begin(), load.end()) - load.begin());
    owner[job] = rank;
    load[std::size_t(rank)] += std::max<std::uint64_t>(costs[job], 1);
  }
  return owner;
}

std::vector<int> AssignByFileSize(const std::vector<std::string>& paths, int ranks) {
  std::vector<std::uint64_t> bytes;
  for (const std::string& path : paths) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    bytes.push_back(ec ? 0 : std::uint64_t(size));
  }
  return AssignByCost(bytes, ranks);
}

void ByteWriter::PutString(const std::string& text) {
  Put<std::uint64_t>(text.size());
  bytes_ += text;
}

std::string ByteReader::GetString() {
  std::string text(Get<std::uint64_t>(), '\0');
  Take(text.data(), text.size());
  return text;
}

void ByteReader::Take(void* out, std::size_t size) {
  Require(size <= bytes_.size() - offset_, ErrorKind::kInternal,
          "a message between ranks ended early");
  if (size > 0) std::memcpy(out, bytes_.data() + offset_, size);
  offset_ += size;
}

}  // namespace choreo
