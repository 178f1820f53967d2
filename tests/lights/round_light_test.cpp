// Disk, sphere and tube lights (lights/area_light.h): validation, closed forms, the polygons the
// analytic integrals take against the round shapes' exact integrals, and their samplers
// (samples on the shape, pdf consistency, pdf integrals, chi-square).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../math/chi2.h"
#include "penumbra/lights/area_light.h"
#include "penumbra/ltc/polygon_integral.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/rng.h"

namespace penumbra {
namespace {

using test::Chi2Options;
using test::Chi2Result;
using test::Chi2Test;

const Vec3f kRadiance{2, 3, 4};

bool Near(Vec3f a, Vec3f b) { return Length(a - b) < 1e-5f; }

// ---- Validation ----

TEST(RoundLight, RejectsInvalidShapes) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const Vec3f c{0, 1, 0}, n{0, -1, 0};
  for (const float r : {0.0f, -1.0f, nan, inf}) {
    EXPECT_THROW(AreaLight::Disk(c, n, r, kRadiance, false), std::invalid_argument) << r;
    EXPECT_THROW(AreaLight::Sphere(c, r, kRadiance), std::invalid_argument) << r;
  }
  EXPECT_THROW(AreaLight::Disk(c, Vec3f{0}, 1, kRadiance, false), std::invalid_argument);  // no normal
  EXPECT_THROW(AreaLight::Disk(c, {0, nan, 0}, 1, kRadiance, false), std::invalid_argument);
  EXPECT_THROW(AreaLight::Disk({nan, 0, 0}, n, 1, kRadiance, false), std::invalid_argument);
  EXPECT_THROW(AreaLight::Sphere({0, inf, 0}, 1, kRadiance), std::invalid_argument);
  EXPECT_THROW(AreaLight::Sphere(c, 1, {1, -1, 1}), std::invalid_argument);
  EXPECT_THROW(AreaLight::Disk(c, n, 1, {nan, 1, 1}, false), std::invalid_argument);
  EXPECT_THROW(AreaLight::Sphere(c, 1e30f, kRadiance), std::invalid_argument);  // its area overflows
  EXPECT_NO_THROW(AreaLight::Disk(c, {0, -7, 0}, 1e-3f, Vec3f{0}, true));
  EXPECT_THROW(AreaLight::Tube(c, c, 0.1f, kRadiance), std::invalid_argument);  // no length
  EXPECT_THROW(AreaLight::Tube(c, {0, nan, 0}, 0.1f, kRadiance), std::invalid_argument);
  EXPECT_THROW(AreaLight::Tube(c, {1, 1, 0}, 0, kRadiance), std::invalid_argument);
  EXPECT_THROW(AreaLight::Tube(c, {1, 1, 0}, 0.1f, {-1, 0, 0}), std::invalid_argument);
  EXPECT_NO_THROW(AreaLight::Tube(c, {1, 1, 0}, 0.1f, kRadiance));
}

// ---- Geometry ----

TEST(RoundLight, DiskGeometry) {
  const AreaLight disk = AreaLight::Disk({0, 2, 0}, {0, -3, 0}, 0.5f, kRadiance, false);
  EXPECT_EQ(disk.Shape(), LightShape::Disk);
  EXPECT_NEAR(disk.Area(), Pi * 0.25, 1e-6);
  EXPECT_NEAR(disk.Normal().y, -1, 1e-7);
  EXPECT_TRUE(disk.Faces({0.3f, 0, 0.1f}));
  EXPECT_FALSE(disk.Faces({0.3f, 3, 0.1f}));
  EXPECT_EQ(MaxComponent(disk.EmittedFrom(Vec3f{0}, {0, -1, 0})), 0);  // going down meets its back
  // Its polygon has the disk's area, counter-clockwise about the normal.
  const AreaLight polygon(disk.Vertices(), kRadiance, false);
  EXPECT_NEAR(polygon.Area(), disk.Area(), 1e-5 * disk.Area());
  EXPECT_NEAR(Dot(polygon.Normal(), disk.Normal()), 1, 1e-6);
  // Intersect: the disk's exact edge, not the polygon's.
  const Vec3f p{0, 0, 0};
  EXPECT_NEAR(*disk.Intersect(p, {0, 1, 0}), 2, 1e-6);
  EXPECT_TRUE(disk.Intersect(p, Normalize(Vec3f{0.499f, 2, 0})).has_value());
  EXPECT_FALSE(disk.Intersect(p, Normalize(Vec3f{0.501f, 2, 0})).has_value());
  EXPECT_FALSE(disk.Intersect(p, {0, -1, 0}).has_value());
  // Reach: a point below the disk's plane whose tangent plane cuts the disk.
  EXPECT_TRUE(disk.ReachesAbove({0, 0, 0}, {0, 1, 0}));
  EXPECT_TRUE(disk.ReachesAbove({0.9f, 2, 0}, {-1, 0, 0}));  // the rim at x = 0.5 is beyond x < 0.9
  EXPECT_FALSE(disk.ReachesAbove({0.6f, 2, 0}, {1, 0, 0}));  // no part of it lies at x > 0.6
  EXPECT_FALSE(disk.ReachesAbove({0, 2.5f, 0}, {0, 1, 0}));
}

TEST(RoundLight, SphereGeometry) {
  const Vec3f c{1, 2, -1};
  const AreaLight sphere = AreaLight::Sphere(c, 0.5f, kRadiance);
  EXPECT_EQ(sphere.Shape(), LightShape::Sphere);
  EXPECT_NEAR(sphere.Area(), 4 * Pi * 0.25, 1e-6);
  EXPECT_TRUE(sphere.Vertices().empty());
  EXPECT_TRUE(sphere.Faces({1, 0, -1}));
  EXPECT_FALSE(sphere.Faces(c + Vec3f{0.3f, 0, 0}));  // inside
  EXPECT_FALSE(sphere.Faces(c + Vec3f{0.5f, 0, 0}));  // on it
  EXPECT_EQ(sphere.EmittedFrom(Vec3f{0}, {0, -1, 0}).z, kRadiance.z);
  // Closed forms seen from p, 1.5 below the centre: 1 - cos(alpha) and the near root.
  const Vec3f p = c - Vec3f{0, 1.5f, 0};
  const double sinAlpha = 0.5 / 1.5;
  EXPECT_NEAR(sphere.SolidAngle(p), 2 * 3.14159265358979 * (1 - std::sqrt(1 - sinAlpha * sinAlpha)), 1e-6);
  EXPECT_NEAR(*sphere.Intersect(p, {0, 1, 0}), 1.0, 1e-6);
  const Vec3f tangent = Normalize(Vec3f{0.5f, std::sqrt(1.5f * 1.5f - 0.25f), 0});
  EXPECT_TRUE(sphere.Intersect(p, Normalize(tangent * 0.999f + Vec3f{0, 0.001f, 0})).has_value());
  EXPECT_FALSE(sphere.Intersect(p, Normalize(tangent + Vec3f{0.001f, 0, 0})).has_value());
  EXPECT_FALSE(sphere.Intersect(p, {0, -1, 0}).has_value());
  // A tiny, far sphere keeps its solid angle (no cancellation in 1 - cos).
  const AreaLight far = AreaLight::Sphere({0, 1000, 0}, 0.01f, kRadiance);
  EXPECT_NEAR(far.SolidAngle({0, 0, 0}), Pi * 1e-10, 1e-3 * Pi * 1e-10);
  EXPECT_NEAR(Length(sphere.PointSeenFrom(p) - Vec3f{1, 1.5f, -1}), 0, 1e-6);
}

TEST(RoundLight, TubeGeometry) {
  const AreaLight tube = AreaLight::Tube({-1, 1, 0}, {1, 1, 0}, 0.2f, kRadiance);
  EXPECT_EQ(tube.Shape(), LightShape::Tube);
  EXPECT_FALSE(tube.Planar());
  EXPECT_NEAR(tube.Area(), 2 * Pi * 0.2 * 2 + 4 * Pi * 0.04, 1e-5);
  EXPECT_TRUE(Near(tube.Centroid(), {0, 1, 0}));
  EXPECT_TRUE(tube.Faces({0, 0, 0}));
  EXPECT_FALSE(tube.Faces({0.5f, 1.1f, 0}));   // inside the side
  EXPECT_FALSE(tube.Faces({1.15f, 1, 0.1f}));  // inside an end
  EXPECT_TRUE(tube.Faces({1.25f, 1, 0}));
  const Vec3f p{0.5f, 0, 0};
  EXPECT_NEAR(*tube.Intersect(p, {0, 1, 0}), 0.8f, 1e-6);                             // the side
  EXPECT_NEAR(*tube.Intersect({3, 1, 0}, {-1, 0, 0}), 1.8f, 1e-6);                    // an end, head on
  EXPECT_NEAR(*tube.Intersect({1.1f, 0, 0}, {0, 1, 0}), 1 - std::sqrt(0.03f), 1e-6);  // an end's side
  EXPECT_FALSE(tube.Intersect({1.25f, 0, 0}, {0, 1, 0}).has_value());
  EXPECT_FALSE(tube.Intersect(p, {0, -1, 0}).has_value());
  EXPECT_TRUE(Near(tube.PointSeenFrom({0.5f, 0, 0}), {0.5f, 0.8f, 0}));
  EXPECT_TRUE(Near(tube.PointSeenFrom({3, 1, 0}), {1.2f, 1, 0}));
  EXPECT_TRUE(tube.ReachesAbove({0, 0, 0}, {0, 1, 0}));
  EXPECT_FALSE(tube.ReachesAbove({0, 1.3f, 0}, {0, 1, 0}));
}

// ---- The polygons of the analytic integrals ----

// The clamped-cosine integral / pi (the form factor) of the light seen from p about n, by the
// exact edge sum over the polygon PolygonSeenFrom gives.
double PolygonFormFactor(const AreaLight& light, Vec3f p, Vec3f n) {
  Vec3f v[MaxPolygonVertices];
  const int count = light.PolygonSeenFrom(p, v);
  const Frame frame = Frame::FromZ(n);
  for (int i = 0; i < count; ++i) v[i] = frame.ToLocal(v[i]);
  return ClampedCosineIntegral(v, count, light.TwoSided(), EdgeForm::Exact);
}

// A sphere entirely above the horizon: sin^2(alpha) cos(theta), alpha the silhouette's angle,
// theta the centre's from the normal (Lambert's closed form for a sphere), from the sphere's
// surface to 30 radii away. (Farther, below ~3e-3 sr, the float edge sum's rounding takes over,
// as it does for polygons: 5e-4 at 1000 radii and theta = 0.3, 5e-3 at theta = 0.7.)
TEST(RoundLight, SpherePolygonHasTheCapsFormFactor) {
  const Vec3f c{0, 0, 0};
  const AreaLight sphere = AreaLight::Sphere(c, 1, kRadiance);
  double worst = 0;
  for (const double distance : {1.001, 1.05, 1.3, 2.0, 5.0, 30.0})
    for (const double theta : {0.0, 0.3, 0.7}) {
      const double sinAlpha = 1 / distance;
      if (theta + std::asin(sinAlpha) > 1.5) continue;  // keep the cap above the horizon
      const Vec3f p{0, float(-distance), 0};
      const Vec3f n{float(std::sin(theta)), float(std::cos(theta)), 0};
      const double exact = sinAlpha * sinAlpha * std::cos(theta);
      const double e = PolygonFormFactor(sphere, p, n) / exact - 1;
      worst = std::max(worst, std::abs(e));
      EXPECT_NEAR(e, 0, 2e-5) << "distance " << distance << ", theta " << theta;
    }
  std::printf("[ figures  ] sphere polygon vs cap form factor: largest relative error %.2g\n", worst);
}

// The disk's polygon against the disk: on the axis, R^2 / (R^2 + h^2); off the axis and tilted,
// the form factor integrated over the disk itself (Simpson over its area, in double).
double DiskFormFactor(Vec3f centre, Vec3f normal, double radius, Vec3f p, Vec3f n) {
  const Frame f = Frame::FromZ(normal);
  auto integrand = [&](double r, double phi) {
    const Vec3f x = centre + (f.x * float(r * std::cos(phi)) + f.y * float(r * std::sin(phi)));
    const Vec3f d = x - p;
    const double d2 = LengthSquared(d), dist = std::sqrt(d2);
    const double cosP = std::max(0.0, double(Dot(d, n)) / dist), cosL = std::abs(double(Dot(d, normal))) / dist;
    return cosP * cosL / (3.14159265358979323846 * d2) * r;
  };
  return test::AdaptiveSimpson(
      [&](double phi) { return test::AdaptiveSimpson([&](double r) { return integrand(r, phi); }, 0, radius, 1e-10); },
      0, 2 * 3.14159265358979323846, 1e-9);
}

TEST(RoundLight, DiskPolygonHasTheDisksFormFactor) {
  double worst = 0;
  for (const double radius : {0.1, 1.0, 3.0, 10.0}) {
    const AreaLight disk = AreaLight::Disk({0, 1, 0}, {0, -1, 0}, float(radius), kRadiance, false);
    const double exact = radius * radius / (radius * radius + 1);
    const double e = PolygonFormFactor(disk, {0, 0, 0}, {0, 1, 0}) / exact - 1;
    worst = std::max(worst, std::abs(e));
    EXPECT_NEAR(e, 0, 1e-4) << "on the axis, radius " << radius;
  }
  const Vec3f centre{0.3f, 1.2f, -0.2f}, normal = Normalize(Vec3f{0.3f, -1, 0.2f});
  const AreaLight disk = AreaLight::Disk(centre, normal, 0.6f, kRadiance, false);
  for (const Vec3f p : {Vec3f{0, 0, 0}, Vec3f{1.5f, 0, 0.5f}, Vec3f{-0.5f, 0.9f, 0}}) {
    const Vec3f n = Normalize(Vec3f{0.2f, 1, 0.1f});
    const double exact = DiskFormFactor(centre, normal, 0.6, p, n);
    const double e = PolygonFormFactor(disk, p, n) / exact - 1;
    worst = std::max(worst, std::abs(e));
    EXPECT_NEAR(e, 0, 1e-3) << "off the axis, p " << p.x << " " << p.y << " " << p.z;
  }
  std::printf("[ figures  ] disk polygon vs disk form factor: largest relative error %.2g\n", worst);
}

// The tube's silhouette polygon against the capsule itself (the clamped cosine over the
// directions that meet it, by adaptive quadrature): side-on, oblique, end-on, near, far.
TEST(RoundLight, TubeSilhouetteHasTheCapsulesFormFactor) {
  const AreaLight tube = AreaLight::Tube({-0.8f, 1, 0}, {0.8f, 1, 0.3f}, 0.15f, kRadiance);
  double worst = 0;
  struct View {
    Vec3f p, n;
  };
  const View views[] = {{{0, 0, 0}, {0, 1, 0}},
                        {{0.3f, 0.5f, -0.2f}, {0, 1, 0}},
                        {{2.5f, 1.2f, 0.8f}, {-1, 0, 0}},
                        {{0, 4, 0}, {0, -1, 0}},
                        {{-1.5f, 0.7f, 1}, Normalize(Vec3f{0.6f, 0.3f, -0.5f})},
                        {{0, 0.78f, 0}, {0, 1, 0}},
                        {{0.2f, 1.3f, 0.5f}, Normalize(Vec3f{0, 0, -1})}};
  for (const View& v : views) {
    const Vec3f towards = Normalize(tube.Centroid() - v.p);
    const double exact = test::IntegrateAdaptive(
                             [&](Vec3f w) {
                               w = Normalize(w);
                               return tube.Intersect(v.p, w) ? std::max(0.0, double(Dot(w, v.n))) : 0.0;
                             },
                             test::SphereDomain::Cap(towards, 2.5), 61, 61, 1e-7) /
                         3.14159265358979;
    const double e = PolygonFormFactor(tube, v.p, v.n) / exact - 1;
    worst = std::max(worst, std::abs(e));
    std::printf("[ figures  ] tube from (%.2f %.2f %.2f): %+.2g\n", v.p.x, v.p.y, v.p.z, e);
    EXPECT_NEAR(e, 0, 3e-3) << "p " << v.p.x << " " << v.p.y << " " << v.p.z;
  }
  std::printf("[ figures  ] tube silhouette vs capsule form factor: largest relative error %.2g\n", worst);
}

// ---- Samplers ----

struct RoundCase {
  const char* name;
  AreaLight (*light)();
  Vec3f p;
  double halfAngle;  // of a cap around the light that holds every sample (radians)
};

AreaLight DiskBelow() { return AreaLight::Disk({0.2f, 1, 0}, {0, -1, 0.2f}, 0.5f, kRadiance, false); }
AreaLight DiskTwoSided() { return AreaLight::Disk({0, 1, 0}, {1, -1, 0}, 0.4f, kRadiance, true); }
AreaLight TinyDisk() { return AreaLight::Disk({0, 10, 0}, {0, -1, 0}, 0.005f, kRadiance, false); }
AreaLight SphereNear() { return AreaLight::Sphere({0, 1, 0}, 0.8f, kRadiance); }
AreaLight SphereFar() { return AreaLight::Sphere({0.5f, 3, 0.2f}, 0.3f, kRadiance); }
AreaLight TinySphere() { return AreaLight::Sphere({0, 10, 0}, 0.005f, kRadiance); }
AreaLight Tube() { return AreaLight::Tube({-0.6f, 1, 0}, {0.6f, 1.2f, 0.2f}, 0.1f, kRadiance); }

const RoundCase kRoundCases[] = {
    {"DiskBelow", DiskBelow, {0, 0, 0}, 0.6},
    {"DiskGrazing", DiskBelow, {2.5f, 0.95f, 0.3f}, 0.4},
    {"DiskTwoSidedBehind", DiskTwoSided, {0.6f, 1.8f, 0}, 0.6},
    {"TinyDisk", TinyDisk, {0.2f, 0, 0}, 0.0012},
    {"SphereNear", SphereNear, {0, 0, 0.1f}, 1.0},
    {"SphereFar", SphereFar, {0, 0, 0}, 0.2},
    {"TinySphere", TinySphere, {0.3f, 0, 0}, 0.0012},
};
constexpr int kRoundChi2Tests = 2 * int(sizeof(kRoundCases) / sizeof(kRoundCases[0]));

test::SphereDomain DomainOf(const RoundCase& c) {
  return test::SphereDomain::Cap(Normalize(c.light().Centroid() - c.p), c.halfAngle);
}

class RoundLightTest : public testing::TestWithParam<RoundCase> {};

TEST_P(RoundLightTest, SamplesLieOnTheLightWithConsistentPdf) {
  const RoundCase& c = GetParam();
  const AreaLight light = c.light();
  Rng rng(91);
  int mismatches = 0, rejected = 0;
  constexpr int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto s = light.Sample(c.p, {rng.Uniform(), rng.Uniform()});
    if (!s) {
      ++rejected;
      continue;
    }
    const float size = light.Radius();
    if (light.Shape() == LightShape::Sphere) {
      ASSERT_NEAR(Length(s->point - light.Centroid()), size, 1e-4f * size + 1e-6f * Length(light.Centroid())) << c.name;
      // The near side: the sample faces p.
      ASSERT_LE(Dot(s->point - light.Centroid(), s->wi), 1e-3f * size) << c.name;
    } else {
      ASSERT_NEAR(Dot(s->point - light.Centroid(), light.Normal()), 0, 1e-5f * (size + 1)) << c.name;
      ASSERT_LE(Length(s->point - light.Centroid()), size * (1 + 1e-5f)) << c.name;
    }
    ASSERT_NEAR(Length(s->wi), 1, 1e-5) << c.name;
    ASSERT_NEAR(Length(s->wi * s->distance + c.p - s->point), 0, 1e-5f * s->distance) << c.name;
    ASSERT_EQ(s->radiance.y, kRadiance.y) << c.name;
    const float pdf = light.PDF(c.p, s->wi);
    if (!(std::abs(s->pdf - pdf) <= 1e-3f * pdf)) ++mismatches;
    // LightFromPoint gives the same pdf.
    const LightFromPoint view(light, c.p);
    ASSERT_NEAR(view.PDF(s->wi), pdf, 1e-6f * pdf) << c.name;
  }
  EXPECT_LE(mismatches, 2) << c.name;
  EXPECT_EQ(rejected, 0) << c.name;
}

