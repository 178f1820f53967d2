#pragma once
// An area light of uniform radiance, of one of four shapes (docs/lights.md), or a rectangle
// whose radiance an image modulates (SetTexture):
//
// - a planar, convex polygon. It emits from its front side (the side its counter-clockwise
//   winding faces) unless it is two-sided. Sampled by solid angle: spherical rectangles
//   (Urena et al. 2013) when the polygon is a rectangle, otherwise spherical triangles
//   (Arvo 1995) over a triangle fan, chosen in proportion to their solid angles. Lights too
//   small or far to be seen with float precision (solid angle below SmallSolidAngle) are
//   sampled by area instead. A textured rectangle is sampled by a mixture, half by that and
//   half by area in proportion to its texture (LightTexture::Sample); its pdf is the mixture's.
// - a disk (one- or two-sided, like a polygon), sampled uniformly by area (the concentric
//   map), the density converted to solid angle.
// - a sphere, emitting outwards from its whole surface, sampled uniformly in the solid
//   angle of the cap it subtends (pbrt-v4's sphere sampling).
// - a tube: a capsule (the points within its radius of the segment p0 p1), emitting outwards,
//   sampled uniformly by area over its surface (the back half, which faces away, sends nothing).
//
// The analytic integrals (LTC, Lambert) are taken over a polygon: PolygonSeenFrom gives the
// polygon itself, a disk's regular DiskPolygonVertices-gon of equal area, a sphere's
// silhouette as the same regular polygon facing the point, sized so that its clamped-cosine
// integral is the cap's, or a tube's silhouette through DiskPolygonVertices of its points
// (TubeSilhouette). Their integrals differ from the round shapes' by about 1e-4 relative
// (tubes: 1e-3; tests/lights/round_light_test.cpp).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "penumbra/lights/light_texture.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/sampling.h"
#include "penumbra/math/vec.h"

