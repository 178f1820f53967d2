#pragma once
// Sub-pixel positions of a temporal sequence: frame f's camera rays go through
// (x, y) + SubpixelJitter(f) in every pixel, so that accumulating frames box-filters the
// pixel as the reference renderer does. The positions are the R2 sequence
// (math/r2_sequence.h), whose frame 0 is the pixel centre.

#include <cstdint>

#include "penumbra/math/r2_sequence.h"

namespace penumbra {

inline Vec2f SubpixelJitter(uint32_t frame) { return R2Point(frame); }

}  // namespace penumbra
