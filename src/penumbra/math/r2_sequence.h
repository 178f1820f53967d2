#pragma once
// The R2 sequence (Roberts 2018, "The unreasonable effectiveness of quasirandom sequences"):
// point i = frac(1/2 + i (1/g, 1/g^2)), g the plastic number (g^3 = g + 1). Every prefix is
// low-discrepancy in [0, 1)^2, and point 0 is (1/2, 1/2).

#include <cmath>
#include <cstdint>

#include "penumbra/math/vec.h"

namespace penumbra {

inline Vec2f R2Point(uint32_t i) {
  constexpr double Plastic = 1.32471795724474602596;
  constexpr double A1 = 1.0 / Plastic, A2 = 1.0 / (Plastic * Plastic);
  const double x = 0.5 + A1 * double(i), y = 0.5 + A2 * double(i);
  return {float(x - std::floor(x)), float(y - std::floor(y))};
}

}  // namespace penumbra
