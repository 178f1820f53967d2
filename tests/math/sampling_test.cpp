// Tests of the warps in penumbra/math/sampling.h: each sampler against its pdf (chi-square),
// each solid angle against numerical integration and closed forms, and the points that the
// solid-angle samplers return against the shapes they sample.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "chi2.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/rng.h"
#include "penumbra/math/sampling.h"

namespace penumbra {
namespace {

using test::Chi2Options;
using test::Chi2Result;
using test::Chi2Test;
using test::SphereDomain;

// Chi-square tests in this file, for the Sidak correction: 1 cosine hemisphere,
// kTriangleCases spherical triangles, kRectangleCases spherical rectangles.
constexpr int kTriangleCases = 5;
constexpr int kRectangleCases = 6;
constexpr int kSamplingChi2Tests = 1 + kTriangleCases + kRectangleCases;

Vec2f Next2D(Rng& rng) { return {rng.Uniform(), rng.Uniform()}; }

// Solid angle by adaptive quadrature of the indicator of the polygon's cone over a box that
// holds it (independent of the library's ray-polygon code).
double NumericalSolidAngle(Vec3f p, const std::vector<Vec3f>& polygon) {
  return test::IntegrateAdaptive([&](Vec3f w) { return test::RayHitsConvexPolygon(p, polygon, w) ? 1.0 : 0.0; },
                                 test::PolygonDomain(p, polygon), 21, 21);
}

// ---- Disk and cosine hemisphere ----

TEST(Sampling, ConcentricDiskIsUniformAndInside) {
  // Equal-area bins: 8 rings of equal area (r^2 in [k/8, (k+1)/8)) times 16 sectors.
  constexpr int rings = 8, sectors = 16, n = 200000;
  std::vector<int> counts(rings * sectors, 0);
  Rng rng(11);
  for (int i = 0; i < n; ++i) {
    const Vec2f d = SampleUniformDiskConcentric(Next2D(rng));
    const float r2 = d.x * d.x + d.y * d.y;
    ASSERT_LE(r2, 1 + 1e-6f);
    float phi = std::atan2(d.y, d.x);
    if (phi < 0) phi += TwoPi;
    const int ring = std::min(int(r2 * rings), rings - 1), sector = std::min(int(phi / TwoPi * sectors), sectors - 1);
    ++counts[ring * sectors + sector];
  }
  double chi2 = 0;
  const double e = double(n) / counts.size();
  for (int c : counts) chi2 += (c - e) * (c - e) / e;
  EXPECT_GT(test::Chi2PValue(chi2, counts.size() - 1), 0.01) << chi2;
  // The square's centre goes to the centre, its edges to the circle.
  const Vec2f centre = SampleUniformDiskConcentric({0.5f, 0.5f});
  EXPECT_EQ(centre.x, 0);
  EXPECT_EQ(centre.y, 0);
  for (Vec2f u : {Vec2f{0, 0.3f}, Vec2f{1, 0.9f}, Vec2f{0.2f, 0}, Vec2f{0.7f, 1}}) {
    const Vec2f d = SampleUniformDiskConcentric(u);
    EXPECT_NEAR(d.x * d.x + d.y * d.y, 1, 1e-5);
  }
}

TEST(SamplingChi2, CosineHemisphere) {
  Chi2Options opt;
  opt.numTests = kSamplingChi2Tests;
  const Chi2Result r = Chi2Test([](Rng& rng) { return std::optional<Vec3f>(SampleCosineHemisphere(Next2D(rng))); },
                                [](Vec3f w) { return double(CosineHemispherePDF(w.z)); }, SphereDomain::Sphere(), opt);
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_NEAR(r.pdfIntegral, 1, 1e-5);
}

TEST(Sampling, CosineHemisphereIsUnitAndUpper) {
  Rng rng(3);
  for (int i = 0; i < 10000; ++i) {
    const Vec3f w = SampleCosineHemisphere(Next2D(rng));
    ASSERT_NEAR(Length(w), 1, 1e-5);
    ASSERT_GE(w.z, 0);
  }
  EXPECT_EQ(CosineHemispherePDF(-0.2f), 0);
  EXPECT_FLOAT_EQ(CosineHemispherePDF(1), InvPi);
}

// ---- Spherical triangles ----

struct TriangleCase {
  const char* name;
  Vec3f p, a, b, c;
};

// Near (about a steradian), far (0.01 sr), very far (just above the 1e-3 sr below which the
// lights switch to area sampling), grazing (p 2 cm off the triangle's plane) and wide
// (p close to a large triangle, nearly a hemisphere: 1 + a.b + b.c + c.a < 0).
const TriangleCase kTriangles[kTriangleCases] = {
    {"Near", {0, 0, 0}, {-1, -0.5f, 1}, {1.2f, -0.3f, 0.8f}, {0.1f, 1, 1.1f}},
    {"Far", {0.3f, -0.2f, 0.1f}, {-1, -0.5f, 8}, {1.2f, -0.3f, 7.6f}, {0.1f, 1, 8.2f}},
    {"VeryFar", {0, 0, 0}, {-1, -0.5f, 20}, {1.2f, -0.3f, 19.6f}, {0.1f, 1, 20.2f}},
    {"Grazing", {3, 0.2f, 0.02f}, {-1, -1, 0}, {1, -1, 0}, {0, 1.5f, 0}},
    {"Wide", {0.1f, 0.05f, 0.05f}, {-3, -2, 0}, {3, -2.5f, 0}, {0.2f, 4, 0}},
};

class SphericalTriangleTest : public testing::TestWithParam<TriangleCase> {};

TEST(SphericalTriangle, SolidAngleClosedForms) {
  // An octant from the origin.
  EXPECT_NEAR(SphericalTriangleArea({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), Pi / 2, 1e-6);
  // Half a cube face from the cube's centre: (4 pi / 6) / 2.
  EXPECT_NEAR(SphericalTriangleArea({0, 0, 0}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}), Pi / 3, 1e-6);
  // A face of a regular tetrahedron from its centre: 4 pi / 4.
  const Vec3f t0{1, 1, 1}, t1{1, -1, -1}, t2{-1, 1, -1}, t3{-1, -1, 1};
  EXPECT_NEAR(SphericalTriangleArea({0, 0, 0}, t0, t1, t2), Pi, 1e-5);
  EXPECT_NEAR(SphericalTriangleArea({0, 0, 0}, t1, t3, t2), Pi, 1e-5);
  // Half of an a x b rectangle whose corner is the foot of the perpendicular from p at height d:
  // the rectangle subtends atan(a b / (d sqrt(a^2 + b^2 + d^2))); a square splits into equal halves.
  const float a = 0.7f, d = 1.3f;
  const double square = std::atan(double(a) * a / (d * std::sqrt(2.0 * a * a + d * d)));
  EXPECT_NEAR(SphericalTriangleArea({0, 0, 0}, {0, 0, d}, {a, 0, d}, {a, a, d}), square / 2, 1e-6);
  // A small far triangle: area * cos / distance^2, to first order.
  const float dist = 50;
  EXPECT_NEAR(SphericalTriangleArea({0, 0, 0}, {0, 0, dist}, {0.1f, 0, dist}, {0, 0.1f, dist}) * dist * dist, 0.005,
              1e-5);
  // Neither winding nor the order of the vertices matters.
  const Vec3f p{0.2f, 0.1f, -0.3f}, va{1, 0, 1}, vb{0, 2, 1.5f}, vc{-1, -0.5f, 0.8f};
  const float omega = SphericalTriangleArea(p, va, vb, vc);
  EXPECT_FLOAT_EQ(SphericalTriangleArea(p, vb, va, vc), omega);
  EXPECT_FLOAT_EQ(SphericalTriangleArea(p, vc, va, vb), omega);
}

TEST_P(SphericalTriangleTest, SolidAngleMatchesNumericalIntegration) {
  const TriangleCase& t = GetParam();
  const double numerical = NumericalSolidAngle(t.p, {t.a, t.b, t.c});
  const double omega = SphericalTriangleArea(t.p, t.a, t.b, t.c);
  EXPECT_NEAR(omega, numerical, 1e-3 * numerical + 1e-7) << t.name;
}

TEST_P(SphericalTriangleTest, SamplesLieOnTheTriangle) {
  const TriangleCase& t = GetParam();
  const float omega = SphericalTriangleArea(t.p, t.a, t.b, t.c);
  const Vec3f e1 = t.b - t.a, e2 = t.c - t.a, n = Cross(e1, e2);
  const float scale = std::max(Length(e1), Length(e2));
  Rng rng(5);
  int produced = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto s = SampleSphericalTriangle(t.p, t.a, t.b, t.c, Next2D(rng));
    if (!s) continue;
    ++produced;
    // In the plane, with barycentric coordinates in [0, 1] (to float tolerance).
    const Vec3f q = s->point - t.a;
    ASSERT_NEAR(Dot(q, n) / Length(n), 0, 1e-5f * scale) << t.name;
    const float d11 = Dot(e1, e1), d12 = Dot(e1, e2), d22 = Dot(e2, e2), q1 = Dot(q, e1), q2 = Dot(q, e2);
    const float det = d11 * d22 - d12 * d12;
    const float beta = (d22 * q1 - d12 * q2) / det, gamma = (d11 * q2 - d12 * q1) / det;
    ASSERT_GE(beta, -1e-4f) << t.name;
    ASSERT_GE(gamma, -1e-4f) << t.name;
    ASSERT_LE(beta + gamma, 1 + 1e-4f) << t.name;
    // Uniform in solid angle: pdf = 1 / solid angle (Girard's area vs Van Oosterom's).
    ASSERT_NEAR(s->pdf * omega, 1, 2e-3) << t.name;
  }
  EXPECT_EQ(produced, 20000) << t.name;
}

TEST_P(SphericalTriangleTest, Chi2UniformInSolidAngle) {
  const TriangleCase& t = GetParam();
  const std::vector<Vec3f> tri{t.a, t.b, t.c};
  const double omega = SphericalTriangleArea(t.p, t.a, t.b, t.c);
  Chi2Options opt;
  opt.numTests = kSamplingChi2Tests;
  const Chi2Result r = Chi2Test(
      [&](Rng& rng) -> std::optional<Vec3f> {
        const auto s = SampleSphericalTriangle(t.p, t.a, t.b, t.c, Next2D(rng));
        if (!s) return std::nullopt;
        return s->point - t.p;
      },
      [&](Vec3f w) { return test::RayHitsConvexPolygon(t.p, tri, w) ? 1 / omega : 0.0; }, test::PolygonDomain(t.p, tri),
      opt);
  EXPECT_TRUE(r.passed) << t.name << ": " << r.message;
}

TEST(SphericalTriangle, DegenerateTrianglesGiveNoSample) {
  // Collinear vertices, and p in the plane of the triangle: zero solid angle.
  EXPECT_FALSE(SampleSphericalTriangle({0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, 3}, {0.5f, 0.5f}));
  EXPECT_FALSE(SampleSphericalTriangle({5, 0, 0}, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, {0.5f, 0.5f}));
  EXPECT_EQ(SphericalTriangleArea({5, 0, 0}, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}), 0);
}

