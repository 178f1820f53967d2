#pragma once
// Warps from the unit square to directions and points, each with its pdf
// (the SampleX / XPDF naming of pbrt-v4). Solid-angle samplers return directions
// as points on the sampled shape so that callers can trace to them exactly.

#include <optional>

#include "penumbra/math/constants.h"
#include "penumbra/math/vec.h"

namespace penumbra {

// Concentric map of the square onto the unit disk (Shirley & Chiu 1997).
Vec2f SampleUniformDiskConcentric(Vec2f u);

// Cosine-weighted hemisphere around +z (Malley's method); pdf = cos(theta) / pi.
Vec3f SampleCosineHemisphere(Vec2f u);
inline float CosineHemispherePDF(float cosTheta) { return cosTheta > 0 ? cosTheta * InvPi : 0; }

inline Vec3f SampleUniformSphere(Vec2f u) {
  const float z = 1 - 2 * u.x;
  const float r = SafeSqrt(1 - z * z);
  const float phi = TwoPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// Solid angle of the triangle (a, b, c) seen from p (Van Oosterom & Strackee 1983).
float SphericalTriangleArea(Vec3f p, Vec3f a, Vec3f b, Vec3f c);

// Point on triangle (a, b, c) uniformly distributed in solid angle as seen from p
// (Arvo 1995, "Stratified sampling of spherical triangles"). pdf = 1 / solid angle.
struct SphericalSample {
  Vec3f point;    // on the shape
  float pdf = 0;  // with respect to solid angle at p
};
std::optional<SphericalSample> SampleSphericalTriangle(Vec3f p, Vec3f a, Vec3f b, Vec3f c, Vec2f u);

// Spherical rectangle of the rectangle {corner + s*edgeU + t*edgeV : s,t in [0,1]} seen
// from p, with edgeU orthogonal to edgeV (Urena, Fajardo & King 2013).
class SphericalRectangle {
 public:
  SphericalRectangle(Vec3f p, Vec3f corner, Vec3f edgeU, Vec3f edgeV);
  float SolidAngle() const { return float(solidAngle_); }
  // Point on the rectangle, uniform in solid angle (pdf = 1 / SolidAngle()).
  Vec3f Sample(Vec2f u) const;

 private:
  Vec3f o_, x_, y_, z_;
  // In double: the solid angle is a difference of angles near 2 pi (see the constructor).
  double z0_, x0_, y0_, x1_, y1_;
  double b0_, b1_, k_, solidAngle_;
};

}  // namespace penumbra
