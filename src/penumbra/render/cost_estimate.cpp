#include "penumbra/render/cost_estimate.h"

#include <algorithm>

namespace penumbra {

double EstimatedRenderSeconds(Method method, int width, int height, int spp, size_t lights, int frames, int threads,
                              int rayBudget, int exactLights) {
  const double pixels = double(width) * double(height) * std::max(frames, 1);
  const double pixelLights = pixels * double(lights);
  double nanoseconds = 0;
  switch (method) {
    case Method::Reference: {
      const double exact = std::min(double(lights), double(std::max(exactLights, 1)));
      nanoseconds = pixels * spp * (26.0 * exact + 5.0 * (double(lights) - exact));
      break;
    }
    case Method::Analytic: nanoseconds = pixelLights * 15.0; break;
    default:
      nanoseconds = pixelLights * 15.0 + (rayBudget > 0 ? pixels * 100.0 * rayBudget : pixelLights * 55.0 * spp);
      break;
  }
  return nanoseconds * 1e-9 / std::max(threads, 1);
}

}  // namespace penumbra