namespace penumbra {

inline constexpr int MaxPolygonVertices = 16;
// The regular polygon a disk or sphere light is integrated over (PolygonSeenFrom), and the
// number of silhouette points of a tube's.
inline constexpr int DiskPolygonVertices = 16;
// Its circumradius over the radius of the circle of equal area, sqrt(2 pi / (N sin(2 pi / N))).
inline constexpr float EqualAreaScale = 1.01300168f;
// cos and sin of its vertices' angles, -2 pi i / DiskPolygonVertices (clockwise).
struct RegularPolygonAngles {
  float cos[DiskPolygonVertices], sin[DiskPolygonVertices];
};
const RegularPolygonAngles& DiskPolygonAngles();
// A sphere's polygon lies at tan(beta) = k tan(alpha) from the axis, alpha the silhouette's
// angle: k such that its clamped-cosine integral is the cap's, sin^2(alpha) cos(theta) (fitted
// to the polygon's form factor in closed form: within 2e-6 for every alpha,
// tests/lights/round_light_test.cpp).
inline float SpherePolygonScale(float sin2Alpha) { return EqualAreaScale + 6.7e-5f * sin2Alpha; }

// A tube's silhouette seen from a point outside it, vertices relative to the point, given its
// ends q0, q1 relative to the point and its radius: DiskPolygonVertices points, counter-clockwise
// about the normal that faces the point. Seen from the point, a capsule is the hull of its end
// spheres' silhouette circles, joined by the two lines where the cylinder's tangent planes
// through the point touch it. Each end gives points along its circle's outer arc, from one
// tangent line to the other, evenly in angle: n_0 = 2 + round(10 beta_0 / (beta_0 + beta_1)) and
// n_1 = 14 - n_0 of them, 2 beta_i the arcs' angles; each tangent line's point nearest to the
// viewer is a point too (seen from near, a line can span nearly 180 degrees, where an edge's
// integral is ill conditioned; split there, each part spans at most 90). The points inside an
// arc are pushed out by
// 1 + (n - 1) (delta - sin delta) / (2 (n - 2) sin delta) (delta the angle between them), which
// keeps the arc's area to first order. From within the cylinder's radius beyond an end, the
// near end's sphere hides the rest: its polygon (PolygonSeenFrom of a sphere).
void TubeSilhouette(Vec3f q0, Vec3f q1, float radius, Vec3f* out);
// acos to 2e-7 (Abramowitz & Stegun 4.4.46), in float operations the SIMD kernel repeats, so
// that both place a tube's points alike (analytic_simd.cpp).
inline float TubeAcos(float x) {
  const float a = std::min(std::abs(x), 1.0f);
  float p = -0.0012624911f;
  for (const float c :
       {0.0066700901f, -0.0170881256f, 0.0308918810f, -0.0501743046f, 0.0889789874f, -0.2145988016f, 1.5707963050f})
    p = p * a + c;
  const float r = std::sqrt(1 - a) * p;
  return x < 0 ? Pi - r : r;
}

// sin and cos on [-pi, pi] to 1e-7 (their Taylor series to x^11 and x^12 on [-pi/2, pi/2]),
// for the same reason.
inline float TubeSinHalf(float x) {  // |x| <= pi / 2
  const float x2 = x * x;
  float p = -2.5052108e-8f;
  for (const float c : {2.7557319e-6f, -1.9841270e-4f, 8.3333333e-3f, -1.6666667e-1f}) p = p * x2 + c;
  return x + x * x2 * p;
}
inline float TubeCosHalf(float x) {  // |x| <= pi / 2
  const float x2 = x * x;
  float p = 2.0876757e-9f;
  for (const float c : {-2.7557319e-7f, 2.4801587e-5f, -1.3888889e-3f, 4.1666667e-2f, -0.5f}) p = p * x2 + c;
  return 1 + x2 * p;
}
inline float TubeSin(float x) {
  const float reduced = x > PiOver2 ? Pi - x : x < -PiOver2 ? -Pi - x : x;
  return TubeSinHalf(reduced);
}
inline float TubeCos(float x) {
  const float a = std::abs(x);
  return a > PiOver2 ? -TubeCosHalf(Pi - a) : TubeCosHalf(a);
}

// That push, for n points delta apart.
inline float ArcPush(float delta, float n) {
  return n > 2.5f && delta > 1e-3f ? 1 + (n - 1) * (delta - TubeSin(delta)) / (2 * (n - 2) * TubeSin(delta)) : 1.0f;
}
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

enum class LightShape { Polygon, Disk, Sphere, Tube };

class AreaLight {
 public:
  // A polygon. Validates: 3 to MaxPolygonVertices finite, planar, convex vertices, non-zero
  // area, finite non-negative radiance. Throws std::invalid_argument with the reason.
  AreaLight(std::vector<Vec3f> vertices, Vec3f radiance, bool twoSided, std::string name = "light");
  // A disk facing 'normal' (any length but zero), and a sphere. Validate: finite numbers, a
  // positive radius, a normal of non-zero length; throw std::invalid_argument otherwise.
  static AreaLight Disk(Vec3f center, Vec3f normal, float radius, Vec3f radiance, bool twoSided,
                        std::string name = "light");
  static AreaLight Sphere(Vec3f center, float radius, Vec3f radiance, std::string name = "light");
  // A capsule around the segment p0 p1 (p0 != p1).
  static AreaLight Tube(Vec3f p0, Vec3f p1, float radius, Vec3f radiance, std::string name = "light");
  // Makes a rectangle's radiance Radiance() times the texture at each point: u along the edge
  // from vertex 0 to vertex 1, v from vertex 0 to vertex 3 (light_texture.h). Throws
  // std::invalid_argument for a light that is not a rectangle; null removes the texture.
  void SetTexture(std::shared_ptr<const LightTexture> texture);
  const LightTexture* Texture() const { return texture_.get(); }
  const std::shared_ptr<const LightTexture>& SharedTexture() const { return texture_; }
  // A textured rectangle's (u, v) of a point in its plane.
  Vec2f UvAt(Vec3f point) const;
  // A textured rectangle's cells (LightTexture::CellsPerSide a side, fewer for a texture
  // narrower than that), rectangles of uniform radiance: Radiance() times the texture's mean over
  // each. The analytic U of the light is the sum of theirs, exact for a texture constant over each
  // cell (docs/lights.md, "Textured quads"). Empty for other lights.
  const std::vector<AreaLight>& TextureCells() const;

  LightShape Shape() const { return shape_; }
  // A polygon's vertices; a disk's regular polygon of equal area; empty for a sphere or tube.
  const std::vector<Vec3f>& Vertices() const { return vertices_; }
  // The polygon the analytic integrals take seen from p, its vertices relative to p (at most
  // MaxPolygonVertices, counter-clockwise about the normal that faces p for a sphere); returns
  // the count (0 for a sphere p does not face).
  int PolygonSeenFrom(Vec3f p, Vec3f* out) const;
  // A polygon's or disk's unit normal (zero for a sphere or tube).
  Vec3f Normal() const { return normal_; }
  bool Planar() const { return shape_ == LightShape::Polygon || shape_ == LightShape::Disk; }
  float Radius() const { return radius_; }    // a disk's, sphere's or tube's (0 for a polygon)
  Vec3f End(int i) const { return end_[i]; }  // a tube's segment p0 p1
  // The radiance (of a textured light: the texture's scale).
  Vec3f Radiance() const { return radiance_; }
  // Its mean over the light (a textured light: Radiance() times the texture's mean).
  Vec3f MeanRadiance() const { return texture_ ? radiance_ * texture_->Mean() : radiance_; }
  bool TwoSided() const { return twoSided_; }
  float Area() const { return area_; }  // of the emitting surface (a sphere: 4 pi r^2)
  bool IsRectangle() const { return rectangle_; }
  const std::string& Name() const { return name_; }
  Vec3f Centroid() const { return centroid_; }  // a disk's or sphere's centre, a tube's middle
  // The distance from the plane (a sphere: from its surface) below which Faces() is false.
  float PlaneTolerance() const { return planeTolerance_; }

