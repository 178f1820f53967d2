#pragma once
// Choosing one light per sample for next-event estimation: in proportion to
// luminance(radiance) x solid angle at the shading point, zero for lights that face
// away or lie entirely below the surface. Unbiased: every light that can contribute
// has a non-zero probability.

#include <optional>
#include <vector>

#include "penumbra/scene/scene.h"

namespace penumbra {

struct LightChoice {
  int light = -1;
  float probability = 0;
  float solidAngle = 0;  // of the chosen light at the shading point
};

// Scratch space for SelectLight, reused from call to call so that it never allocates
// once it has grown to the light count.
struct LightSelectionScratch {
  std::vector<float> weights, solidAngles;
};

std::optional<LightChoice> SelectLight(const Scene& scene, Vec3f p, Vec3f ng, float u, LightSelectionScratch& scratch);

}  // namespace penumbra
