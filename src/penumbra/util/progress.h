#pragma once
// A progress bar on stderr for long passes; silent when quiet or not a terminal.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace penumbra {

class ProgressBar {
 public:
  ProgressBar(std::string label, uint64_t total, bool enabled);
  ~ProgressBar();
  // Thread-safe; redraws at most ten times a second.
  void Advance(uint64_t work = 1);
  void Done();

 private:
  void Draw(uint64_t done);
  std::string label_;
  uint64_t total_;
  bool enabled_, finished_ = false;
  std::atomic<uint64_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace penumbra
