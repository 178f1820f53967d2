#pragma once
// A planar, convex polygonal area light of uniform radiance. It emits from its front side
// (the side its counter-clockwise winding faces) unless it is two-sided.
//
// Sampling is by solid angle: spherical rectangles (Urena et al. 2013) when the polygon
// is a rectangle, otherwise spherical triangles (Arvo 1995) over a triangle fan, chosen
// in proportion to their solid angles. Lights too small or far to be seen with float
// precision (solid angle below SmallSolidAngle) are sampled by area instead.

#include <optional>
#include <string>
#include <vector>

#include "penumbra/math/sampling.h"
#include "penumbra/math/vec.h"

namespace penumbra {

inline constexpr int MaxPolygonVertices = 16;
// Below this solid angle, float spherical sampling loses accuracy (its area is a
// difference of angles near pi); area sampling is then nearly as good and exact.
inline constexpr float SmallSolidAngle = 1e-3f;

struct LightSample {
  Vec3f point;     // on the light
  Vec3f wi;        // unit direction from the shading point to 'point'
  float distance;  // from the shading point to 'point'
  Vec3f radiance;  // emitted towards the shading point (0 from behind a one-sided light)
  float pdf;       // solid angle at the shading point
};

class PolygonLight {
 public:
  // Validates: 3 to MaxPolygonVertices finite, planar, convex vertices, non-zero area,
  // finite non-negative radiance. Throws std::invalid_argument with the reason.
  PolygonLight(std::vector<Vec3f> vertices, Vec3f radiance, bool twoSided, std::string name = "light");

  const std::vector<Vec3f>& Vertices() const { return vertices_; }
  Vec3f Normal() const { return normal_; }
  Vec3f Radiance() const { return radiance_; }
  bool TwoSided() const { return twoSided_; }
  float Area() const { return area_; }
  bool IsRectangle() const { return rectangle_; }
  const std::string& Name() const { return name_; }
  Vec3f Centroid() const { return centroid_; }
  // The distance from the plane below which Faces() is false.
  float PlaneTolerance() const { return planeTolerance_; }

  // Whether the light can send light to p at all: p in front of its plane (either side
  // for two-sided lights), by more than a rounding tolerance, so that points on the light
  // itself never see it (a planar emitter cannot light itself).
  bool Faces(Vec3f p) const;
  // Solid angle the polygon subtends at p.
  float SolidAngle(Vec3f p) const;
  // A direction towards the light, uniform in solid angle where possible.
  std::optional<LightSample> Sample(Vec3f p, Vec2f u) const { return Sample(p, u, SolidAngle(p)); }
  // The same, given solidAngle = SolidAngle(p) (computed once per shading point).
  std::optional<LightSample> Sample(Vec3f p, Vec2f u, float solidAngle) const;
  // Pdf (solid angle at p) with which Sample() returns the direction wi; 0 if wi misses.
  float PDF(Vec3f p, Vec3f wi) const { return PDF(p, wi, SolidAngle(p)); }
  float PDF(Vec3f p, Vec3f wi, float solidAngle) const;
  // Distance along the ray (p, wi) to the polygon, if it hits it.
  std::optional<float> Intersect(Vec3f p, Vec3f wi) const;
  // Radiance the light sends along -wi, towards p.
  Vec3f EmittedTowards(Vec3f wi) const;

 private:
  friend class LightFromPoint;
  bool UseAreaSampling(float solidAngle) const;
  // The sample towards 'point' on the light (pdf < 0: convert the area density 1/area).
  std::optional<LightSample> SampleTowards(Vec3f p, Vec3f point, float pdf) const;
  std::vector<Vec3f> vertices_;
  Vec3f normal_, radiance_, centroid_;
  float area_ = 0, planeTolerance_ = 0;
  bool twoSided_ = false, rectangle_ = false;
  std::string name_;
};

// A light seen from one shading point, set up once for any number of samples and pdf
// queries: the solid angle, and for rectangles the spherical rectangle (Urena et al. 2013),
// whose construction is most of the cost of a sample. Same distribution as
// PolygonLight::Sample, with the rectangle's solid angle computed in double.
class LightFromPoint {
 public:
  LightFromPoint(const PolygonLight& light, Vec3f p);
  float SolidAngle() const { return solidAngle_; }
  std::optional<LightSample> Sample(Vec2f u) const;
  float PDF(Vec3f wi) const;

 private:
  const PolygonLight& light_;
  Vec3f p_;
  float solidAngle_ = 0;
  std::optional<SphericalRectangle> rectangle_;
};

}  // namespace penumbra
