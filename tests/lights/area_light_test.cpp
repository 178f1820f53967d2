// Tests of AreaLight (penumbra/lights/area_light.h): validation of its polygon, ray
// intersection, solid angle, and sampling: points on the light, pdf consistency, the pdf's
// normalisation over the sphere, and chi-square tests of Sample() against PDF().
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../math/chi2.h"
#include "penumbra/lights/area_light.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/rng.h"
#include "penumbra/math/sampling.h"

namespace penumbra {
namespace {

using test::Chi2Options;
using test::Chi2Result;
using test::Chi2Test;

const Vec3f kRadiance{2, 3, 4};

std::vector<Vec3f> RegularPolygon(int n, Vec3f centre, float radius, float phase = 0.3f) {
  std::vector<Vec3f> v;
  for (int i = 0; i < n; ++i) {
    const float a = phase + TwoPi * i / n;
    v.push_back(centre + Vec3f{radius * std::cos(a), radius * std::sin(a), 0});
  }
  return v;
}

// Lights in the plane z = 1 facing down (-z), seen mostly from below.
std::vector<Vec3f> Rectangle() { return {{-1, -0.5f, 1}, {-1, 0.5f, 1}, {1, 0.5f, 1}, {1, -0.5f, 1}}; }
std::vector<Vec3f> Triangle() { return {{-1, -0.8f, 1}, {0.2f, 1, 1}, {1.2f, -0.6f, 1}}; }
std::vector<Vec3f> Quad() {
  return {{-1, -0.6f, 1}, {-0.7f, 0.9f, 1}, {1.1f, 0.5f, 1}, {0.8f, -0.7f, 1}};
}  // not a rectangle
std::vector<Vec3f> Pentagon() {
  std::vector<Vec3f> v = RegularPolygon(5, {0.1f, 0, 1}, 0.9f);
  return {v.rbegin(), v.rend()};  // clockwise seen from +z: the normal is -z
}
// 1 cm square 10 m away: 1e-6 sr, sampled by area.
std::vector<Vec3f> TinyFar() {
  return {{-0.005f, -0.005f, 10}, {-0.005f, 0.005f, 10}, {0.005f, 0.005f, 10}, {0.005f, -0.005f, 10}};
}

double NumericalSolidAngle(Vec3f p, const std::vector<Vec3f>& v) {
  return test::IntegrateAdaptive([&](Vec3f w) { return test::RayHitsConvexPolygon(p, v, w) ? 1.0 : 0.0; },
                                 test::PolygonDomain(p, v), 21, 21);
}

// Whether x lies on the polygon: in its plane and inside every edge, to a tolerance relative to
// the light's size, plus the float resolution of its coordinates.
bool OnPolygon(const AreaLight& light, Vec3f x, float relTol) {
  const std::vector<Vec3f>& v = light.Vertices();
  float coordinates = 0;
  for (const Vec3f& q : v) coordinates = std::max({coordinates, std::abs(q.x), std::abs(q.y), std::abs(q.z)});
  const float tol = relTol * std::sqrt(light.Area()) + 5e-7f * coordinates;
  if (std::abs(Dot(x - v[0], light.Normal())) > tol) return false;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec3f e = v[(i + 1) % v.size()] - v[i];
    if (Dot(Cross(e, x - v[i]), light.Normal()) < -tol * Length(e)) return false;
  }
  return true;
}

// ---- Validation ----

TEST(AreaLight, RejectsInvalidPolygons) {
  auto make = [](std::vector<Vec3f> v, Vec3f radiance = kRadiance) {
    AreaLight light(std::move(v), radiance, false);
  };
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  EXPECT_THROW(make({{0, 0, 0}, {1, 0, 0}}), std::invalid_argument);                                // too few
  EXPECT_THROW(make(RegularPolygon(MaxPolygonVertices + 1, {0, 0, 0}, 1)), std::invalid_argument);  // too many
  EXPECT_THROW(make({{0, 0, 0}, {1, 0, 0}, {1, 1, 0.1f}, {0, 1, 0}}), std::invalid_argument);       // not planar
  EXPECT_THROW(make({{0, 0, 0}, {2, 0, 0}, {0.5f, 0.5f, 0}, {0, 2, 0}}), std::invalid_argument);    // a dart
  EXPECT_THROW(make({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}), std::invalid_argument);                     // collinear
  EXPECT_THROW(make({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}), std::invalid_argument);          // a point
  EXPECT_THROW(make({{0, 0, 0}, {1, nan, 0}, {0, 1, 0}}), std::invalid_argument);                   // NaN
  EXPECT_THROW(make({{0, 0, 0}, {1, 0, 0}, {0, inf, 0}}), std::invalid_argument);                   // infinite
  EXPECT_THROW(make(Rectangle(), {1, -0.1f, 1}), std::invalid_argument);                            // negative
  EXPECT_THROW(make(Rectangle(), {1, nan, 1}), std::invalid_argument);
  EXPECT_THROW(make(Rectangle(), {inf, 1, 1}), std::invalid_argument);
  // A pentagram: every turn has the same sign, but the boundary winds twice around its centre.
  const std::vector<Vec3f> p = RegularPolygon(5, {0, 0, 0}, 1);
  EXPECT_THROW(make({p[0], p[2], p[4], p[1], p[3]}), std::invalid_argument);
  // Valid ones.
  EXPECT_NO_THROW(make(Rectangle()));
  EXPECT_NO_THROW(make(Pentagon()));
  EXPECT_NO_THROW(make(RegularPolygon(MaxPolygonVertices, {0, 0, 3}, 2)));
  EXPECT_NO_THROW(make(Rectangle(), Vec3f(0)));  // black is allowed
  EXPECT_NO_THROW(make(TinyFar()));
}

TEST(AreaLight, Geometry) {
  const AreaLight rect(Rectangle(), kRadiance, false);
  EXPECT_TRUE(rect.IsRectangle());
  EXPECT_NEAR(rect.Area(), 2, 1e-6);
  EXPECT_NEAR(rect.Normal().z, -1, 1e-6);  // clockwise seen from +z
  EXPECT_NEAR(Length(rect.Centroid() - Vec3f{0, 0, 1}), 0, 1e-6);
  const AreaLight quad(Quad(), kRadiance, false);
  EXPECT_FALSE(quad.IsRectangle());
  // A rotated, tilted rectangle is still a rectangle.
  const Vec3f c{1, 2, 3}, u{0.6f, 0.8f, 0}, w{-0.48f, 0.36f, 0.8f};
  const AreaLight tilted({c, c + u * 2, c + u * 2 + w, c + w}, kRadiance, true);
  EXPECT_TRUE(tilted.IsRectangle());
  EXPECT_NEAR(tilted.Area(), 2, 1e-5);
  EXPECT_NEAR(Dot(tilted.Normal(), Normalize(Cross(u, w))), 1, 1e-5);
  const AreaLight pentagon(Pentagon(), kRadiance, false);
  EXPECT_NEAR(pentagon.Area(), 2.5 * 0.81 * std::sin(2 * 3.14159265 / 5), 1e-5);
}

TEST(AreaLight, FacesOnlyFromTheFront) {
  const AreaLight one(Rectangle(), kRadiance, false), two(Rectangle(), kRadiance, true);
  EXPECT_TRUE(one.Faces({0.3f, 0.2f, 0}));   // below: in front (normal -z)
  EXPECT_FALSE(one.Faces({0.3f, 0.2f, 2}));  // above: behind
  EXPECT_FALSE(one.Faces({5, 0, 1}));        // in the plane
  EXPECT_TRUE(two.Faces({0.3f, 0.2f, 2}));
  EXPECT_TRUE(two.Faces({0.3f, 0.2f, 0}));
  // wi is the direction from the receiver to the light: going up, it meets the front (-z).
  EXPECT_EQ(one.EmittedFrom(Vec3f{0}, {0, 0, 1}).y, kRadiance.y);
  EXPECT_EQ(one.EmittedFrom(Vec3f{0}, Normalize(Vec3f{0.1f, 0, 1})).y, kRadiance.y);
  EXPECT_EQ(MaxComponent(one.EmittedFrom(Vec3f{0}, {0, 0, -1})), 0);  // going down, it meets the back
  EXPECT_EQ(two.EmittedFrom(Vec3f{0}, {0, 0, -1}).z, kRadiance.z);
}

TEST(AreaLight, Intersect) {
  const AreaLight rect(Rectangle(), kRadiance, false);
  const Vec3f p{0.2f, 0.1f, 0};
  // Straight up, and obliquely, through the inside.
  auto t = rect.Intersect(p, {0, 0, 1});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 1, 1e-6);
  const Vec3f toCorner = Vec3f{0.9f, 0.45f, 1} - p;
  t = rect.Intersect(p, Normalize(toCorner));
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, Length(toCorner), 1e-5);
  // Misses: outside the rectangle, parallel to its plane, pointing away.
  EXPECT_FALSE(rect.Intersect(p, Normalize(Vec3f{1.1f, 0, 1} - p)));
  EXPECT_FALSE(rect.Intersect(p, Normalize(Vec3f{0, 0.6f, 1} - p)));
  EXPECT_FALSE(rect.Intersect(p, {1, 0, 0}));
  EXPECT_FALSE(rect.Intersect(p, {0, 0, -1}));
  // The geometry is hit from behind too (Faces and EmittedFrom handle sidedness).
  t = rect.Intersect({0, 0, 3}, {0, 0, -1});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2, 1e-6);
  // Just inside and just outside an edge of the pentagon.
  const AreaLight pentagon(Pentagon(), kRadiance, false);
  const std::vector<Vec3f>& v = pentagon.Vertices();
  const Vec3f mid = (v[1] + v[2]) * 0.5f, inward = Normalize(pentagon.Centroid() - mid);
  EXPECT_TRUE(pentagon.Intersect(p, Normalize(mid + inward * 1e-3f - p)));
  EXPECT_FALSE(pentagon.Intersect(p, Normalize(mid - inward * 1e-3f - p)));
}

