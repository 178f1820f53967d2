#include "penumbra/ltc/polygon_integral.h"

#include <algorithm>
#include <cmath>

#include "penumbra/math/constants.h"

namespace penumbra {

const Vec3f* ClipToHalfSpace(const Vec3f* in, int& count, Vec3f normal, Vec3f* out) {
  bool inside = true;
  for (int i = 0; i < count; ++i) inside = inside && Dot(normal, in[i]) >= 0;
  if (inside) return in;
  int n = 0;
  for (int i = 0; i < count; ++i) {
    const Vec3f a = in[i], b = in[(i + 1) % count];
    const float da = Dot(normal, a), db = Dot(normal, b);
    if (da >= 0) out[n++] = a;
    // The edge crosses the plane: add the crossing point.
    if ((da >= 0) != (db >= 0)) out[n++] = a + (b - a) * (da / (da - db));
  }
  count = n;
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

namespace {

// The edge sum, with the edge form inlined (a function pointer here cost a third of the time).
template <EdgeForm Form>
float EdgeSum(const Vec3f* vertices, int count) {
  auto edge = [](Vec3f a, Vec3f b) { return Form == EdgeForm::Exact ? EdgeIntegral(a, b) : EdgeIntegralFast(a, b); };
  float sum = 0;
  const Vec3f first = Normalize(vertices[0]);
  Vec3f prev = first;
  for (int i = 1; i < count; ++i) {
    const Vec3f cur = Normalize(vertices[i]);
    sum += edge(prev, cur);
    prev = cur;
  }
  return sum + edge(prev, first);
}

}  // namespace

float SignedClampedCosineIntegral(const Vec3f* vertices, int count, EdgeForm form) {
  if (count < 3) return 0;
  const float sum =
      form == EdgeForm::Exact ? EdgeSum<EdgeForm::Exact>(vertices, count) : EdgeSum<EdgeForm::Fast>(vertices, count);
  return -sum * Inv2Pi;
}

float ClampedCosineIntegral(const Vec3f* vertices, int count, bool twoSided, EdgeForm form) {
  Vec3f scratch[4 * MaxPolygonVertices];
  int n = std::min(count, 2 * MaxPolygonVertices);
  const Vec3f* clipped = ClipToHalfSpace(vertices, n, Vec3f{0, 0, 1}, scratch);
  const float signedIntegral = SignedClampedCosineIntegral(clipped, n, form);
  return twoSided ? std::abs(signedIntegral) : std::max(signedIntegral, 0.0f);
}

}  // namespace penumbra
