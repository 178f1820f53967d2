#include "penumbra/math/sampling.h"

#include <algorithm>
#include <cmath>

namespace penumbra {

Vec2f SampleUniformDiskConcentric(Vec2f u) {
  const Vec2f o{2 * u.x - 1, 2 * u.y - 1};
  if (o.x == 0 && o.y == 0) return {0, 0};
  float r, theta;
  if (std::abs(o.x) > std::abs(o.y)) {
    r = o.x;
    theta = (Pi / 4) * (o.y / o.x);
  } else {
    r = o.y;
    theta = PiOver2 - (Pi / 4) * (o.x / o.y);
  }
  return {r * std::cos(theta), r * std::sin(theta)};
}

Vec3f SampleCosineHemisphere(Vec2f u) {
  const Vec2f d = SampleUniformDiskConcentric(u);
  const float z = SafeSqrt(1 - d.x * d.x - d.y * d.y);
  return {d.x, d.y, z};
}

float SphericalTriangleArea(Vec3f p, Vec3f a, Vec3f b, Vec3f c) {
  const Vec3f da = Normalize(a - p), db = Normalize(b - p), dc = Normalize(c - p);
  // tan(Omega / 2) = |a . (b x c)| / (1 + a.b + b.c + c.a) for unit vectors.
  const float num = std::abs(Dot(da, Cross(db, dc)));
  const float den = 1 + Dot(da, db) + Dot(db, dc) + Dot(dc, da);
  return 2 * std::atan2(num, den);
}

std::optional<SphericalSample> SampleSphericalTriangle(Vec3f p, Vec3f a, Vec3f b, Vec3f c, Vec2f u) {
  // Compute the unit vectors to the vertices and the normals of the great-circle edges.
  const Vec3f A = Normalize(a - p), B = Normalize(b - p), C = Normalize(c - p);
  Vec3f nAB = Cross(A, B), nBC = Cross(B, C), nCA = Cross(C, A);
  if (LengthSquared(nAB) == 0 || LengthSquared(nBC) == 0 || LengthSquared(nCA) == 0) return std::nullopt;
  nAB = Normalize(nAB);
  nCA = Normalize(nCA);

  // Interior angle at A, and the solid angle. The area is Van Oosterom & Strackee's, as in
  // SphericalTriangleArea (so pdf = 1 / SphericalTriangleArea exactly), not Girard's
  // alpha + beta + gamma - pi, which cancels in float for small and thin triangles
  // (tests/math/sampling_test.cpp, Grazing).
  const float alpha = AngleBetween(nAB, -nCA);
  const float area = 2 * std::atan2(std::abs(Dot(A, Cross(B, C))), 1 + Dot(A, B) + Dot(B, C) + Dot(C, A));
  if (!(area > 1e-7f)) return std::nullopt;

  // Arvo 1995: choose the sub-triangle A B C' of area A' = u.x * area, C' on arc AC.
  // Arvo's cos(b') = ((v t - u s) cos(alpha) - v) / ((v s + u t) sin(alpha)), with
  // u = t - cos(alpha), t = cos(A' - alpha), cancels catastrophically in float when alpha is
  // near pi (a triangle seen at a grazing angle): samples piled up at vertex A. The same
  // quantities are computed here without cancellation: with c = arc AB,
  //   u = cos(A' - alpha) - cos(alpha) = 2 sin(A'/2) sin(alpha - A'/2),
  //   v = sin(A' - alpha) + sin(alpha) cos(c)
  //     = sin(A') cos(alpha) - 2 sin(alpha) sin((c + A')/2) sin((c - A')/2),
  // the sub-triangle's angle at B is beta' = atan2(u, -v) (Arvo's tan(beta') = -u / v), and the
  // four-part cotangent formula, tan(b') = sin(c) sin(beta') / (cos(c) cos(alpha) sin(beta') +
  // sin(alpha) cos(beta')), gives the arc b' = |AC'| directly, as an angle.
  const float areaPrime = u.x * area;
  const float cArc = AngleBetween(A, B);
  const float cosAlpha = std::cos(alpha), sinAlpha = std::sin(alpha);
  const float uu = 2 * std::sin(areaPrime / 2) * std::sin(alpha - areaPrime / 2);
  const float vv = std::sin(areaPrime) * cosAlpha -
                   2 * sinAlpha * std::sin((cArc + areaPrime) / 2) * std::sin((cArc - areaPrime) / 2);
  const float bArc = std::atan2(std::sin(cArc) * uu, std::cos(cArc) * cosAlpha * uu - sinAlpha * vv);
  const Vec3f perpCA = C - A * Dot(C, A);
  if (LengthSquared(perpCA) == 0) return std::nullopt;
  const Vec3f cPrime = A * std::cos(bArc) + Normalize(perpCA) * std::sin(bArc);

  // Then a point on the arc B C' with the second coordinate: Arvo's cos(theta) =
  // 1 - u.y (1 - cos|BC'|), written as sin(theta/2) = sqrt(u.y) sin(|BC'|/2) to keep short arcs exact.
  const float theta = 2 * std::asin(Clamp(std::sqrt(u.y) * std::sin(AngleBetween(B, cPrime) / 2), 0, 1));
  const Vec3f perpB = cPrime - B * Dot(cPrime, B);
  const Vec3f w = LengthSquared(perpB) > 0 ? B * std::cos(theta) + Normalize(perpB) * std::sin(theta) : B;

  // Intersect the direction w with the triangle's plane to return a point on it.
  const Vec3f n = Cross(b - a, c - a);
  const float denom = Dot(n, w);
  if (denom == 0) return std::nullopt;
  const float tHit = Dot(n, a - p) / denom;
  if (!(tHit > 0)) return std::nullopt;
  return SphericalSample{p + w * tHit, 1 / area};
}

namespace {
// Double-precision 3-vectors for the spherical rectangle (see the note in its constructor).
struct Vec3d {
  double x, y, z;
};
Vec3d Cross(Vec3d a, Vec3d b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double Dot(Vec3d a, Vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3d Normalize(Vec3d a) {
  const double l = std::sqrt(Dot(a, a));
  return {a.x / l, a.y / l, a.z / l};
}
double DotD(Vec3f a, Vec3f b) { return double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z; }
}  // namespace

SphericalRectangle::SphericalRectangle(Vec3f p, Vec3f corner, Vec3f edgeU, Vec3f edgeV) : o_(p) {
  // The constructor and Sample() compute in double (the interface stays float): the solid
  // angle g0 + g1 + g2 + g3 - 2 pi cancels, in float by up to 5e-4 (relative) at 1.5e-3 sr, so
  // that Sample() would sweep a wrong range of angles and pile samples onto an edge
  // (tests/math/sampling_test.cpp, SphericalRectangleTest Grazing and VeryFar).
  // Local reference system R = (x, y, z) with the rectangle in the plane z = z0 < 0.
  const double exl = std::sqrt(DotD(edgeU, edgeU)), eyl = std::sqrt(DotD(edgeV, edgeV));
  x_ = edgeU / float(exl);
  y_ = edgeV / float(eyl);
  z_ = Cross(x_, y_);
  const Vec3f d = corner - p;
  z0_ = DotD(d, z_);
  if (z0_ > 0) {
    z_ = -z_;
    z0_ = -z0_;
  }
  x0_ = DotD(d, x_);
  y0_ = DotD(d, y_);
  x1_ = x0_ + exl;
  y1_ = y0_ + eyl;

  // Normals of the four great-circle edges and the interior angles between them.
  const Vec3d v00{x0_, y0_, z0_}, v01{x0_, y1_, z0_}, v10{x1_, y0_, z0_}, v11{x1_, y1_, z0_};
  const Vec3d n0 = Normalize(Cross(v00, v10));
  const Vec3d n1 = Normalize(Cross(v10, v11));
  const Vec3d n2 = Normalize(Cross(v11, v01));
  const Vec3d n3 = Normalize(Cross(v01, v00));
  auto safeAcos = [](double v) { return std::acos(std::clamp(v, -1.0, 1.0)); };
  const double g0 = safeAcos(-Dot(n0, n1));
  const double g1 = safeAcos(-Dot(n1, n2));
  const double g2 = safeAcos(-Dot(n2, n3));
  const double g3 = safeAcos(-Dot(n3, n0));
  b0_ = n0.z;
  b1_ = n2.z;
  k_ = 2 * 3.14159265358979323846 - g2 - g3;
  solidAngle_ = g0 + g1 - k_;
  if (!(solidAngle_ > 0) || z0_ == 0) solidAngle_ = 0;
}

Vec3f SphericalRectangle::Sample(Vec2f u) const {
  // Urena et al. 2013, Algorithm 1: invert the solid angle along x, then the height along y.
  const double au = u.x * solidAngle_ + k_;
  const double fu = (std::cos(au) * b0_ - b1_) / std::sin(au);
  double cu = std::copysign(1.0, fu) / std::sqrt(fu * fu + b0_ * b0_);
  cu = std::clamp(cu, -1.0, 1.0);
  double xu = -(cu * z0_) / std::sqrt(std::max(0.0, 1 - cu * cu));
  xu = std::clamp(xu, x0_, x1_);
  const double d = std::sqrt(xu * xu + z0_ * z0_);
  const double h0 = y0_ / std::sqrt(d * d + y0_ * y0_);
  const double h1 = y1_ / std::sqrt(d * d + y1_ * y1_);
  const double hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
  const double yv = hv2 < 1 - 1e-12 ? (hv * d) / std::sqrt(1 - hv2) : y1_;
  return o_ + x_ * float(xu) + y_ * float(std::clamp(yv, y0_, y1_)) + z_ * float(z0_);
}

}  // namespace penumbra