TEST_P(RoundLightTest, PdfIntegratesToOne) {
  const RoundCase& c = GetParam();
  const AreaLight light = c.light();
  const double integral =
      test::IntegrateAdaptive([&](Vec3f w) { return double(light.PDF(c.p, Normalize(w))); }, DomainOf(c), 21, 21);
  EXPECT_NEAR(integral, 1, 1e-3) << c.name;
}

TEST_P(RoundLightTest, Chi2SampleMatchesPdf) {
  const RoundCase& c = GetParam();
  const AreaLight light = c.light();
  for (const bool fromPoint : {false, true}) {
    const LightFromPoint view(light, c.p);
    Chi2Options opt;
    opt.numTests = kRoundChi2Tests;
    const Chi2Result r = Chi2Test(
        [&](Rng& rng) -> std::optional<Vec3f> {
          const Vec2f u{rng.Uniform(), rng.Uniform()};
          const auto s = fromPoint ? view.Sample(u) : light.Sample(c.p, u);
          if (!s) return std::nullopt;
          return s->wi;
        },
        [&](Vec3f w) { return double(light.PDF(c.p, Normalize(w))); }, DomainOf(c), opt);
    EXPECT_TRUE(r.passed) << c.name << (fromPoint ? " (LightFromPoint)" : "") << ": " << r.message;
  }
}