// ---- Solid angle ----

TEST(AreaLight, SolidAngleClosedForm) {
  // A 2a x 2a square seen on its axis from distance d: 4 asin(a^2 / (a^2 + d^2)).
  const float a = 0.5f, d = 0.8f;
  const AreaLight square({{-a, -a, d}, {-a, a, d}, {a, a, d}, {a, -a, d}}, kRadiance, false);
  EXPECT_NEAR(square.SolidAngle({0, 0, 0}), 4 * std::asin(a * a / (a * a + d * d)), 1e-6);
  // Zero from within its plane.
  EXPECT_EQ(square.SolidAngle({3, 0, d}), 0);
}

struct LightCase {
  const char* name;
  std::vector<Vec3f> (*vertices)();
  Vec3f p;
  bool twoSided;
  // Fraction of samples allowed at directions of zero pdf: the 1 cm lights 10 m away sit at
  // coordinates whose float spacing (1e-6) is 1e-4 of their size, so points sampled on an edge
  // round to either side of it about 5e-5 of the time.
  double zeroFraction = 1e-5;
};
const LightCase kLightCases[] = {
    {"RectangleBelow", Rectangle, {0.3f, 0.2f, 0}, false},
    {"RectangleGrazing", Rectangle, {0.2f, 3, 0.97f}, false},
    {"RectangleBehindTwoSided", Rectangle, {-0.4f, 0.3f, 1.6f}, true},
    {"Triangle", Triangle, {0.5f, -0.3f, 0.2f}, false},
    {"Quad", Quad, {-0.8f, 1.5f, 0.4f}, false},
    {"PentagonNear", Pentagon, {0.2f, 0.1f, 0.9f}, false},
    {"PentagonSide", Pentagon, {2.5f, -1, 0.2f}, true},
    {"TinyFar", TinyFar, {0.3f, -0.2f, 0}, false, 2e-4},
    {"TinyFarGrazing", TinyFar, {0, 3, 9.5f}, false, 2e-4},
};

