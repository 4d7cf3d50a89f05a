#include "core/communicator.h"

#include <algorithm>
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
  current = previous_;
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