INSTANTIATE_TEST_SUITE_P(Lights, RoundLightTest, testing::ValuesIn(kRoundCases),
                         [](const testing::TestParamInfo<RoundCase>& info) { return std::string(info.param.name); });

// A tube is sampled by area over the whole capsule; a sample on the far half (facing away) is
// no sample. So PDF() integrates to the near half's share of the area, the accepted fraction.
// Near the silhouette the solid-angle pdf d^2 / (A cos) diverges (integrably): the adaptive
// quadrature of the chi-square cells cannot resolve it, so the tube's samples are checked by
// their weights instead: 1 / pdf of each sample against 1 / PDF() of its direction, summed
// (what an estimate uses; at grazing samples float rounding of the point moves the hit).
const RoundCase kTubeCases[] = {
    {"SideOn", Tube, {0, 0, 0}, 0.8},
    {"EndOn", Tube, {2.4f, 1.6f, 0.6f}, 0.3},
    {"Near", Tube, {0.1f, 0.85f, 0.05f}, 1.5},
};

class TubeSamplerTest : public testing::TestWithParam<RoundCase> {};

TEST_P(TubeSamplerTest, SampleWeightsMatchThePdf) {
  const RoundCase& c = GetParam();
  const AreaLight light = c.light();
  Rng rng(93);
  double weights = 0, difference = 0;
  int accepted = 0;
  constexpr int n = 100000;
  for (int i = 0; i < n; ++i) {
    const auto s = light.Sample(c.p, {rng.Uniform(), rng.Uniform()});
    if (!s) continue;
    ++accepted;
    const Vec3f a = light.End(0), axis = light.End(1) - a;
    const Vec3f nearest = a + axis * Clamp(Dot(s->point - a, axis) / LengthSquared(axis), 0, 1);
    ASSERT_NEAR(Length(s->point - nearest), light.Radius(), 1e-4f * light.Radius()) << c.name;
    ASSERT_LT(Dot(s->point - nearest, s->wi), 0) << c.name;  // the near side
    ASSERT_NEAR(Length(s->wi * s->distance + c.p - s->point), 0, 1e-5f * s->distance) << c.name;
    // (A direction that grazes the silhouette can round to a miss: its whole weight differs.)
    const float pdf = light.PDF(c.p, s->wi);
    weights += 1 / double(s->pdf);
    difference += pdf > 0 ? std::abs(1 / double(s->pdf) - 1 / double(pdf)) : 1 / double(s->pdf);
  }
  EXPECT_LT(difference / weights, 1e-3) << c.name;
  // E[1 / pdf] over all draws is the solid angle the tube subtends; against its silhouette's.
  const double omega = weights / n, silhouette = light.SolidAngle(c.p);
  std::printf("[ figures  ] tube %s: %.1f %% of samples on the near side, solid angle %.5f (silhouette %.5f)\n", c.name,
              100.0 * accepted / n, omega, silhouette);
  EXPECT_NEAR(omega / silhouette, 1, 0.02) << c.name;
}

TEST_P(TubeSamplerTest, PdfIntegratesToTheAcceptedFraction) {
  const RoundCase& c = GetParam();
  const AreaLight light = c.light();
  Rng rng(94);
  int accepted = 0;
  constexpr int n = 200000;
  for (int i = 0; i < n; ++i) accepted += light.Sample(c.p, {rng.Uniform(), rng.Uniform()}).has_value();
  const double integral =
      test::IntegrateStratified([&](Vec3f w) { return double(light.PDF(c.p, Normalize(w))); }, DomainOf(c), 1000);
  // (Jittered quadrature of a pdf that diverges at the silhouette: its spread is a few per cent
  // end-on, where the side is seen at grazing; seen from other places, well under 1 %.)
  EXPECT_NEAR(integral, double(accepted) / n, 0.05 * double(accepted) / n) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Lights, TubeSamplerTest, testing::ValuesIn(kTubeCases),
                         [](const testing::TestParamInfo<RoundCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace penumbra
