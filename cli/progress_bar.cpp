#include "cli/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace choreo::cli {

ProgressBar::ProgressBar(bool enabled) : enabled_(enabled), terminal_(isatty(STDERR_FILENO) == 1) {}

void ProgressBar::Begin(const std::string& phase, std::size_t total) {
  std::lock_guard<std::mutex> lock(mutex_);
  phase_ = phase;
  total_ = total;
  last_decile_ = 0;
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

void ProgressBar::Advance(std::size_t done) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (terminal_) {
    if (now - last_draw_ < std::chrono::milliseconds(100) && done < total_) return;
    last_draw_ = now;
    Draw(done, false);
  } else {
    const std::size_t decile = total_ ? done * 10 / total_ : 10;
    if (decile <= last_decile_) return;
    last_decile_ = decile;
    Draw(done, true);
  }
}

void ProgressBar::End() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (terminal_) {
    Draw(total_, false);
    std::fputc('\n', stderr);
  } else if (last_decile_ < 10) {
    Draw(total_, true);
  }
}

void ProgressBar::Draw(std::size_t done, bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 && total_ > done ? (total_ - done) / rate : 0.0;
  constexpr int kWidth = 28;
  const int filled = total_ ? static_cast<int>(kWidth * done / total_) : kWidth;
  std::string bar(static_cast<std::size_t>(filled), '=');
  if (filled < kWidth) bar += '>' + std::string(static_cast<std::size_t>(kWidth - filled - 1), ' ');
  std::fprintf(stderr, "%s%-16s [%s] %zu/%zu  %.1f/s  %s %.0fs%s", final_line ? "" : "\r",
               phase_.c_str(), bar.c_str(), done, total_, rate, done >= total_ ? "took" : "ETA",
               done >= total_ ? elapsed : eta, final_line ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace choreo::cli