class AreaLightTest : public testing::TestWithParam<LightCase> {};

TEST_P(AreaLightTest, SolidAngleMatchesNumericalIntegration) {
  const LightCase& c = GetParam();
  const AreaLight light(c.vertices(), kRadiance, c.twoSided);
  const double numerical = NumericalSolidAngle(c.p, light.Vertices());
  EXPECT_NEAR(light.SolidAngle(c.p), numerical, 1e-4 * numerical) << c.name;
}

TEST_P(AreaLightTest, SamplesLieOnTheLightWithConsistentPdf) {
  const LightCase& c = GetParam();
  const AreaLight light(c.vertices(), kRadiance, c.twoSided);
  Rng rng(81);
  int produced = 0, pdfMismatches = 0;
  constexpr int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto s = light.Sample(c.p, {rng.Uniform(), rng.Uniform()});
    if (!s) continue;
    ++produced;
    ASSERT_TRUE(OnPolygon(light, s->point, 1e-4f)) << c.name;
    ASSERT_NEAR(Length(s->wi), 1, 1e-5) << c.name;
    ASSERT_NEAR(s->distance, Length(s->point - c.p), 1e-5f * s->distance) << c.name;
    ASSERT_NEAR(Length(s->wi * s->distance + c.p - s->point), 0, 1e-5f * s->distance) << c.name;
    ASSERT_EQ(s->radiance.y, light.EmittedFrom(s->point, s->wi).y) << c.name;
    ASSERT_GT(s->pdf, 0) << c.name;
    // PDF() re-finds the light along wi; a point on the boundary can round to a miss.
    const float pdf = light.PDF(c.p, s->wi);
    if (!(std::abs(s->pdf - pdf) <= 1e-3f * pdf)) ++pdfMismatches;
  }
  EXPECT_EQ(produced, n) << c.name;
  EXPECT_LE(pdfMismatches, std::max(2.0, 2 * c.zeroFraction * n)) << c.name;
}