INSTANTIATE_TEST_SUITE_P(Configurations, SphericalTriangleTest, testing::ValuesIn(kTriangles),
                         [](const testing::TestParamInfo<TriangleCase>& info) { return std::string(info.param.name); });

// ---- Spherical rectangles ----

struct RectangleCase {
  const char* name;
  Vec3f p, corner, edgeU, edgeV;
  std::vector<Vec3f> Polygon() const { return {corner, corner + edgeU, corner + edgeU + edgeV, corner + edgeV}; }
};

// Above the plane, below it (the local frame flips z), off to the side (no perpendicular foot on
// the rectangle), grazing, a tilted rectangle whose edges are not along the world axes, and a
// far one (1.4e-3 sr, just above the 1e-3 sr below which lights switch to area sampling).
const RectangleCase kRectangles[kRectangleCases] = {
    {"Above", {0.3f, 0.2f, 1}, {-1, -0.5f, 0}, {2, 0, 0}, {0, 1, 0}},
    {"Below", {0.3f, 0.2f, -0.7f}, {-1, -0.5f, 0}, {2, 0, 0}, {0, 1, 0}},
    {"Side", {3, 2, 0.5f}, {-1, -0.5f, 0}, {2, 0, 0}, {0, 1, 0}},
    {"Grazing", {0, 3, 0.02f}, {-1, -0.5f, 0}, {2, 0, 0}, {0, 1, 0}},
    {"Tilted", {0.5f, -1, 0.2f}, {1, 1, 1}, {0.6f, 0.8f, 0}, {-0.48f, 0.36f, 0.8f}},
    {"VeryFar", {0.1f, 0.1f, 25}, {-0.5f, -0.4f, 0}, {1, 0, 0}, {0, 0.9f, 0}},
};

