#include "penumbra/math/sampling.h"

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
  nBC = Normalize(nBC);
  nCA = Normalize(nCA);

  // Interior angles of the spherical triangle, and its area (Girard's theorem).
  const float alpha = AngleBetween(nAB, -nCA);
  const float beta = AngleBetween(nBC, -nAB);
  const float gamma = AngleBetween(nCA, -nBC);
  const float area = alpha + beta + gamma - Pi;
  if (!(area > 1e-7f)) return std::nullopt;

  // Arvo 1995: choose the sub-triangle of area u.x * area, giving the vertex C' on arc AC.
  const float areaPrime = u.x * area;
  const float s = std::sin(areaPrime - alpha), t = std::cos(areaPrime - alpha);
  const float cosAlpha = std::cos(alpha), sinAlpha = std::sin(alpha);
  const float cosC = Dot(A, B);  // cosine of the arc length AB
  const float uu = t - cosAlpha;
  const float vv = s + sinAlpha * cosC;
  const float den = (vv * s + uu * t) * sinAlpha;
  float q = den != 0 ? ((vv * t - uu * s) * cosAlpha - vv) / den : 1.0f;
  q = Clamp(q, -1, 1);
  const Vec3f perpCA = C - A * Dot(C, A);
  if (LengthSquared(perpCA) == 0) return std::nullopt;
  const Vec3f cPrime = A * q + Normalize(perpCA) * SafeSqrt(1 - q * q);

  // Then a point on the arc B C' with the second coordinate.
  const float z = 1 - u.y * (1 - Dot(cPrime, B));
  const Vec3f perpB = cPrime - B * Dot(cPrime, B);
  const Vec3f w = LengthSquared(perpB) > 0 ? B * z + Normalize(perpB) * SafeSqrt(1 - z * z) : B;

  // Intersect the direction w with the triangle's plane to return a point on it.
  const Vec3f n = Cross(b - a, c - a);
  const float denom = Dot(n, w);
  if (denom == 0) return std::nullopt;
  const float tHit = Dot(n, a - p) / denom;
  if (!(tHit > 0)) return std::nullopt;
  return SphericalSample{p + w * tHit, 1 / area};
}

SphericalRectangle::SphericalRectangle(Vec3f p, Vec3f corner, Vec3f edgeU, Vec3f edgeV) : o_(p) {
  // Local reference system R = (x, y, z) with the rectangle in the plane z = z0 < 0.
  const float exl = Length(edgeU), eyl = Length(edgeV);
  x_ = edgeU / exl;
  y_ = edgeV / eyl;
  z_ = Cross(x_, y_);
  const Vec3f d = corner - p;
  z0_ = Dot(d, z_);
  if (z0_ > 0) {
    z_ = -z_;
    z0_ = -z0_;
  }
  x0_ = Dot(d, x_);
  y0_ = Dot(d, y_);
  x1_ = x0_ + exl;
  y1_ = y0_ + eyl;

  // Normals of the four great-circle edges and the interior angles between them.
  const Vec3f v00{x0_, y0_, z0_}, v01{x0_, y1_, z0_}, v10{x1_, y0_, z0_}, v11{x1_, y1_, z0_};
  const Vec3f n0 = Normalize(Cross(v00, v10));
  const Vec3f n1 = Normalize(Cross(v10, v11));
  const Vec3f n2 = Normalize(Cross(v11, v01));
  const Vec3f n3 = Normalize(Cross(v01, v00));
  const float g0 = SafeAcos(-Dot(n0, n1));
  const float g1 = SafeAcos(-Dot(n1, n2));
  const float g2 = SafeAcos(-Dot(n2, n3));
  const float g3 = SafeAcos(-Dot(n3, n0));
  b0_ = n0.z;
  b1_ = n2.z;
  k_ = TwoPi - g2 - g3;
  solidAngle_ = g0 + g1 - k_;
  if (!(solidAngle_ > 0) || z0_ == 0) solidAngle_ = 0;
}

Vec3f SphericalRectangle::Sample(Vec2f u) const {
  // Urena et al. 2013, Algorithm 1: invert the solid angle along x, then the height along y.
  const float au = u.x * solidAngle_ + k_;
  const float fu = (std::cos(au) * b0_ - b1_) / std::sin(au);
  float cu = std::copysign(1.0f, fu) / std::sqrt(fu * fu + b0_ * b0_);
  cu = Clamp(cu, -1, 1);
  float xu = -(cu * z0_) / SafeSqrt(1 - cu * cu);
  xu = Clamp(xu, x0_, x1_);
  const float d = std::sqrt(xu * xu + z0_ * z0_);
  const float h0 = y0_ / std::sqrt(d * d + y0_ * y0_);
  const float h1 = y1_ / std::sqrt(d * d + y1_ * y1_);
  const float hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
  const float yv = hv2 < 1 - 1e-6f ? (hv * d) / std::sqrt(1 - hv2) : y1_;
  return o_ + x_ * xu + y_ * Clamp(yv, y0_, y1_) + z_ * z0_;
}

}  // namespace penumbra