TEST_P(AreaLightTest, PdfIntegratesToOne) {
  const LightCase& c = GetParam();
  const AreaLight light(c.vertices(), kRadiance, c.twoSided);
  const double integral = test::IntegrateAdaptive([&](Vec3f w) { return double(light.PDF(c.p, w)); },
                                                  test::PolygonDomain(c.p, light.Vertices()), 21, 21);
  EXPECT_NEAR(integral, 1, 1e-3) << c.name;
}

// Chi-square tests of this file, for the Sidak correction.
constexpr int kLightChi2Tests = int(sizeof(kLightCases) / sizeof(kLightCases[0]));

TEST_P(AreaLightTest, Chi2SampleMatchesPdf) {
  const LightCase& c = GetParam();
  const AreaLight light(c.vertices(), kRadiance, c.twoSided);
  Chi2Options opt;
  opt.numTests = kLightChi2Tests;
  opt.zeroFraction = c.zeroFraction;
  const Chi2Result r = Chi2Test(
      [&](Rng& rng) -> std::optional<Vec3f> {
        const auto s = light.Sample(c.p, {rng.Uniform(), rng.Uniform()});
        if (!s) return std::nullopt;
        return s->wi;
      },
      [&](Vec3f w) { return double(light.PDF(c.p, w)); }, test::PolygonDomain(c.p, light.Vertices()), opt);
  EXPECT_TRUE(r.passed) << c.name << ": " << r.message;
}

