// Tests of the test tools themselves: the chi-square machinery must accept a right sampler
// and reject wrong ones, and its special functions and quadrature must be right.

#include <gtest/gtest.h>

#include <cmath>

#include "chi2.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/sampling.h"

namespace penumbra::test {
namespace {

TEST(Chi2Tools, IncompleteGammaClosedForms) {
  for (double x : {0.01, 0.3, 1.0, 2.5, 7.0, 30.0}) {
    // Q(1, x) = e^-x; Q(1/2, x) = erfc(sqrt x); Q(3, x) = e^-x (1 + x + x^2 / 2).
    EXPECT_NEAR(RegularizedGammaQ(1, x), std::exp(-x), 1e-12 + 1e-10 * std::exp(-x)) << x;
    EXPECT_NEAR(RegularizedGammaQ(0.5, x), std::erfc(std::sqrt(x)), 1e-12 + 1e-10 * std::erfc(std::sqrt(x))) << x;
    const double q3 = std::exp(-x) * (1 + x + x * x / 2);
    EXPECT_NEAR(RegularizedGammaQ(3, x), q3, 1e-12 + 1e-10 * q3) << x;
    EXPECT_NEAR(RegularizedGammaP(3, x) + RegularizedGammaQ(3, x), 1, 1e-12) << x;
  }
  // Chi-square with 2 degrees of freedom: p = exp(-chi2 / 2).
  EXPECT_NEAR(Chi2PValue(4.0, 2), std::exp(-2.0), 1e-12);
}

TEST(Chi2Tools, ChiSquareMedianForManyDegreesOfFreedom) {
  // The median of chi-square(k) is close to k (1 - 2 / (9k))^3 (Wilson-Hilferty); our tests
  // have thousands of degrees of freedom, where the series and the continued fraction meet.
  for (double k : {50.0, 1000.0, 5000.0, 20000.0}) {
    const double median = k * std::pow(1 - 2 / (9 * k), 3);
    EXPECT_NEAR(Chi2PValue(median, k), 0.5, 2e-3) << k;
  }
  // Table values of the 99th percentile of chi-square(k).
  EXPECT_NEAR(Chi2PValue(23.209, 10), 0.01, 1e-4);
  EXPECT_NEAR(Chi2PValue(135.807, 100), 0.01, 1e-4);
  EXPECT_NEAR(Chi2PValue(1106.969, 1000), 0.01, 1e-4);
}

TEST(Chi2Tools, SidakCorrection) {
  EXPECT_NEAR(SidakSignificance(0.01, 1), 0.01, 1e-15);
  EXPECT_NEAR(SidakSignificance(0.01, 10), 1 - std::pow(0.99, 0.1), 1e-15);
  EXPECT_NEAR(1 - std::pow(1 - SidakSignificance(0.01, 37), 37), 0.01, 1e-12);
}

TEST(Chi2Tools, AdaptiveQuadrature) {
  EXPECT_NEAR(AdaptiveSimpson([](double x) { return std::sin(x); }, 0, Pi, 1e-12), 2, 1e-10);
  // A narrow peak at an end point, as a GGX lobe at low roughness is at theta_h = 0 (a peak
  // between the start points could be missed: callers put peaks on them).
  const double w = 1e-3;
  const double g = AdaptiveSimpson([&](double x) { return std::exp(-(x / w) * (x / w)); }, 0, 1, 1e-12);
  EXPECT_NEAR(g, w * std::sqrt(3.14159265358979323846) / 2, 1e-9);

  // Whole sphere, cap, and a function of the direction.
  EXPECT_NEAR(SphereDomain::Sphere().SolidAngle(), 4 * 3.14159265358979323846, 1e-12);
  EXPECT_NEAR(SphereDomain::Cap({0, 1, 0}, 0.5).SolidAngle(), 2 * 3.14159265358979323846 * (1 - std::cos(0.5)), 1e-12);
  const SphereDomain sphere = SphereDomain::Sphere(Frame::FromZ(Normalize(Vec3f{1, 2, 3})));
  EXPECT_NEAR(IntegrateAdaptive([](Vec3f w) { return double(w.z) * w.z; }, sphere, 11, 21), 4 * 3.14159265358979 / 3,
              1e-6);
  EXPECT_NEAR(IntegrateStratified([](Vec3f w) { return w.z > 0 ? 1.0 : 0.0; }, sphere, 1000), 2 * 3.14159265358979,
              1e-3);
}

TEST(Chi2Tools, DomainCoordinatesRoundTrip) {
  const SphereDomain cap = SphereDomain::Cap(Normalize(Vec3f{-1, 0.5f, 2}), 1e-3);
  double s, phi;
  for (double t : {0.0, 0.2, 0.77, 1.0}) {
    const Vec3f w = cap.Direction(t * cap.sMax, 2.5);
    ASSERT_TRUE(cap.Coordinates(w, s, phi));
    EXPECT_NEAR(s / cap.sMax, t, 1e-3);  // resolved although 1 - cos is 5e-7 here
    if (t > 0.1) {
      EXPECT_NEAR(phi, 2.5, 1e-3);
    }
  }
  EXPECT_FALSE(cap.Coordinates(cap.Direction(cap.sMax * 1.2, 1.0), s, phi));
}

TEST(Chi2Tools, ConvexPolygonConeIndicator) {
  const std::vector<Vec3f> square{{-1, -1, 2}, {1, -1, 2}, {1, 1, 2}, {-1, 1, 2}};
  EXPECT_TRUE(RayHitsConvexPolygon({0, 0, 0}, square, {0.1f, 0.2f, 1}));
  EXPECT_FALSE(RayHitsConvexPolygon({0, 0, 0}, square, {0.1f, 0.2f, -1}));  // the opposite cone
  EXPECT_FALSE(RayHitsConvexPolygon({0, 0, 0}, square, {0.6f, 0, 1}));
  // Winding does not matter.
  const std::vector<Vec3f> reversed(square.rbegin(), square.rend());
  EXPECT_TRUE(RayHitsConvexPolygon({0, 0, 0}, reversed, {-0.4f, 0.4f, 1}));
  // Octant, from the origin: a quarter of the upper hemisphere.
  const std::vector<Vec3f> octant{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double omega = IntegrateStratified(
      [&](Vec3f w) {
        return RayHitsConvexPolygon({0, 0, 0}, octant, w) ? 1.0 : 0.0;
      },
      SphereDomain::Sphere(), 1000);
  EXPECT_NEAR(omega, Pi / 2, 2e-4);
}

// The suite of chi-square tests of the tool itself (for the Sidak correction).
constexpr int kToolChi2Tests = 4;

TEST(Chi2Tools, AcceptsAnExactSampler) {
  Chi2Options opt;
  opt.numTests = kToolChi2Tests;
  opt.sampleCount = 300000;
  const Chi2Result r = Chi2Test(
      [](Rng& rng) {
        return std::optional<Vec3f>(SampleUniformSphere({rng.Uniform(), rng.Uniform()}));
      },
      [](Vec3f) { return double(Inv4Pi); }, SphereDomain::Sphere(), opt);
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_NEAR(r.pdfIntegral, 1, 1e-6);
  // A sampler that rejects the lower hemisphere matches a pdf that integrates to 1/2.
  const Chi2Result half = Chi2Test(
      [](Rng& rng) -> std::optional<Vec3f> {
        const Vec3f w = SampleUniformSphere({rng.Uniform(), rng.Uniform()});
        if (w.z < 0) return std::nullopt;
        return w;
      },
      [](Vec3f w) { return w.z > 0 ? double(Inv4Pi) : 0.0; }, SphereDomain::Sphere(), opt);
  EXPECT_TRUE(half.passed) << half.message;
  EXPECT_NEAR(half.pdfIntegral, 0.5, 1e-4);
}

TEST(Chi2Tools, RejectsWrongSamplers) {
  Chi2Options opt;
  opt.numTests = kToolChi2Tests;
  opt.sampleCount = 300000;
  auto uniformHemisphere = [](Vec3f w) { return w.z > 0 ? double(Inv2Pi) : 0.0; };
  // Cosine-weighted samples are not uniform.
  const Chi2Result cosine = Chi2Test(
      [](Rng& rng) {
        return std::optional<Vec3f>(SampleCosineHemisphere({rng.Uniform(), rng.Uniform()}));
      },
      uniformHemisphere, SphereDomain::Sphere(), opt);
  EXPECT_FALSE(cosine.passed) << cosine.message;
  // A mild distortion: z -> z^1.06.
  const Chi2Result distorted = Chi2Test(
      [](Rng& rng) {
        Vec3f w = SampleUniformSphere({rng.Uniform(), rng.Uniform()});
        w.z = std::copysign(std::pow(std::abs(w.z), 1.06f), w.z);
        return std::optional<Vec3f>(w);
      },
      [](Vec3f) { return double(Inv4Pi); }, SphereDomain::Sphere(), opt);
  EXPECT_FALSE(distorted.passed) << distorted.message;
  // Losing 1 % of the samples while the pdf claims all of them.
  const Chi2Result lossy = Chi2Test(
      [](Rng& rng) -> std::optional<Vec3f> {
        const Vec3f w = SampleUniformSphere({rng.Uniform(), rng.Uniform()});
        if (rng.Uniform() < 0.01f) return std::nullopt;
        return w;
      },
      [](Vec3f) { return double(Inv4Pi); }, SphereDomain::Sphere(), opt);
  EXPECT_FALSE(lossy.passed) << lossy.message;
}

TEST(Chi2Tools, RejectsSamplesWherePdfIsZero) {
  Chi2Options opt;
  opt.numTests = kToolChi2Tests;
  opt.sampleCount = 300000;
  // Uniform on the sphere, but the pdf says upper hemisphere only (and twice as dense): the
  // lower half holds samples in cells of zero expected count, at directions of zero pdf.
  const Chi2Result r = Chi2Test(
      [](Rng& rng) {
        return std::optional<Vec3f>(SampleUniformSphere({rng.Uniform(), rng.Uniform()}));
      },
      [](Vec3f w) { return w.z > 0 ? double(Inv2Pi) : 0.0; }, SphereDomain::Sphere(), opt);
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.zeroCellSamples, 100000);
  EXPECT_GT(r.zeroPdfSamples, 100000);
}

TEST(Chi2Tools, CapDomainCountsOutsideSamplesAsNull) {
  Chi2Options opt;
  opt.numTests = kToolChi2Tests;
  opt.sampleCount = 300000;
  // Uniform sphere samples binned in a cap: those outside form the null category.
  const SphereDomain cap = SphereDomain::Cap(Normalize(Vec3f{1, 1, 0}), 1.0);
  const Chi2Result r = Chi2Test(
      [](Rng& rng) {
        return std::optional<Vec3f>(SampleUniformSphere({rng.Uniform(), rng.Uniform()}));
      },
      [](Vec3f) { return double(Inv4Pi); }, cap, opt);
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_NEAR(r.pdfIntegral, (1 - std::cos(1.0)) / 2, 1e-6);
}

}  // namespace
}  // namespace penumbra::test
