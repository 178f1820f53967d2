#include "penumbra/ltc/ltc.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "penumbra/lights/area_light.h"
#include "penumbra/ltc/polygon_integral.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/sampling.h"

namespace penumbra {

LtcMatrix LtcMatrix::Inverse() const {
  // Block inverse: the x-z block [[m11, m13], [m31, m33]] and the middle element apart.
  const float det2 = m11 * m33 - m13 * m31;
  const float inv = 1 / det2;
  return {m33 * inv, -m13 * inv, 1 / m22, -m31 * inv, m11 * inv};
}

Ltc Ltc::FromParameters(float m11, float m22, float m13) { return FromLocalFromCosine(LtcMatrix{m11, m13, m22, 0, 1}); }

Ltc Ltc::FromLocalFromCosine(const LtcMatrix& m) {
  Ltc ltc;
  ltc.localFromCosine_ = m;
  ltc.cosineFromLocal_ = m.Inverse();
  ltc.absDetCosineFromLocal_ = std::abs(ltc.cosineFromLocal_.Determinant());
  return ltc;
}

Ltc Ltc::FromCosineFromLocal(const LtcMatrix& inverse) {
  Ltc ltc;
  ltc.cosineFromLocal_ = inverse;
  ltc.localFromCosine_ = inverse.Inverse();
  ltc.absDetCosineFromLocal_ = std::abs(inverse.Determinant());
  return ltc;
}

float Ltc::Evaluate(Vec3f w) const {
  // LTC 2016, Eq. 3: D(w) = D_o(w_o) |det M^-1| / |M^-1 w|^3 with w_o = M^-1 w / |M^-1 w|,
  // so D_o(w_o) = max(0, (M^-1 w).z) / (pi |M^-1 w|).
  const Vec3f wCosine = cosineFromLocal_ * w;
  if (wCosine.z <= 0) return 0;
  const float len2 = LengthSquared(wCosine);
  return wCosine.z * InvPi * absDetCosineFromLocal_ / (len2 * len2);
}

LtcSample Ltc::Sample(Vec2f u) const {
  const Vec3f wCosine = SampleCosineHemisphere(u);
  const Vec3f wLocal = localFromCosine_ * wCosine;
  const float len = Length(wLocal);
  // Jacobian of w_o -> M w_o / |M w_o| (LTC 2016, Eq. 18 inverted): |M w_o|^3 / |det M|,
  // and |det M| = 1 / |det M^-1|.
  const float pdf = CosineHemispherePDF(wCosine.z) * (len * len * len) * absDetCosineFromLocal_;
  return {wLocal / len, pdf};
}

float Ltc::PolygonIntegral(const Vec3f* vertices, int count, bool twoSided, EdgeForm form) const {
  // LTC 2016, Sec. 3.3: the integral of D over P is that of D_o over M^-1 P.
  if (count < 3 || count > 2 * MaxPolygonVertices) return 0;
  // Each clip can at most double the count (see ClipToHalfSpace).
  std::array<Vec3f, 2 * MaxPolygonVertices> a;
  std::array<Vec3f, 4 * MaxPolygonVertices> b;
  std::array<Vec3f, 8 * MaxPolygonVertices> c;
  const bool flip = cosineFromLocal_.Determinant() < 0;  // a reflection reverses the winding
  for (int i = 0; i < count; ++i) a[i] = cosineFromLocal_ * vertices[flip ? count - 1 - i : i];
  // Clip to the surface's horizon (the BRDF is zero below it, where an LTC with m31 != 0 still
  // has some mass): the local plane w.z = 0 is, in the cosine frame, (M^T e_z) . v = 0.
  const Vec3f horizonCosine{localFromCosine_.m31, 0, localFromCosine_.m33};
  int n = count;
  const Vec3f* above = ClipToHalfSpace(a.data(), n, horizonCosine, b.data());
  if (n < 3) return 0;
  // Clip to the support of the clamped cosine, z >= 0, and integrate its edges.
  const Vec3f* clipped = ClipToHalfSpace(above, n, Vec3f{0, 0, 1}, c.data());
  const float signedIntegral = SignedClampedCosineIntegral(clipped, n, form);
  return twoSided ? std::abs(signedIntegral) : std::max(signedIntegral, 0.0f);
}

float Ltc::HorizonFraction() const {
  const float m31 = localFromCosine_.m31, m33 = localFromCosine_.m33;
  const float len = std::sqrt(m31 * m31 + m33 * m33);
  return len > 0 ? 0.5f * (1 + m33 / len) : 1.0f;
}

Frame LtcShadingFrame(Vec3f n, Vec3f wo) {
  Vec3f tangential = wo - n * Dot(n, wo);
  // At normal incidence the lobe is rotationally symmetric: any tangent will do.
  if (LengthSquared(tangential) < 1e-12f) return Frame::FromZ(n);
  // Orthogonalise once more: near normal incidence the difference above has lost the bits
  // that made it orthogonal to n.
  tangential -= n * Dot(n, tangential);
  Frame frame;
  frame.z = n;
  frame.x = Normalize(tangential);
  frame.y = Cross(n, frame.x);
  return frame;
}

}  // namespace penumbra
