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
};

// 'weights' is scratch space (resized to the light count; reuse it to avoid allocation).
std::optional<LightChoice> SelectLight(const Scene& scene, Vec3f p, Vec3f ng, float u, std::vector<float>& weights);

}  // namespace penumbra
