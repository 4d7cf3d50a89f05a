// A ProgressSink drawn on stderr: "analyse music [=====>    ] 31/60  12.4/s  ETA 2s".
// On a terminal it redraws one line; otherwise (CI logs) it prints a line every 10%.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

#include "core/progress.h"

namespace choreo::cli {

class ProgressBar final : public ProgressSink {
 public:
  explicit ProgressBar(bool enabled);
  void Begin(const std::string& phase, std::size_t total) override;
  void Advance(std::size_t done) override;
  void End() override;

 private:
  void Draw(std::size_t done, bool final_line);

  bool enabled_;
  bool terminal_;
  std::mutex mutex_;
  std::string phase_;
  std::size_t total_ = 0;
  std::size_t last_decile_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace choreo::cli