  // Whether the light can send light to p at all: p in front of its plane (either side
  // for two-sided lights), by more than a rounding tolerance, so that points on the light
  // itself never see it (a planar emitter cannot light itself); for a sphere, p outside it.
  bool Faces(Vec3f p) const;
  // Whether some point of the light lies strictly above the plane through p with normal n.
  bool ReachesAbove(Vec3f p, Vec3f n) const;
  // The area that a point light's estimate scales by cos(theta_l): a planar light's area, a
  // sphere's cross-section pi r^2 (which it shows from every side), a tube's seen side-on.
  float FacingArea() const { return facingArea_; }
  // A point of the light that p sees when nothing is in the way: a planar light's centroid (a
  // textured one's brightest cell's, which is lit), the point of a sphere nearest to p (a hard
  // shadow's target).
  Vec3f PointSeenFrom(Vec3f p) const;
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
  // Radiance the light sends from 'point' (on it) along -wi.
  Vec3f EmittedFrom(Vec3f point, Vec3f wi) const;

 private:
  friend class LightFromPoint;
  AreaLight() = default;
  bool UseAreaSampling(float solidAngle) const;
  std::optional<LightSample> SampleSphere(Vec3f p, Vec2f u) const;
  std::optional<LightSample> SampleTube(Vec3f p, Vec2f u) const;
  // The point of a tube's segment nearest to x.
  Vec3f NearestOnSegment(Vec3f x) const;
  // A sphere's cap seen from p: 1 - cos of its half angle, and the unit axis towards the centre.
  float SphereCapOneMinusCos(Vec3f p, Vec3f* axis = nullptr) const;
  // The sample towards 'point' on the light (pdf < 0: convert the area density 1/area).
  std::optional<LightSample> SampleTowards(Vec3f p, Vec3f point, float pdf) const;
  // A polygon's or disk's point by its solid angle or area strategy, its pdf (< 0: by area).
  std::optional<Vec3f> SamplePlanarPoint(Vec3f p, Vec2f u, float solidAngle, float& pdf) const;
  // A textured rectangle's mixture: a sample (its own half from 'rectangle' where given, else
  // from SamplePlanarPoint), and the pdf of the direction wi that meets the light at 'point',
  // 'distance' from p.
  std::optional<LightSample> SampleTextured(Vec3f p, Vec2f u, float solidAngle,
                                            const SphericalRectangle* rectangle) const;
  float TexturedPDF(Vec3f wi, float distance, Vec3f point, float solidAngle) const;
  std::shared_ptr<const LightTexture> texture_;
  std::shared_ptr<const std::vector<AreaLight>> cells_;
  Vec3f brightestCell_;  // the centroid of the cell of largest luminance
  std::vector<Vec3f> vertices_;
  LightShape shape_ = LightShape::Polygon;
  Vec3f normal_, radiance_, centroid_;
  float area_ = 0, facingArea_ = 0, planeTolerance_ = 0, radius_ = 0;
  Vec3f end_[2];
  bool twoSided_ = false, rectangle_ = false;
  std::string name_;
};

// A light seen from one shading point, set up once for any number of samples and pdf
// queries: the solid angle, and for rectangles the spherical rectangle (Urena et al. 2013),
// whose construction is most of the cost of a sample. Same distribution as
// AreaLight::Sample, with the rectangle's solid angle computed in double.
class LightFromPoint {
 public:
  LightFromPoint(const AreaLight& light, Vec3f p);
  // The light's solid angle at p (0 where p does not face it). Disks and tubes are sampled by
  // area whatever their solid angle, so for them only its sign is kept: 1 where p faces the
  // light (which saves summing the spherical triangles of a 16-gon).
  float SolidAngle() const { return solidAngle_; }
  std::optional<LightSample> Sample(Vec2f u) const;
  float PDF(Vec3f wi) const;

 private:
  const AreaLight& light_;
  Vec3f p_;
  float solidAngle_ = 0;
  std::optional<SphericalRectangle> rectangle_;
};

}  // namespace penumbra
