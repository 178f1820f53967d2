#pragma once
// Sub-pixel positions of a temporal sequence: frame f's camera rays go through
// (x, y) + SubpixelJitter(f) in every pixel, so that accumulating frames box-filters the
// pixel as the reference renderer does. The positions are Sobol's (0,2)-sequence (the van der
// Corput sequence and Sobol's second dimension, math/sampler.h), shifted by (1/2, 1/2) modulo 1
// so that frame 0 is the pixel centre: a dyadic shift keeps every prefix of 2^m frames a
// (0,m,2)-net, one frame in each cell of every 2^a x 2^b grid (a + b = m). Against the R2
// sequence it replaced, accumulated frames on the Cornell box came 1.3-2x closer to Cycles at 8
// to 64 frames and 25 % further at 2 and 3 (docs/temporal.md, "Jitter").

#include <cstdint>

#include "penumbra/math/sampler.h"
#include "penumbra/math/vec.h"

namespace penumbra {

inline Vec2f SubpixelJitter(uint32_t frame) {
  const float x = BitsToUnitFloat(ReverseBits32(frame)) + 0.5f, y = BitsToUnitFloat(SobolSecondDimension(frame)) + 0.5f;
  return {x < 1 ? x : x - 1, y < 1 ? y : y - 1};
}

}  // namespace penumbra
