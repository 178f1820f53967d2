#include "penumbra/temporal/filter_scale.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace penumbra {

float RatioStandardError(float n, float meanS, float meanU, float meanSS, float meanUU, float meanSU) {
  if (!(n >= 2) || !(meanU > 0)) return std::numeric_limits<float>::infinity();
  const float bessel = n / (n - 1);
  const float varS = std::max(meanSS - meanS * meanS, 0.0f) * bessel;
  const float varU = std::max(meanUU - meanU * meanU, 0.0f) * bessel;
  const float cov = (meanSU - meanS * meanU) * bessel;
  const float r = meanS / meanU;
  const float var = std::max(varS - 2 * r * cov + r * r * varU, 0.0f) / (n * meanU * meanU);
  return std::sqrt(var);
}

float FilterScale(float n, float se) {
  n = std::max(n, 1.0f);
  if (n < ScheduledFrames) return std::pow(n, -0.25f);
  const float converged = 2 / std::sqrt(n);
  const float noisy = std::isfinite(se) ? std::clamp(se / ConvergedRatioError, 0.0f, 1.0f) : 1.0f;
  return std::max(converged, std::pow(ScheduledFrames, -0.25f) * noisy);
}

}  // namespace penumbra
