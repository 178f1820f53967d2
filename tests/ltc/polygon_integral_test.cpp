// The clamped-cosine polygon integral against brute-force numerical integration.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "penumbra/ltc/polygon_integral.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/rng.h"

namespace penumbra {
namespace {

// Integral of max(0, cos theta)/pi over the polygon (relative to the origin, normal +z),
// seen from the origin, as an area integral: sum over a fine midpoint-rule grid on each
// fan triangle of max(0, z)/pi * |cos theta_light| / r^2 dA, in double. Two-sided.
double BruteForce(const std::vector<Vec3f>& poly, int n = 600) {
  double sum = 0;
  for (size_t t = 1; t + 1 < poly.size(); ++t) {
    const double a[3] = {poly[0].x, poly[0].y, poly[0].z};
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = double(poly[t][k]) - a[k];
      e2[k] = double(poly[t + 1][k]) - a[k];
    }
    const double nrm[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double area2 = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    // Midpoints of the n^2 sub-triangles of a regular subdivision (each of area area2 / (2 n^2)).
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n - i; ++j)
        for (int up = 0; up < (j < n - i - 1 ? 2 : 1); ++up) {
          const double u = up == 0 ? (i + 1.0 / 3) / n : (i + 2.0 / 3) / n;
          const double v = up == 0 ? (j + 1.0 / 3) / n : (j + 2.0 / 3) / n;
          double p[3];
          for (int k = 0; k < 3; ++k) p[k] = a[k] + u * e1[k] + v * e2[k];
          const double r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
          const double r = std::sqrt(r2);
          const double cosSurface = std::max(0.0, p[2] / r);
          const double cosLight = std::abs(p[0] * nrm[0] + p[1] * nrm[1] + p[2] * nrm[2]) / (r * area2);
          sum += cosSurface / 3.14159265358979323846 * cosLight / r2 * (area2 / (2.0 * n * n));
        }
  }
  return sum;
}

std::vector<Vec3f> Square(Vec3f centre, Vec3f u, Vec3f v) {
  return {centre - u - v, centre + u - v, centre + u + v, centre - u + v};
}

// The midpoint rule's error is O(h^2) with an h^4 next term: Richardson extrapolation of
// n and 2n subdivisions leaves O(h^4).
double BruteForceExtrapolated(const std::vector<Vec3f>& poly, int n) {
  return (4 * BruteForce(poly, 2 * n) - BruteForce(poly, n)) / 3;
}

void ExpectMatches(const std::vector<Vec3f>& poly, double tolerance, const char* what) {
  const double exact = BruteForceExtrapolated(poly, 300);
  for (EdgeForm form : {EdgeForm::Exact, EdgeForm::Fast}) {
    const float twoSided = ClampedCosineIntegral(poly.data(), int(poly.size()), true, form);
    EXPECT_NEAR(twoSided, exact, tolerance * std::max(exact, 1e-6))
        << what << (form == EdgeForm::Fast ? " (fast)" : "");
  }
}

TEST(PolygonIntegral, MatchesNumericalIntegration) {
  // Parallel square overhead, facing down (counter-clockwise seen from below).
  ExpectMatches({{-0.5f, -0.5f, 1}, {-0.5f, 0.5f, 1}, {0.5f, 0.5f, 1}, {0.5f, -0.5f, 1}}, 1e-5, "overhead");
  // Tilted, off to the side.
  ExpectMatches(Square({1.5f, 0.3f, 0.8f}, {0.2f, 0.3f, 0.1f}, {-0.1f, 0.1f, 0.4f}), 1e-5, "tilted");
  // Crossing the horizon: only the part above it counts (the brute force clamps cos).
  ExpectMatches(Square({0.8f, 0, 0.1f}, {0, 0.4f, 0}, {0.1f, 0, 0.5f}), 1e-5, "crossing the horizon");
  // Huge (ceiling-sized) and close.
  ExpectMatches(Square({0, 0, 0.3f}, {5, 0, 0}, {0, 5, 0}), 1e-5, "huge");
  // Small and far.
  ExpectMatches(Square({0.3f, -0.2f, 3}, {0.01f, 0, 0}, {0, 0.01f, 0.002f}), 1e-5, "small");
  // A pentagon.
  ExpectMatches({{0, 0.5f, 1}, {-0.45f, 0.15f, 1}, {-0.3f, -0.4f, 1}, {0.3f, -0.4f, 1}, {0.45f, 0.15f, 1}}, 1e-5,
                "pentagon");
}

TEST(PolygonIntegral, BelowTheHorizonIsZero) {
  const auto poly = Square({0, 0, -1}, {0.5f, 0, 0}, {0, 0.5f, 0});
  EXPECT_EQ(ClampedCosineIntegral(poly.data(), 4, true), 0.0f);
}

TEST(PolygonIntegral, OneSidedFromBehindIsZero) {
  // Counter-clockwise seen from below: faces the origin.
  std::vector<Vec3f> poly = {{-0.5f, -0.5f, 1}, {-0.5f, 0.5f, 1}, {0.5f, 0.5f, 1}, {0.5f, -0.5f, 1}};
  const float front = ClampedCosineIntegral(poly.data(), 4, false);
  EXPECT_GT(front, 0.1f);
  std::reverse(poly.begin(), poly.end());
  EXPECT_EQ(ClampedCosineIntegral(poly.data(), 4, false), 0.0f);
  EXPECT_FLOAT_EQ(ClampedCosineIntegral(poly.data(), 4, true), front);
}

TEST(PolygonIntegral, TinyFarLightMatchesPointLightLimit) {
  // E / L ~ A cos(theta_s) cos(theta_l) / (pi r^2) for a tiny light.
  const float s = 1e-3f;
  const auto poly = Square({0, 0, 10}, {s, 0, 0}, {0, -s, 0});
  const double expected = (4.0 * s * s) / (3.14159265358979323846 * 100.0);
  EXPECT_NEAR(ClampedCosineIntegral(poly.data(), 4, false), expected, 1e-3 * expected);
}

TEST(PolygonIntegral, FastEdgeIntegralIsClose) {
  Rng rng(3);
  float worst = 0;
  for (int i = 0; i < 100000; ++i) {
    auto dir = [&] {
      const float z = 1 - 2 * rng.Uniform(), phi = TwoPi * rng.Uniform(), r = std::sqrt(std::max(0.0f, 1 - z * z));
      return Vec3f{r * std::cos(phi), r * std::sin(phi), z};
    };
    const Vec3f a = dir(), b = dir();
    // theta / sin(theta) diverges for antipodal edges; the fit is for edges up to ~155 degrees.
    if (Dot(a, b) < -0.9f || std::abs(Cross(a, b).z) < 1e-3f) continue;
    worst = std::max(worst, std::abs(EdgeIntegralFast(a, b) / EdgeIntegral(a, b) - 1));
  }
  std::printf("[ figures  ] max relative error of the fast edge integral (edges up to 154 deg): %.3g\n", worst);
  EXPECT_LT(worst, 5e-3f);
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

// A 16-gon whose plane passes through the point: the signs of z are rounding noise, and the
// clipped polygon may have more vertices than the input. The integral must stay finite.
TEST(PolygonIntegral, PointInThePlaneOfASixteenGon) {
  Rng rng(11);
  for (int trial = 0; trial < 1000; ++trial) {
    std::vector<Vec3f> poly;
    for (int i = 0; i < MaxPolygonVertices; ++i) {
      const float phi = TwoPi * i / MaxPolygonVertices;
      poly.push_back({2 + std::cos(phi), std::sin(phi), (rng.Uniform() - 0.5f) * 1e-7f});
    }
    const float v = ClampedCosineIntegral(poly.data(), int(poly.size()), true);
    ASSERT_TRUE(std::isfinite(v));
    EXPECT_LT(v, 1e-3f);
  }
}

}  // namespace
}  // namespace penumbra
