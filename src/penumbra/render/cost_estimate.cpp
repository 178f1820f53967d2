#include "penumbra/render/cost_estimate.h"

#include <algorithm>

namespace penumbra {

double EstimatedRenderSeconds(Method method, int width, int height, int spp, size_t lights, int frames, int threads) {
  const double pixelLights = double(width) * double(height) * double(lights) * std::max(frames, 1);
  double nanoseconds = 0;
  switch (method) {
    case Method::Reference: nanoseconds = pixelLights * 50.0 * spp; break;
    case Method::Analytic: nanoseconds = pixelLights * 40.0; break;
    default: nanoseconds = pixelLights * (40.0 + 240.0 * spp); break;
  }
  return nanoseconds * 1e-9 / std::max(threads, 1);
}

}  // namespace penumbra
