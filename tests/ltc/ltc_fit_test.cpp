// The LTC fitter's parts (ltc_fit.h, nelder_mead.h): the optimiser, the lobe's albedo, the
// fitted minimum, the stored form of a fit, the sphere integral and the generated source.

#include "penumbra/ltc/ltc_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "../math/chi2.h"
#include "penumbra/ltc/nelder_mead.h"
#include "penumbra/math/constants.h"

namespace penumbra {
namespace {

TEST(NelderMead, MinimisesRosenbrock) {
  auto rosenbrock = [](const std::array<double, 2>& x) {
    return 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]) + (1 - x[0]) * (1 - x[0]);
  };
  const NelderMeadResult<2> r = MinimizeNelderMead<2>(rosenbrock, {-1.2, 1}, {0.1, 0.1}, 5000, 1e-12, 1e-14, 1e-8);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x[0], 1, 1e-4);
  EXPECT_NEAR(r.x[1], 1, 1e-4);
  EXPECT_LT(r.value, 1e-8);
}

// At normal incidence with alpha = 1, D = 1/pi and the albedo has a closed form: visible
// normals are cosine distributed, wi = reflect(z, h) stays above the horizon for
// theta_h < 45 degrees, and f cos / pdf = 1 / (1 + Lambda(wi)); with t = cos(2 theta_h),
// A = integral_0^1 t / (1 + t) dt = 1 - ln 2.
TEST(LtcFit, AlbedoAtRoughnessOneNormalIncidence) {
  const LobeAlbedo a = ComputeLobeAlbedo(GgxCosLobe(1, 1), 256);
  EXPECT_NEAR(a.magnitude, 1 - std::log(2.0), 2e-5);
  EXPECT_NEAR(a.averageDirection.z, 1, 1e-5);
}

// A smooth lobe (roughness 1) is the same whichever way the albedo is computed: visible-normal
// sampling against adaptive quadrature over the hemisphere of wi.
TEST(LtcFit, AlbedoMatchesQuadrature) {
  for (float cosTheta : {0.9f, 0.4f, 0.1f}) {
    const GgxCosLobe lobe(1, cosTheta);
    const LobeAlbedo a = ComputeLobeAlbedo(lobe, 256);
    const double quad = test::IntegrateAdaptive([&](Vec3f w) { return double(lobe.Evaluate(w)); },
                                                test::SphereDomain::Cap({0, 0, 1}, Pi / 2), 21, 41, 1e-7);
    EXPECT_NEAR(a.magnitude, quad, 1e-4 * quad) << cosTheta;
  }
}

// The tool's result is a minimum of its objective: moving any parameter by 2 % (phi by
// 0.01 rad) does not lower the error. Warm-started from the identity, as at roughness 1.
TEST(LtcFit, FitIsALocalMinimum) {
  LtcFitOptions options;
  options.objective = LtcObjective::Paper;
  for (const auto& [roughness, cosTheta] : {std::pair{0.5f, 0.6f}, std::pair{0.2f, 0.8f}}) {
    LtcParameters start{roughness * roughness, roughness * roughness, 0, 0};
    const LtcFitResult fit = FitLtc(roughness, cosTheta, start, false, options);
    const GgxCosLobe lobe(roughness, cosTheta);
    const LtcFitError error(lobe, fit.magnitude, options.fitSamples);
    EXPECT_NEAR(error(fit.params.ToLtc()), fit.error, 1e-4 * fit.error);
    for (int k = 0; k < 4; ++k)
      for (double sign : {-1.0, 1.0}) {
        LtcParameters p = fit.params;
        double* field[] = {&p.m11, &p.m22, &p.m13, &p.phi};
        *field[k] += k == 3 ? sign * 0.01 : sign * 0.02 * std::max(std::abs(*field[k]), 0.05);
        EXPECT_GE(error(p.ToLtc()), fit.error) << "roughness " << roughness << ", parameter " << k << ", " << sign;
      }
  }
}

// The same for the default objective, the error over lights (LtcPolygonFitError).
TEST(LtcFit, PolygonFitIsALocalMinimum) {
  const LtcFitOptions options;
  for (const auto& [roughness, cosTheta] : {std::pair{0.5f, 0.6f}, std::pair{0.2f, 0.8f}}) {
    LtcParameters start{roughness * roughness, roughness * roughness, 0, 0};
    const LtcFitResult fit = FitLtc(roughness, cosTheta, start, false, options);
    const GgxCosLobe lobe(roughness, cosTheta);
    const LtcPolygonFitError error(lobe, ComputeLobeAlbedo(lobe, options.albedoSamples), options.polygonSamples, true);
    double w = -1;
    EXPECT_DOUBLE_EQ(error(fit.params.ToLtc(), &w), fit.error);
    EXPECT_FLOAT_EQ(float(w), float(fit.cosineWeight));
    EXPECT_GE(w, 0);
    EXPECT_LE(w, 1);
    for (int k = 0; k < 4; ++k)
      for (double sign : {-1.0, 1.0}) {
        LtcParameters p = fit.params;
        double* field[] = {&p.m11, &p.m22, &p.m13, &p.phi};
        *field[k] += k == 3 ? sign * 0.01 : sign * 0.02 * std::max(std::abs(*field[k]), 0.05);
        EXPECT_GE(error(p.ToLtc()), fit.error) << "roughness " << roughness << ", parameter " << k << ", " << sign;
      }
  }
}

