#include "penumbra/bsdf/ggx.h"

#include <cmath>

#include "penumbra/math/constants.h"

namespace penumbra {

float Ggx::D(Vec3f h) const {
  if (h.z <= 0) return 0;
  const float a2 = alpha * alpha;
  // t = cos^2 (a2 - 1) + 1 = sin^2 + a2 cos^2, with sin^2 as x^2 + y^2, which keeps full
  // precision: the form 1 - cos^2 (1 - a2) cancels near the normal, where t ~ a2, and loses
  // D's normalisation at small alpha (1.1 % at alpha = 1e-3, with errors up to 12 % at single
  // directions from the rounding of h.z; tests/bsdf/bsdf_test.cpp, Ggx.DistributionIsNormalised).
  const float t = (h.x * h.x + h.y * h.y) + a2 * (h.z * h.z);
  return a2 / (Pi * t * t);
}

float Ggx::Lambda(Vec3f w) const {
  const float cos2 = w.z * w.z;
  if (cos2 <= 0) return 1e30f;
  const float tan2 = std::max(0.0f, 1 - cos2) / cos2;
  return (std::sqrt(1 + alpha * alpha * tan2) - 1) / 2;
}

float Ggx::VisibleNormalPDF(Vec3f wo, Vec3f h) const {
  if (wo.z <= 0) return 0;
  return G1(wo) * std::max(0.0f, Dot(wo, h)) * D(h) / wo.z;
}

Vec3f Ggx::SampleVisibleNormal(Vec3f wo, Vec2f u) const {
  // Stretch the view vector to the hemisphere configuration (alpha = 1).
  const Vec3f vh = Normalize(Vec3f{alpha * wo.x, alpha * wo.y, wo.z});
  // Orthonormal basis around vh.
  const float lensq = vh.x * vh.x + vh.y * vh.y;
  const Vec3f t1 = lensq > 0 ? Vec3f{-vh.y, vh.x, 0} / std::sqrt(lensq) : Vec3f{1, 0, 0};
  const Vec3f t2 = Cross(vh, t1);
  // Uniform point on the projected half disk.
  const float r = std::sqrt(u.x);
  const float phi = TwoPi * u.y;
  const float p1 = r * std::cos(phi);
  float p2 = r * std::sin(phi);
  const float s = 0.5f * (1 + vh.z);
  p2 = (1 - s) * SafeSqrt(1 - p1 * p1) + s * p2;
  // Reproject onto the hemisphere and unstretch.
  const Vec3f nh = t1 * p1 + t2 * p2 + vh * SafeSqrt(1 - p1 * p1 - p2 * p2);
  return Normalize(Vec3f{alpha * nh.x, alpha * nh.y, std::max(1e-6f, nh.z)});
}

}  // namespace penumbra
