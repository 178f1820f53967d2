#include "penumbra/util/progress.h"

#include <unistd.h>

#include <cstdio>

namespace penumbra {

ProgressBar::ProgressBar(std::string label, uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total ? total : 1), enabled_(enabled && isatty(fileno(stderr))) {
  start_ = lastDraw_ = std::chrono::steady_clock::now();
}

ProgressBar::~ProgressBar() { Done(); }

void ProgressBar::Advance(uint64_t work) {
  const uint64_t done = done_.fetch_add(work) + work;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || now - lastDraw_ < std::chrono::milliseconds(100)) return;
  lastDraw_ = now;
  Draw(done);
}

void ProgressBar::Draw(uint64_t done) {
  constexpr int width = 40;
  const double fraction = std::min(1.0, double(done) / double(total_));
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
  char bar[width + 1];
  const int filled = int(fraction * width);
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '=' : (i == filled ? '>' : ' ');
  bar[width] = 0;
  std::fprintf(stderr, "\r%s [%s] %5.1f%%  %6.1fs elapsed, %6.1fs left ", label_.c_str(), bar, 100 * fraction, elapsed,
               eta);
  std::fflush(stderr);
}

void ProgressBar::Done() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  Draw(total_);
  std::fprintf(stderr, "\n");
}

}  // namespace penumbra
