#pragma once
// Sub-pixel positions of a temporal sequence: frame f's camera rays go through
// (x, y) + SubpixelJitter(f) in every pixel, so that accumulating frames box-filters the
// pixel as the reference renderer does.
//
// The positions are one Owen scramble of Sobol's (0,2)-sequence (math/sampler.h; Burley
// 2020), shifted modulo 1 so that frame 0 is the pixel centre: the first 2^m frames are a
// (0,m,2)-net on the shifted grid, one frame in each cell of every 2^a x 2^b stratification of
// the pixel (a + b = m; tested), which an edge's coverage converges with faster than with the
// R2 sequence used before (docs/temporal.md, "Jitter"). The scramble matters: the unscrambled
// sequence shifted to the centre puts frame 1 on the pixel's corner, where geometry aligned
// with the pixel grid (a light's edge in a symmetric room) is hit by rays of both pixels.

#include <cstdint>

#include "penumbra/math/sampler.h"
#include "penumbra/math/vec.h"

namespace penumbra {

inline constexpr uint64_t JitterScrambleKey = 0x9E3779B97F4A7C15ull;

// Frame f's point of the scrambled sequence, as 32-bit binary fractions.
inline Point2u JitterNetPoint(uint32_t frame) { return ScrambledSobol2D(JitterScrambleKey, frame); }

inline Vec2f SubpixelJitter(uint32_t frame) {
  // The shift in fixed point (wrapping), so that frame 0 lands on 1/2 exactly.
  const Point2u p = JitterNetPoint(frame), origin = JitterNetPoint(0);
  return {BitsToUnitFloat(p.x - origin.x + 0x80000000u), BitsToUnitFloat(p.y - origin.y + 0x80000000u)};
}

}  // namespace penumbra
