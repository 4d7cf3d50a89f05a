// Progress reporting from long library jobs (indexing, batch generation). Library code calls a
// ProgressSink; cli/ draws it as a bar with counts, rate and ETA.
#pragma once

#include <cstddef>
#include <string>

namespace choreo {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  // A new phase of `total` units (e.g. "analyse music", 60 tracks).
  virtual void Begin(const std::string& phase, std::size_t total) = 0;
  // `done` units of the current phase are finished. May be called from any thread.
  virtual void Advance(std::size_t done) = 0;
  virtual void End() = 0;
};

// A sink that ignores everything; the default for library calls without a CLI.
class NullProgress final : public ProgressSink {
 public:
  void Begin(const std::string&, std::size_t) override {}
  void Advance(std::size_t) override {}
  void End() override {}
};

}  // namespace choreo