class SphericalRectangleTest : public testing::TestWithParam<RectangleCase> {};

TEST(SphericalRectangle, SolidAngleClosedForm) {
  // A rectangle with a corner at the foot of the perpendicular: atan(a b / (d sqrt(a^2+b^2+d^2))).
  const float a = 1.5f, b = 0.4f, d = 0.8f;
  const SphericalRectangle rect({0, 0, 0}, {0, 0, d}, {a, 0, 0}, {0, b, 0});
  EXPECT_NEAR(rect.SolidAngle(), std::atan(a * b / (d * std::sqrt(a * a + b * b + d * d))), 1e-6);
  // A cube face from the centre: 4 pi / 6.
  const SphericalRectangle face({0, 0, 0}, {-1, -1, 1}, {2, 0, 0}, {0, 2, 0});
  EXPECT_NEAR(face.SolidAngle(), 2 * Pi / 3, 1e-6);
}

TEST_P(SphericalRectangleTest, SolidAngleMatchesTrianglesAndIntegration) {
  const RectangleCase& c = GetParam();
  const SphericalRectangle rect(c.p, c.corner, c.edgeU, c.edgeV);
  const std::vector<Vec3f> v = c.Polygon();
  const double halves =
      double(SphericalTriangleArea(c.p, v[0], v[1], v[2])) + SphericalTriangleArea(c.p, v[0], v[2], v[3]);
  EXPECT_NEAR(rect.SolidAngle(), halves, 1e-5 * halves + 1e-6) << c.name;
  const double numerical = NumericalSolidAngle(c.p, v);
  EXPECT_NEAR(rect.SolidAngle(), numerical, 1e-3 * numerical) << c.name;
}