// LightFromPoint (the set-up shared by a shading point's samples) draws the same distribution:
// chi-square against its own pdf, which matches AreaLight's up to the solid angle's precision.
TEST_P(AreaLightTest, LightFromPointMatchesItsPdf) {
  const LightCase& c = GetParam();
  const AreaLight light(c.vertices(), kRadiance, c.twoSided);
  const LightFromPoint view(light, c.p);
  EXPECT_NEAR(view.SolidAngle(), light.SolidAngle(c.p), 1e-4 * light.SolidAngle(c.p) + 1e-9) << c.name;
  // The sample's pdf is PDF()'s (up to boundary points that round to a miss, as above).
  Rng rng(82);
  int pdfMismatches = 0;
  constexpr int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto s = view.Sample({rng.Uniform(), rng.Uniform()});
    ASSERT_TRUE(s.has_value()) << c.name;
    const float pdf = view.PDF(s->wi);
    if (!(std::abs(s->pdf - pdf) <= 1e-3f * pdf)) ++pdfMismatches;
  }
  EXPECT_LE(pdfMismatches, std::max(2.0, 2 * c.zeroFraction * n)) << c.name;
  Chi2Options opt;
  opt.numTests = kLightChi2Tests;
  opt.zeroFraction = c.zeroFraction;
  const Chi2Result r = Chi2Test(
      [&](Rng& rng) -> std::optional<Vec3f> {
        const auto s = view.Sample({rng.Uniform(), rng.Uniform()});
        if (!s) return std::nullopt;
        return s->wi;
      },
      [&](Vec3f w) { return double(view.PDF(Normalize(w))); }, test::PolygonDomain(c.p, light.Vertices()), opt);
  EXPECT_TRUE(r.passed) << c.name << ": " << r.message;
}

INSTANTIATE_TEST_SUITE_P(Lights, AreaLightTest, testing::ValuesIn(kLightCases),
                         [](const testing::TestParamInfo<LightCase>& info) { return std::string(info.param.name); });

// ---- Sidedness ----

TEST(AreaLight, OneSidedLightsSendNothingBackwards) {
  const AreaLight one(Rectangle(), kRadiance, false), two(Rectangle(), kRadiance, true);
  const Vec3f behind{0.2f, -0.1f, 1.8f};
  Rng rng(91);
  for (int i = 0; i < 1000; ++i) {
    const Vec2f u{rng.Uniform(), rng.Uniform()};
    EXPECT_FALSE(one.Sample(behind, u));
    const auto s = two.Sample(behind, u);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->radiance.x, kRadiance.x);
    EXPECT_GT(s->pdf, 0);
    EXPECT_EQ(one.PDF(behind, s->wi), 0);
    EXPECT_FLOAT_EQ(two.PDF(behind, s->wi), s->pdf);
  }
  // From within the plane there is nothing to sample.
  EXPECT_FALSE(two.Sample({3, 0, 1}, {0.5f, 0.5f}));
}

TEST(AreaLight, CollinearVerticesAreHarmless) {
  // A square with an extra vertex in the middle of its first edge: a fan triangle of zero area.
  const AreaLight light({{-1, -1, 1}, {-1, 0, 1}, {-1, 1, 1}, {1, 1, 1}, {1, -1, 1}}, kRadiance, false);
  const Vec3f p{0.3f, 0.2f, 0};
  EXPECT_NEAR(light.SolidAngle(p), NumericalSolidAngle(p, light.Vertices()), 1e-4);
  Rng rng(101);
  for (int i = 0; i < 5000; ++i) {
    const auto s = light.Sample(p, {rng.Uniform(), rng.Uniform()});
    ASSERT_TRUE(s);
    ASSERT_TRUE(OnPolygon(light, s->point, 1e-4f));
  }
}

}  // namespace
}  // namespace penumbra
