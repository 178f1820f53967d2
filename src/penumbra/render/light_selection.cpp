#include "penumbra/render/light_selection.h"

namespace penumbra {

std::optional<LightChoice> SelectLight(const Scene& scene, Vec3f p, Vec3f ng, float u, LightSelectionScratch& scratch) {
  const size_t n = scene.lights.size();
  std::vector<float>& weights = scratch.weights;
  std::vector<float>& solidAngles = scratch.solidAngles;
  weights.resize(n);
  solidAngles.resize(n);
  float total = 0;
  for (size_t i = 0; i < n; ++i) {
    const PolygonLight& light = scene.lights[i];
    float w = 0;
    solidAngles[i] = 0;
    if (light.Faces(p)) {
      bool above = false;
      for (const Vec3f& v : light.Vertices()) above = above || Dot(v - p, ng) > 0;
      if (above) {
        solidAngles[i] = light.SolidAngle(p);
        w = Luminance(light.Radiance()) * solidAngles[i];
      }
      if (!(w > 0) && above && MaxComponent(light.Radiance()) > 0) w = 1e-12f;  // tiny but possible
    }
    weights[i] = w;
    total += w;
  }
  if (!(total > 0)) return std::nullopt;
  float acc = 0;
  const float target = u * total;
  for (size_t i = 0; i < n; ++i) {
    if (weights[i] <= 0) continue;
    acc += weights[i];
    if (target < acc || i + 1 == n) return LightChoice{int(i), weights[i] / total, solidAngles[i]};
  }
  // Rounding left the target past the last positive weight: take that one.
  for (size_t i = n; i-- > 0;)
    if (weights[i] > 0) return LightChoice{int(i), weights[i] / total, solidAngles[i]};
  return std::nullopt;
}

}  // namespace penumbra