TEST_P(SphericalRectangleTest, SamplesLieOnTheRectangle) {
  const RectangleCase& c = GetParam();
  const SphericalRectangle rect(c.p, c.corner, c.edgeU, c.edgeV);
  const Vec3f n = Normalize(Cross(c.edgeU, c.edgeV));
  const float scale = std::max(Length(c.edgeU), Length(c.edgeV));
  Rng rng(9);
  for (int i = 0; i < 20000; ++i) {
    const Vec3f q = rect.Sample(Next2D(rng)) - c.corner;
    ASSERT_TRUE(IsFinite(q)) << c.name;
    ASSERT_NEAR(Dot(q, n), 0, 1e-5f * scale) << c.name;
    const float su = Dot(q, c.edgeU) / LengthSquared(c.edgeU), sv = Dot(q, c.edgeV) / LengthSquared(c.edgeV);
    ASSERT_GE(su, -1e-5f) << c.name;
    ASSERT_LE(su, 1 + 1e-5f) << c.name;
    ASSERT_GE(sv, -1e-5f) << c.name;
    ASSERT_LE(sv, 1 + 1e-5f) << c.name;
  }
  // The corners of the unit square go to the corners of the rectangle.
  const std::vector<Vec3f> v = c.Polygon();
  auto nearestCorner = [&](Vec3f x) {
    float best = 1e30f;
    for (const Vec3f& corner : v) best = std::min(best, Length(x - corner));
    return best;
  };
  for (Vec2f u :
       {Vec2f{0, 0}, Vec2f{OneMinusEpsilon, 0}, Vec2f{0, OneMinusEpsilon}, Vec2f{OneMinusEpsilon, OneMinusEpsilon}})
    EXPECT_LT(nearestCorner(rect.Sample(u)), 2e-3f * scale) << c.name << " u " << u.x << " " << u.y;
}

TEST_P(SphericalRectangleTest, Chi2UniformInSolidAngle) {
  const RectangleCase& c = GetParam();
  const SphericalRectangle rect(c.p, c.corner, c.edgeU, c.edgeV);
  const std::vector<Vec3f> v = c.Polygon();
  const double omega = rect.SolidAngle();
  Chi2Options opt;
  opt.numTests = kSamplingChi2Tests;
  const Chi2Result r = Chi2Test([&](Rng& rng) { return std::optional<Vec3f>(rect.Sample(Next2D(rng)) - c.p); },
                                [&](Vec3f w) { return test::RayHitsConvexPolygon(c.p, v, w) ? 1 / omega : 0.0; },
                                test::PolygonDomain(c.p, v), opt);
  EXPECT_TRUE(r.passed) << c.name << ": " << r.message;
}

INSTANTIATE_TEST_SUITE_P(Configurations, SphericalRectangleTest, testing::ValuesIn(kRectangles),
                         [](const testing::TestParamInfo<RectangleCase>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace penumbra
