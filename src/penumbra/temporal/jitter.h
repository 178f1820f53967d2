#pragma once
// Sub-pixel positions of a temporal sequence: frame f's camera rays go through
// (x, y) + SubpixelJitter(f) in every pixel, so that accumulating frames box-filters the
// pixel as the reference renderer does. The positions are the R2 sequence (Roberts 2018,
// "The unreasonable effectiveness of quasirandom sequences"): frac(1/2 + f (1/g, 1/g^2)),
// g the plastic number (g^3 = g + 1), a low-discrepancy sequence in [0, 1)^2 for every
// prefix, whose frame 0 is the pixel centre.

#include <cmath>
#include <cstdint>

#include "penumbra/math/vec.h"

namespace penumbra {

inline Vec2f SubpixelJitter(uint32_t frame) {
  constexpr double Plastic = 1.32471795724474602596;
  constexpr double A1 = 1.0 / Plastic, A2 = 1.0 / (Plastic * Plastic);
  const double x = 0.5 + A1 * double(frame), y = 0.5 + A2 * double(frame);
  return {float(x - std::floor(x)), float(y - std::floor(y))};
}

}  // namespace penumbra
