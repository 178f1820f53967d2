#pragma once
// One linearly transformed cosine (LTC) lobe: Heitz, Dupuy, Hill & Neubelt 2016, "Real-time
// polygonal-light shading with linearly transformed cosines" (below: "LTC 2016").
//
// Frames (every vector is named by the frame it lives in):
//   - local: the LTC shading frame (T1, T2, N). N is the shading normal, T1 lies in the plane
//     of wo and N with wo.x >= 0, so wo = (sin theta_o, 0, cos theta_o). LtcShadingFrame()
//     builds it from world vectors.
//   - cosine: the frame in which the lobe is the clamped cosine D_o(w) = max(0, w.z) / pi.
//     cosineFromLocal = M^-1 and localFromCosine = M (LTC 2016, Sec. 3.1).
//
// The distribution (LTC 2016, Eq. 1-3), for unit w in the local frame:
//   D(w) = D_o(w_o) |det M^-1| / |M^-1 w|^3,   w_o = M^-1 w / |M^-1 w|.
// D integrates to 1 over the sphere. For an isotropic BRDF seen along wo in the x-z plane, M
// has the form [[m11, 0, m13], [0, m22, 0], [m31, 0, m33]] (LTC 2016, Sec. 4; any scale), and
// so does this class. The table (ltc_table.h) stores M^-1 normalised by its middle element;
// the fitter (ltc_fit.h) parameterises M = R(phi) [[m11, 0, m13], [0, m22, 0], [0, 0, 1]].
// Where m31 != 0, part of D lies below the horizon; PolygonIntegral() clips it away.

#include "penumbra/ltc/polygon_integral.h"
#include "penumbra/math/vec.h"

namespace penumbra {

// A 3x3 matrix with zeros where the LTC matrices of isotropic lobes have them (rows and
// columns numbered from 1, as in LTC 2016): [[m11, 0, m13], [0, m22, 0], [m31, 0, m33]].
struct LtcMatrix {
  float m11 = 1, m13 = 0, m22 = 1, m31 = 0, m33 = 1;

  Vec3f operator*(Vec3f v) const { return {m11 * v.x + m13 * v.z, m22 * v.y, m31 * v.x + m33 * v.z}; }
  float Determinant() const { return m22 * (m11 * m33 - m13 * m31); }
  LtcMatrix Inverse() const;
};

struct LtcSample {
  Vec3f w;        // unit direction in the local frame
  float pdf = 0;  // of w, solid angle; equals Ltc::PDF(w)
};

class Ltc {
 public:
  // The identity: D is the clamped cosine itself (the Lambertian lobe).
  Ltc() = default;
  // M = [[m11, 0, m13], [0, m22, 0], [0, 0, 1]]: its last row (0, 0, 1) maps the upper
  // hemisphere onto itself, so D has no mass below the horizon.
  static Ltc FromParameters(float m11, float m22, float m13);
  // From M (localFromCosine) or M^-1 (cosineFromLocal); any non-zero scale of either gives the
  // same distribution (LTC 2016, Sec. 3.2: D is invariant under scaling of M).
  static Ltc FromLocalFromCosine(const LtcMatrix& m);
  static Ltc FromCosineFromLocal(const LtcMatrix& inverse);

  const LtcMatrix& LocalFromCosine() const { return localFromCosine_; }
  const LtcMatrix& CosineFromLocal() const { return cosineFromLocal_; }

  // D(w) for a unit direction w in the local frame (LTC 2016, Eq. 3).
  float Evaluate(Vec3f w) const;
  // The LTC is normalised, so its pdf is D itself.
  float PDF(Vec3f w) const { return Evaluate(w); }
  // Cosine-sample w_o in the cosine frame, then w = M w_o / |M w_o| (LTC 2016, Sec. 3.4).
  // The pdf is computed from w_o, by a formula independent of Evaluate():
  //   pdf = D_o(w_o) |M w_o|^3 / |det M|.
  LtcSample Sample(Vec2f u) const;

  // Integral of D over the part above the surface's horizon of a convex polygon (vertices
  // relative to the shading point, in the local frame, at most MaxPolygonVertices): the
  // vertices go to the cosine frame by M^-1, where the integral is that of the clamped cosine
  // (LTC 2016, Sec. 3.3 and Eq. 11; SignedClampedCosineIntegral) after clipping to z >= 0 and
  // to the image of the local horizon (M v).z >= 0 - where m31 != 0 the LTC has some mass
  // below the horizon, where the BRDF it models is zero. One-sided polygons count only when
  // they wind counter-clockwise seen from the point (they face it); a matrix with det M < 0
  // would reverse the winding, and the order is flipped back for it.
  float PolygonIntegral(const Vec3f* vertices, int count, bool twoSided, EdgeForm form = EdgeForm::Fast) const;
  // The mass of D above the local horizon (1 where m31 = 0): the local half-space z >= 0 is,
  // in the cosine frame, the half-space n . v >= 0 with n = M^T e_z / |M^T e_z|, over which the
  // clamped cosine integrates to (1 + n.z) / 2 (the form factor of a tilted plane's sky).
  float HorizonFraction() const;

 private:
  LtcMatrix localFromCosine_, cosineFromLocal_;
  float absDetCosineFromLocal_ = 1;
};

// The local LTC frame (T1, T2, N) of a shading point: z = n, x = T1 along the part of wo
// orthogonal to n (any tangent when wo is parallel to n). Its ToLocal() maps world vectors
// into the frame the LTC table was fitted in.
Frame LtcShadingFrame(Vec3f n, Vec3f wo);

}  // namespace penumbra
