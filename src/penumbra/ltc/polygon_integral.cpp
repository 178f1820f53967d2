#include "penumbra/ltc/polygon_integral.h"

#include <cmath>

#include "penumbra/math/constants.h"

namespace penumbra {

ClippedPolygon ClipToUpperHemisphere(const Vec3f* vertices, int count) {
  ClippedPolygon out;
  for (int i = 0; i < count; ++i) {
    const Vec3f a = vertices[i], b = vertices[(i + 1) % count];
    const bool aIn = a.z >= 0, bIn = b.z >= 0;
    if (aIn) out.v[out.count++] = a;
    // The edge crosses the horizon: add the crossing point (with z exactly 0).
    if (aIn != bIn) {
      const float t = a.z / (a.z - b.z);
      Vec3f x = a + (b - a) * t;
      x.z = 0;
      out.v[out.count++] = x;
    }
  }
  return out;
}

float EdgeIntegral(Vec3f a, Vec3f b) {
  // theta / sin(theta) with theta = atan2(|a x b|, a.b): accurate for nearly parallel edges too.
  const Vec3f c = Cross(a, b);
  const float s = Length(c);
  const float theta = std::atan2(s, Dot(a, b));
  return s > 1e-12f ? c.z * (theta / s) : c.z;
}

float EdgeIntegralFast(Vec3f a, Vec3f b) {
  // Rational fit of theta / (2 pi sin(theta)) in x = cos(theta) (Hill & Heitz 2017).
  const float x = Dot(a, b);
  const float y = std::abs(x);
  const float num = 0.8543985f + (0.4965155f + 0.0145206f * y) * y;
  const float den = 3.4175940f + (4.1616724f + y) * y;
  const float v = num / den;
  const float thetaOverSin = x > 0 ? v : 0.5f / std::sqrt(std::max(1 - x * x, 1e-7f)) - v;  // over 2 pi
  return Cross(a, b).z * (thetaOverSin * TwoPi);
}

float SignedClampedCosineIntegral(const Vec3f* vertices, int count) {
  if (count < 3) return 0;
  float sum = 0;
  Vec3f first = Normalize(vertices[0]), prev = first;
  for (int i = 1; i < count; ++i) {
    const Vec3f cur = Normalize(vertices[i]);
    sum += EdgeIntegral(prev, cur);
    prev = cur;
  }
  sum += EdgeIntegral(prev, first);
  return -sum * Inv2Pi;
}

float ClampedCosineIntegral(const Vec3f* vertices, int count, bool twoSided) {
  const ClippedPolygon clipped = ClipToUpperHemisphere(vertices, count);
  const float signedIntegral = SignedClampedCosineIntegral(clipped.v.data(), clipped.count);
  return twoSided ? std::abs(signedIntegral) : std::max(signedIntegral, 0.0f);
}

}  // namespace penumbra
