// The LTC distribution (ltc.h): normalisation, sampling (chi-square and pdf consistency) and
// the polygon integral against brute-force integration of D.

#include "penumbra/ltc/ltc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../math/chi2.h"
#include "ltc_reference.h"
#include "penumbra/ltc/ltc_fit.h"
#include "penumbra/ltc/ltc_table.h"
#include "penumbra/ltc/polygon_integral.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/rng.h"

namespace penumbra {
namespace {

using test::AreaIntegral;
using test::FacingSquare;
using test::SphericalDirection;

struct NamedLtc {
  std::string name;
  Ltc ltc;
};

// Lobes from the clamped cosine itself to narrow, tilted and anisotropic ones, of both fitted
// forms (phi = 0: last row (0, 0, 1); phi != 0: general x-z block), and two from the table.
std::vector<NamedLtc> TestLtcs() {
  return {
      {"identity", Ltc()},
      {"shear", Ltc::FromParameters(0.5f, 0.8f, -0.3f)},
      {"narrow tilted", Ltc::FromParameters(0.15f, 0.1f, -1.2f)},
      {"rotated", LtcParameters{0.3, 0.25, -0.4, -0.6}.ToLtc()},
      {"rotated wide", LtcParameters{1.5, 0.7, 0.2, -0.3}.ToLtc()},
      {"table r=0.4 60deg", LookupGgxLtc(0.4f, 0.5f).ltc},
      {"table r=0.8 80deg", LookupGgxLtc(0.8f, std::cos(80 * Pi / 180)).ltc},
  };
}

// The frame of a test's sphere domain: its pole on the lobe's peak, the image of the cosine's
// pole (the quadrature resolves narrow peaks at a pole).
Frame PeakFrame(const Ltc& ltc) { return Frame::FromZ(Normalize(ltc.LocalFromCosine() * Vec3f{0, 0, 1})); }

TEST(Ltc, MatrixInverse) {
  const LtcMatrix m = LtcParameters{0.3, 0.25, -0.4, -0.6}.Matrix();
  const LtcMatrix inv = m.Inverse();
  for (const Vec3f v : {Vec3f{1, 0, 0}, Vec3f{0, 1, 0}, Vec3f{0, 0, 1}, Vec3f{0.3f, -0.5f, 0.8f}}) {
    const Vec3f back = inv * (m * v);
    EXPECT_NEAR(back.x, v.x, 1e-5f);
    EXPECT_NEAR(back.y, v.y, 1e-5f);
    EXPECT_NEAR(back.z, v.z, 1e-5f);
  }
  EXPECT_NEAR(m.Determinant() * inv.Determinant(), 1.0f, 1e-5f);
  // phi = 0 is the form [[m11, 0, m13], [0, m22, 0], [0, 0, 1]].
  const LtcMatrix s = LtcParameters{0.5, 0.8, -0.3, 0}.Matrix();
  EXPECT_FLOAT_EQ(s.m11, 0.5f);
  EXPECT_FLOAT_EQ(s.m13, -0.3f);
  EXPECT_FLOAT_EQ(s.m22, 0.8f);
  EXPECT_FLOAT_EQ(s.m31, 0.0f);
  EXPECT_FLOAT_EQ(s.m33, 1.0f);
}

TEST(Ltc, IdentityIsTheClampedCosine) {
  const Ltc ltc;
  for (const Vec3f w : {Vec3f{0, 0, 1}, Normalize(Vec3f{0.3f, -0.4f, 0.5f}), Normalize(Vec3f{1, 0, -0.2f})})
    EXPECT_NEAR(ltc.Evaluate(w), std::max(w.z, 0.0f) * InvPi, 1e-7f);
}

// D integrates to 1 over the sphere (LTC 2016, Sec. 3.2), and an LTC whose last row is
// (0, 0, 1) has no mass below the horizon.
TEST(Ltc, DistributionIntegratesToOne) {
  for (const NamedLtc& t : TestLtcs()) {
    const double total = test::IntegrateAdaptive([&](Vec3f w) { return double(t.ltc.Evaluate(w)); },
                                                 test::SphereDomain::Sphere(PeakFrame(t.ltc)), 51, 101, 1e-7);
    EXPECT_NEAR(total, 1.0, 2e-5) << t.name;
  }
  const Ltc shear = Ltc::FromParameters(0.15f, 0.1f, -1.2f);
  const double below = test::IntegrateAdaptive([&](Vec3f w) { return w.z < 0 ? double(shear.Evaluate(w)) : 0.0; },
                                               test::SphereDomain::Sphere());
  EXPECT_EQ(below, 0.0);
}

// Sample() is distributed as PDF() (chi-square, chi2.h), for every test lobe.
// The mass above the horizon in closed form against adaptive quadrature of D over the upper
// hemisphere, for lobes that lean below it (m31 != 0) and one that does not.
TEST(Ltc, HorizonFraction) {
  for (const LtcMatrix& m : {LtcMatrix{0.4f, -0.3f, 0.35f, 0.25f, 0.9f}, LtcMatrix{1.2f, -0.8f, 0.6f, -0.5f, 1.0f},
                             LtcMatrix{0.3f, 0.2f, 0.3f, 0, 1}}) {
    const Ltc ltc = Ltc::FromLocalFromCosine(m);
    const double quad = test::IntegrateAdaptive([&](Vec3f w) { return double(ltc.Evaluate(w)); },
                                                test::SphereDomain::Cap({0, 0, 1}, Pi / 2), 41, 81, 1e-7);
    EXPECT_NEAR(ltc.HorizonFraction(), quad, 2e-4) << m.m31;
  }
  EXPECT_EQ(Ltc().HorizonFraction(), 1.0f);
}

TEST(Ltc, SamplerMatchesPdf) {
  const std::vector<NamedLtc> ltcs = TestLtcs();
  for (const NamedLtc& t : ltcs) {
    test::Chi2Options options;
    options.sampleCount = 400000;
    options.numTests = int(ltcs.size());
    options.seed = 11;
    const test::Chi2Result r = test::Chi2Test(
        [&](Rng& rng) -> std::optional<Vec3f> {
          return t.ltc.Sample({rng.Uniform(), rng.Uniform()}).w;
        },
        [&](Vec3f w) { return double(t.ltc.PDF(w)); }, test::SphereDomain::Sphere(PeakFrame(t.ltc)), options);
    EXPECT_TRUE(r.passed) << t.name << ": " << r.message;
  }
}

// The pdf Sample() returns (from the Jacobian at the cosine sample) equals PDF() at its
// direction (from M^-1 w), and the direction is a unit vector.
TEST(Ltc, SamplePdfEqualsPdf) {
  for (const NamedLtc& t : TestLtcs()) {
    Rng rng(3);
    double worst = 0;
    for (int k = 0; k < 20000; ++k) {
      const LtcSample s = t.ltc.Sample({rng.Uniform(), rng.Uniform()});
      ASSERT_NEAR(Length(s.w), 1.0f, 1e-5f) << t.name;
      const float pdf = t.ltc.PDF(s.w);
      if (pdf > 1e-6f) worst = std::max(worst, std::abs(double(s.pdf) / pdf - 1));
    }
    EXPECT_LT(worst, 1e-4) << t.name;
  }
}

// The closed-form polygon integral equals brute-force integration of D over the polygon
// (above the horizon): facing squares from overhead to straddling the horizon, a triangle, a
// one-sided polygon seen from behind (0), and a light below the horizon (0).
TEST(Ltc, PolygonIntegralMatchesNumericalIntegration) {
  struct Case {
    std::string name;
    std::vector<Vec3f> poly;
  };
  const std::vector<Case> cases = {
      {"overhead", FacingSquare({0, 0, 1}, 2, 0.6f)},
      {"mirror side", FacingSquare(SphericalDirection(50, 180), 1.5f, 0.4f, 0.3f)},
      {"view side", FacingSquare(SphericalDirection(35, 20), 1, 0.3f, 0.7f)},
      {"across", FacingSquare(SphericalDirection(60, 100), 2, 0.8f, 0.2f)},
      {"straddling horizon", FacingSquare(SphericalDirection(85, 170), 1, 0.5f, 0.4f)},
      {"large", FacingSquare(SphericalDirection(30, 200), 1, 3, 0.1f)},
      {"triangle", {Vec3f{-1.5f, -0.5f, 1}, Vec3f{-0.5f, 0.6f, 1.2f}, Vec3f{0.4f, -0.3f, 0.9f}}},
  };
  // Below the horizon, but where a rotated LTC still has mass: clipped away.
  const std::vector<Vec3f> below = FacingSquare(SphericalDirection(110, 180), 1, 0.3f);
  for (const NamedLtc& t : TestLtcs()) {
    for (const Case& c : cases) {
      const std::vector<Vec3f> poly = test::FacingOrigin(c.poly);
      const double exact = AreaIntegral(
          poly, [&](Vec3f w) { return double(t.ltc.Evaluate(w)); }, 500);
      const float oneSided = t.ltc.PolygonIntegral(poly.data(), int(poly.size()), false);
      const float twoSided = t.ltc.PolygonIntegral(poly.data(), int(poly.size()), true);
      EXPECT_NEAR(oneSided, exact, 1e-4 * exact + 2e-6) << t.name << ", " << c.name;
      EXPECT_FLOAT_EQ(oneSided, twoSided) << t.name << ", " << c.name;
      // Seen from behind (reversed winding) a one-sided light gives nothing, a two-sided one the same.
      std::vector<Vec3f> back(poly.rbegin(), poly.rend());
      EXPECT_EQ(t.ltc.PolygonIntegral(back.data(), int(back.size()), false), 0.0f) << t.name << ", " << c.name;
      EXPECT_NEAR(t.ltc.PolygonIntegral(back.data(), int(back.size()), true), twoSided, 1e-6f + 1e-5f * twoSided);
    }
    EXPECT_EQ(t.ltc.PolygonIntegral(below.data(), int(below.size()), true), 0.0f) << t.name;
  }
}

// With the identity the LTC integral is the form factor of the existing clamped-cosine code.
TEST(Ltc, IdentityPolygonIntegralIsTheFormFactor) {
  const Ltc ltc;
  const std::vector<Vec3f> poly = FacingSquare(SphericalDirection(70, 30), 1, 0.6f, 0.2f);
  EXPECT_FLOAT_EQ(ltc.PolygonIntegral(poly.data(), 4, false), ClampedCosineIntegral(poly.data(), 4, false));
}

// The local frame puts wo in the x-z plane with x >= 0 and z = n.
TEST(Ltc, ShadingFrame) {
  const Vec3f n = Normalize(Vec3f{0.2f, 0.9f, -0.3f});
  for (const Vec3f wo : {Normalize(Vec3f{0.5f, 0.5f, 0.1f}), n, Normalize(n + Vec3f{1e-4f, 0, 0})}) {
    const Frame f = LtcShadingFrame(n, wo);
    const Vec3f local = f.ToLocal(wo);
    EXPECT_NEAR(local.y, 0, 1e-5f);
    EXPECT_GE(local.x, -1e-6f);
    EXPECT_NEAR(local.z, Dot(n, wo), 1e-6f);
    EXPECT_NEAR(Dot(f.x, f.y), 0, 1e-6f);
    EXPECT_NEAR(Length(Cross(f.x, f.y) - f.z), 0, 1e-5f);
  }
}

}  // namespace
}  // namespace penumbra
