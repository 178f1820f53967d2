#pragma once
// The study's timing of one render: the median wall-clock milliseconds of three runs when the
// first takes under a second (short renders are noisy), else that one run.

#include <algorithm>
#include <chrono>
#include <vector>

#include "penumbra/util/timer.h"

namespace penumbra {

template <typename Render>
double MedianMs(Render&& render) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> ms;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = Clock::now();
    render();
    ms.push_back(MillisecondsSince(t0));
    if (ms[0] >= 1000) break;
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace penumbra