// The fitting lights wind counter-clockwise seen from the origin (they face it): their
// clamped-cosine integrals are positive, and the whole sky receives all of it.
TEST(LtcFit, FitPolygonsFaceTheOrigin) {
  const std::vector<std::array<Vec3f, 4>> lights = LtcFitPolygons(Normalize(Vec3f{-0.5f, 0, 0.8f}), 0.1f);
  for (const auto& l : lights) EXPECT_GT(SignedClampedCosineIntegral(l.data(), 4, EdgeForm::Exact), 0);
  EXPECT_NEAR(ClampedCosineIntegral(lights.back().data(), 4, false, EdgeForm::Exact), 1, 0.01);
}

// The stored record (M^-1 normalised by its middle element) describes the same lobe as the
// fitted parameters.
TEST(LtcFit, TableRecordIsTheNormalisedInverse) {
  LtcFitResult fit;
  fit.params = {0.31, 0.22, -0.45, -0.55};
  fit.cosineWeight = 0.125;
  const LtcTableRecord r = ToTableRecord(fit);
  const Ltc fromRecord = Ltc::FromCosineFromLocal(LtcMatrix{r.inv11, r.inv13, 1, r.inv31, r.inv33});
  const Ltc fromParams = fit.params.ToLtc();
  for (const Vec3f w : {Vec3f{0, 0, 1}, Normalize(Vec3f{-0.5f, 0.1f, 0.6f}), Normalize(Vec3f{0.2f, -0.3f, 0.4f})})
    EXPECT_NEAR(fromRecord.Evaluate(w), fromParams.Evaluate(w), 2e-5f * fromParams.Evaluate(w)) << w.x;
  EXPECT_FLOAT_EQ(r.m11, 0.31f);
  EXPECT_FLOAT_EQ(r.phi, -0.55f);
  EXPECT_FLOAT_EQ(r.cosineWeight, 0.125f);
}

// Snyder's closed form of the clipped cap integral against quadrature over the cap.
TEST(LtcFit, ClippedSphereIntegralMatchesQuadrature) {
  for (double sigma : {0.05, 0.3, 0.8, 1.3, PiOver2 - 1e-3})
    for (double omega : {0.0, 0.4, 1.2, 1.5, 1.65, 2.0, 2.6, 3.1}) {
      const Vec3f axis{float(std::sin(omega)), 0, float(std::cos(omega))};
      const double quad = test::IntegrateAdaptive([&](Vec3f w) { return std::max(double(w.z), 0.0) / Pi; },
                                                  test::SphereDomain::Cap(axis, sigma), 21, 41, 1e-8, 1e-12);
      EXPECT_NEAR(ClippedSphereIntegral(omega, sigma), quad, 2e-6 + 1e-5 * quad) << sigma << ", " << omega;
    }
  // The whole upper hemisphere as a cap around +z integrates to 1.
  EXPECT_NEAR(ClippedSphereIntegral(0, PiOver2), 1, 1e-12);
}

// The generated source names the command, and its floats read back exactly.
TEST(LtcFit, TableSourceRoundTrips) {
  LtcFitOptions options;
  options.size = 2;
  std::vector<LtcFitResult> ggx(4);
  ggx[1].params = {0.123456789, 1, -3.3e-7, 0.5};
  ggx[1].magnitude = 0.987654321;
  ggx[1].cosineWeight = 0.0123;
  const std::vector<float> sphere = {0, 1.0f / 3, 1, 2};
  const std::string source = LtcTableSource(ggx, sphere, options, "ltc-fit --size 2 -o x.inc");
  EXPECT_NE(source.find("//   ltc-fit --size 2 -o x.inc\n"), std::string::npos);
  EXPECT_NE(source.find("GgxTableSize = 2;"), std::string::npos);
  EXPECT_NE(source.find("SphereTableSize = 2;"), std::string::npos);
  // Every literal in the line of entry (0, 1) reads back to the float it was printed from.
  const LtcTableRecord r = ToTableRecord(ggx[1]);
  const size_t line = source.find("},  // 0, 1");
  ASSERT_NE(line, std::string::npos);
  const size_t open = source.rfind('{', line);
  const char* p = source.c_str() + open + 1;
  const float expected[] = {r.inv11, r.inv13, r.inv31, r.inv33, r.magnitude,   r.fresnel,
                            r.m11,   r.m22,   r.m13,   r.phi,   r.cosineWeight};
  for (float e : expected) {
    char* end = nullptr;
    EXPECT_EQ(std::strtof(p, &end), e);
    ASSERT_EQ(*end, 'f');
    p = end + 1;
    while (*p == ',' || *p == ' ') ++p;
  }
  EXPECT_NE(source.find("0.333333343f"), std::string::npos);
}

}  // namespace
}  // namespace penumbra
