#pragma once
// What the denoiser reads of the primary hits besides the images it filters: which pixels
// are surfaces, and the geometry its edge stops compare (docs/denoiser.md). A view, row-major
// at width × height, of planes that the caller owns; the G-buffer gives one of its own planes
// (GBuffer::Guides, render/gbuffer.h), so that denoise/ needs nothing of render/.

#include <cstdint>

#include "penumbra/math/vec.h"

namespace penumbra {

struct DenoiseGuides {
  int width = 0, height = 0;
  const uint8_t* valid = nullptr;          // 1 where the primary ray hit a surface
  const Vec3f* position = nullptr;         // the surface point (world space)
  const Vec3f* geometricNormal = nullptr;  // the geometric normal there
  const float* depth = nullptr;            // distance along the primary ray
};

}  // namespace penumbra
