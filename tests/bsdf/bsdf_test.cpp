// Tests of the GGX microfacet model (penumbra/bsdf/ggx.h) and the Lambert + GGX material
// (penumbra/bsdf/bsdf.h): normalisation of D and of the distribution of visible normals,
// chi-square tests of the samplers against their pdfs, sample/pdf/eval consistency,
// reciprocity, and energy (white furnace for Lambert; directional albedo of a perfect
// conductor, which height-correlated Smith without multiple scattering keeps below one).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "../math/chi2.h"
#include "penumbra/bsdf/bsdf.h"
#include "penumbra/bsdf/ggx.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/rng.h"
#include "penumbra/math/sampling.h"

namespace penumbra {
namespace {

using test::AdaptiveSimpson;
using test::Chi2Options;
using test::Chi2Result;
using test::Chi2Test;
using test::SphereDomain;

constexpr double kPiD = 3.14159265358979323846;

Vec3f Direction(float thetaDeg, float phi) {
  const float t = thetaDeg * Pi / 180;
  return {std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), std::cos(t)};
}

// A direction in double precision, for the quadratures below.
struct Dir {
  double x, y, z;
  Vec3f F() const { return {float(x), float(y), float(z)}; }
};

// Integral over the upper hemisphere of f(h) dh, by nested adaptive Simpson quadrature in
// (theta, phi) (outer theta, inner phi; relative tolerances, the inner one 10 times finer).
// A GGX lobe of roughness alpha peaks at theta = 0 with a width of about alpha, so the theta
// range is split at 8 alpha, each part starting from 16 panels.
double IntegrateHemisphere(const std::function<double(Dir)>& f, double alpha, double relTol = 1e-5) {
  auto ring = [&](double theta) {
    const double st = std::sin(theta), ct = std::cos(theta);
    return st * AdaptiveSimpson(
                    [&](double phi) {
                      return f(Dir{st * std::cos(phi), st * std::sin(phi), ct});
                    },
                    0, 2 * kPiD, 1e-12, 16, 20, relTol / 10);
  };
  const double split = std::min(kPiD / 2, 8 * alpha);
  double total = AdaptiveSimpson(ring, 0, split, 1e-10, 16, 16, relTol);
  if (split < kPiD / 2) total += AdaptiveSimpson(ring, split, kPiD / 2, 1e-10, 16, 16, relTol);
  return total;
}

// Integral over the upper hemisphere of wi of g(wi) d wi, by the change of variables to the half
// vector h of wo and wi (d wi = 4 (wo . h) dh), which puts a GGX lobe's peak at h = +z. The
// reflection is computed in double: in float, wi.z = 2 (wo.h) h.z - wo.z cancels near the
// horizon, and the noise it puts into g would keep the quadrature refining.
double IntegrateOverReflections(const std::function<double(Vec3f)>& g, Vec3f wo, double alpha, double relTol = 1e-5) {
  return IntegrateHemisphere(
      [&](Dir h) {
        const double woh = wo.x * h.x + wo.y * h.y + wo.z * h.z;
        if (woh <= 0) return 0.0;
        const Dir wi{2 * woh * h.x - wo.x, 2 * woh * h.y - wo.y, 2 * woh * h.z - wo.z};
        if (wi.z <= 0) return 0.0;
        return g(wi.F()) * 4 * woh;
      },
      alpha, relTol);
}

// ---- GGX ----

TEST(Ggx, DistributionIsNormalised) {
  // The integral of D(h) cos(theta_h) over the hemisphere is 1 (Heitz 2014, Eq. 4).
  for (float alpha : {MinGgxAlpha, 0.01f, 0.09f, 0.25f, 0.49f, 1.0f}) {
    const Ggx ggx{alpha};
    const double split = std::min(kPiD / 2, 8.0 * alpha);
    auto f = [&](double t) { return ggx.D({float(std::sin(t)), 0, float(std::cos(t))}) * std::cos(t) * std::sin(t); };
    const double integral =
        2 * kPiD *
        (AdaptiveSimpson(f, 0, split, 1e-12, 16, 24, 1e-7) + AdaptiveSimpson(f, split, kPiD / 2, 1e-12, 16, 24, 1e-7));
    EXPECT_NEAR(integral, 1, 1e-3) << "alpha " << alpha;
  }
}

TEST(Ggx, DistributionOfVisibleNormalsIsNormalised) {
  // The integral of D_wo(h) = G1(wo) max(0, wo.h) D(h) / wo.z is 1 (Heitz 2014, Eq. 2 with
  // Smith's G1 = 1 / (1 + Lambda)): this holds only if Lambda matches D.
  for (float alpha : {0.01f, 0.09f, 0.49f, 1.0f})
    for (float thetaO : {0.0f, 30.0f, 60.0f, 80.0f, 89.0f}) {
      const Ggx ggx{alpha};
      const Vec3f wo = Direction(thetaO, 0.4f);
      const double integral = IntegrateHemisphere([&](Dir h) { return ggx.VisibleNormalPDF(wo, h.F()); }, alpha);
      EXPECT_NEAR(integral, 1, 2e-3) << "alpha " << alpha << " theta_o " << thetaO;
    }
}

TEST(Ggx, SmithMaskingLimits) {
  const Ggx ggx{0.3f};
  EXPECT_FLOAT_EQ(ggx.G1({0, 0, 1}), 1);  // nothing masks the normal direction
  EXPECT_NEAR(ggx.G1(Direction(89.99f, 0)), 0, 1e-2);
  // G2 (height-correlated) lies between G1(wo) G1(wi) (uncorrelated) and min(G1(wo), G1(wi)).
  Rng rng(21);
  for (int i = 0; i < 1000; ++i) {
    const Vec3f wo = SampleCosineHemisphere({rng.Uniform(), rng.Uniform()});
    const Vec3f wi = SampleCosineHemisphere({rng.Uniform(), rng.Uniform()});
    const float g2 = ggx.G2(wo, wi);
    ASSERT_GE(g2, ggx.G1(wo) * ggx.G1(wi) * (1 - 1e-5f));
    ASSERT_LE(g2, std::min(ggx.G1(wo), ggx.G1(wi)) * (1 + 1e-5f));
  }
}

// Chi-square tests in this file, for the Sidak correction.
constexpr int kVndfCases = 4;
constexpr int kBsdfCases = 12;
constexpr int kBsdfZoomedCases = 4;
constexpr int kBsdfChi2Tests = kVndfCases + kBsdfCases + kBsdfZoomedCases;

struct VndfCase {
  float alpha, thetaO;
  bool zoom;  // bin a cap around +z rather than the whole sphere
};
const VndfCase kVndf[kVndfCases] = {{0.01f, 30, true}, {0.09f, 0, false}, {0.49f, 60, false}, {1.0f, 85, false}};

TEST(GgxChi2, VisibleNormalSampling) {
  for (const VndfCase& c : kVndf) {
    const Ggx ggx{c.alpha};
    const Vec3f wo = Direction(c.thetaO, 2.1f);
    Chi2Options opt;
    opt.numTests = kBsdfChi2Tests;
    const SphereDomain domain = c.zoom ? SphereDomain::Cap({0, 0, 1}, 8 * c.alpha) : SphereDomain::Sphere();
    const Chi2Result r = Chi2Test(
        [&](Rng& rng) {
          return std::optional<Vec3f>(ggx.SampleVisibleNormal(wo, {rng.Uniform(), rng.Uniform()}));
        },
        [&](Vec3f h) { return double(ggx.VisibleNormalPDF(wo, h)); }, domain, opt);
    EXPECT_TRUE(r.passed) << "alpha " << c.alpha << " theta_o " << c.thetaO << ": " << r.message;
  }
}

// ---- The material ----

struct BsdfCase {
  float roughness, metallic, thetaO;
};
// Roughness 0.1 to 1, dielectric, metal and a mix, from normal incidence to grazing.
const BsdfCase kBsdfs[kBsdfCases] = {
    {0.1f, 1, 0},     {0.1f, 1, 60}, {0.1f, 0, 45}, {0.3f, 1, 0},  {0.3f, 0, 30}, {0.3f, 1, 80},
    {0.7f, 0.5f, 45}, {0.7f, 1, 85}, {1.0f, 0, 0},  {1.0f, 1, 70}, {1.0f, 1, 89}, {0.5f, 0, 85},
};
const Vec3f kBaseColor{0.8f, 0.5f, 0.3f};

Bsdf MakeBsdf(const BsdfCase& c) {
  return Bsdf(BsdfParams::FromMetallicRoughness(kBaseColor, c.metallic, c.roughness));
}
std::string Describe(const BsdfCase& c) {
  char s[96];
  std::snprintf(s, sizeof s, "roughness %.2f metallic %.2f theta_o %.0f", c.roughness, c.metallic, c.thetaO);
  return s;
}
Vec3f Reflect(Vec3f wo) { return {-wo.x, -wo.y, wo.z}; }

Chi2Result BsdfChi2(const Bsdf& bsdf, Vec3f wo, const SphereDomain& domain) {
  Chi2Options opt;
  opt.numTests = kBsdfChi2Tests;
  return Chi2Test(
      [&](Rng& rng) -> std::optional<Vec3f> {
        const float uLobe = rng.Uniform();
        const Vec2f u{rng.Uniform(), rng.Uniform()};
        const auto s = bsdf.Sample(wo, uLobe, u);
        if (!s) return std::nullopt;
        return s->wi;
      },
      [&](Vec3f wi) { return double(bsdf.PDF(wo, wi)); }, domain, opt);
}

class BsdfTest : public testing::TestWithParam<BsdfCase> {};

TEST_P(BsdfTest, Chi2SampleMatchesPdf) {
  const BsdfCase& c = GetParam();
  const Bsdf bsdf = MakeBsdf(c);
  const Vec3f wo = Direction(c.thetaO, 0.7f);
  const Chi2Result r = BsdfChi2(bsdf, wo, SphereDomain::Sphere());
  EXPECT_TRUE(r.passed) << Describe(c) << ": " << r.message;
}

TEST_P(BsdfTest, SampleReturnsPdfAndEval) {
  const BsdfCase& c = GetParam();
  const Bsdf bsdf = MakeBsdf(c);
  const Vec3f wo = Direction(c.thetaO, 0.7f);
  Rng rng(31);
  int produced = 0;
  for (int i = 0; i < 5000; ++i) {
    const float uLobe = rng.Uniform();
    const auto s = bsdf.Sample(wo, uLobe, {rng.Uniform(), rng.Uniform()});
    if (!s) continue;
    ++produced;
    ASSERT_NEAR(Length(s->wi), 1, 1e-5) << Describe(c);
    ASSERT_GT(s->wi.z, 0) << Describe(c);
    ASSERT_GT(s->pdf, 0) << Describe(c);
    const float pdf = bsdf.PDF(wo, s->wi);
    ASSERT_NEAR(s->pdf, pdf, 1e-4f * pdf) << Describe(c);
    const Vec3f f = bsdf.Eval(wo, s->wi);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(s->f[k], f[k], 1e-4f * f[k]) << Describe(c);
  }
  EXPECT_GT(produced, 2500) << Describe(c);  // rough metals lose up to a quarter below the horizon
}

TEST_P(BsdfTest, PdfIntegratesToTheSampledFraction) {
  // Sample() rejects specular directions reflected below the horizon, so the pdf integrates to
  // the fraction of samples it returns: 1 for the diffuse lobe, less for a rough specular
  // lobe (at roughness 1 half the specular samples leave below the horizon even at normal
  // incidence). Within 1e-2 of 1 up to roughness 0.5 and 60 degrees.
  const BsdfCase& c = GetParam();
  const Bsdf bsdf = MakeBsdf(c);
  const Vec3f wo = Direction(c.thetaO, 0.7f);
  const double integral =
      IntegrateOverReflections([&](Vec3f wi) { return double(bsdf.PDF(wo, wi)); }, wo, bsdf.Params().alpha);
  Rng rng(41);
  constexpr int n = 200000;
  int produced = 0;
  for (int i = 0; i < n; ++i) {
    const float uLobe = rng.Uniform();
    if (bsdf.Sample(wo, uLobe, {rng.Uniform(), rng.Uniform()})) ++produced;
  }
  const double fraction = double(produced) / n;
  EXPECT_NEAR(integral, fraction, 4 * std::sqrt(fraction * (1 - fraction) / n) + 1e-3) << Describe(c);
  EXPECT_LE(integral, 1 + 1e-4) << Describe(c);
  if (c.thetaO <= 60 && c.roughness <= 0.5f) {
    EXPECT_NEAR(integral, 1, 1e-2) << Describe(c);
  }
}

TEST_P(BsdfTest, Reciprocity) {
  const BsdfCase& c = GetParam();
  const Bsdf bsdf = MakeBsdf(c);
  Rng rng(51);
  for (int i = 0; i < 2000; ++i) {
    const Vec3f a = SampleCosineHemisphere({rng.Uniform(), rng.Uniform()});
    const Vec3f b = SampleCosineHemisphere({rng.Uniform(), rng.Uniform()});
    const Vec3f fab = bsdf.Eval(a, b), fba = bsdf.Eval(b, a);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(fab[k], fba[k], 1e-5f * fab[k] + 1e-30f) << Describe(c);
  }
}

INSTANTIATE_TEST_SUITE_P(Materials, BsdfTest, testing::ValuesIn(kBsdfs),
                         [](const testing::TestParamInfo<BsdfCase>& info) {
                           char s[64];
                           std::snprintf(s, sizeof s, "R%03d_M%03d_T%02d", int(info.param.roughness * 100 + 0.5f),
                                         int(info.param.metallic * 100 + 0.5f), int(info.param.thetaO));
                           return std::string(s);
                         });

TEST(BsdfChi2, LowRoughnessLobesInACap) {
  // At roughness 0.1 and 0.3 the specular lobe fills one or two cells of the whole-sphere grid;
  // bin a cap around the mirror direction instead (samples outside form the null category).
  const BsdfCase cases[kBsdfZoomedCases] = {{0.1f, 1, 0}, {0.1f, 1, 60}, {0.1f, 0, 45}, {0.3f, 1, 80}};
  for (const BsdfCase& c : cases) {
    const Bsdf bsdf = MakeBsdf(c);
    const Vec3f wo = Direction(c.thetaO, 0.7f);
    const Chi2Result r = BsdfChi2(bsdf, wo, SphereDomain::Cap(Reflect(wo), 10 * bsdf.Params().alpha));
    EXPECT_TRUE(r.passed) << Describe(c) << ": " << r.message;
  }
}

// ---- Energy ----

TEST(Bsdf, WhiteFurnaceLambert) {
  // A white Lambertian (base colour 1, metallic 0, specular 0) reflects all light: the integral
  // of f cos over the hemisphere is 1, from any direction.
  const Bsdf bsdf(BsdfParams::FromMetallicRoughness(Vec3f(1), 0, 0.5f, 0));
  for (float thetaO : {0.0f, 45.0f, 85.0f}) {
    const Vec3f wo = Direction(thetaO, 0.3f);
    const double albedo =
        test::IntegrateAdaptive([&](Vec3f wi) { return double(bsdf.Eval(wo, wi).y) * std::max(0.0f, wi.z); },
                                SphereDomain::Sphere(), 21, 41);
    EXPECT_NEAR(albedo, 1, 1e-3) << "theta_o " << thetaO;
  }
}

// Directional albedo of a perfect conductor (F = 1): by quadrature, and by the estimator
// G2(wo, wi) / G1(wo) of visible-normal sampling.
double ConductorAlbedo(float roughness, float thetaO) {
  const Bsdf bsdf(BsdfParams::FromMetallicRoughness(Vec3f(1), 1, roughness));
  const Vec3f wo = Direction(thetaO, 1.1f);
  return IntegrateOverReflections([&](Vec3f wi) { return double(bsdf.Eval(wo, wi).y) * wi.z; }, wo,
                                  bsdf.Params().alpha);
}
double ConductorAlbedoByVndf(float roughness, float thetaO, int n = 100000) {
  const Ggx ggx{std::max(roughness * roughness, MinGgxAlpha)};
  const Vec3f wo = Direction(thetaO, 1.1f);
  Rng rng(61);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3f h = ggx.SampleVisibleNormal(wo, {rng.Uniform(), rng.Uniform()});
    const Vec3f wi = h * (2 * Dot(wo, h)) - wo;
    if (wi.z > 0) sum += ggx.G2(wo, wi) / ggx.G1(wo);
  }
  return sum / n;
}

TEST(Bsdf, ConductorAlbedoBelowOneAndNearOneWhenSmooth) {
  const float roughnesses[] = {0.1f, 0.3f, 0.5f, 0.7f, 1.0f};
  const float angles[] = {0, 45, 70, 85};
  double table[5][4];
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) {
      const double e = ConductorAlbedo(roughnesses[i], angles[j]);
      table[i][j] = e;
      // Single scattering loses energy, never gains it.
      EXPECT_LE(e, 1 + 1e-3) << "roughness " << roughnesses[i] << " theta_o " << angles[j];
      EXPECT_GT(e, 0.3) << "roughness " << roughnesses[i] << " theta_o " << angles[j];
      // Two independent estimates agree.
      EXPECT_NEAR(e, ConductorAlbedoByVndf(roughnesses[i], angles[j]), 5e-3)
          << "roughness " << roughnesses[i] << " theta_o " << angles[j];
    }
  // Rougher loses more, up to 70 degrees (at 85 degrees the albedo is not monotonic in roughness).
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i + 1 < 5; ++i) EXPECT_GT(table[i][j], table[i + 1][j]) << "theta_o " << angles[j];
  EXPECT_GT(table[0][0], 0.99);  // roughness 0.1, normal incidence
  EXPECT_GT(table[1][0], 0.95);  // roughness 0.3
  // Closed form at alpha = 1, normal incidence: D cos(theta_h) = cos(theta_h) / pi, wi leaves at
  // 2 theta_h, and with x = cos(2 theta_h), E = integral over [0, 1] of x / (1 + x) dx = 1 - ln 2.
  EXPECT_NEAR(table[4][0], 1 - std::log(2.0), 2e-4);
  std::printf("Directional albedo of a GGX conductor with F = 1 (height-correlated Smith, single scattering):\n");
  std::printf("  roughness |   0 deg   45 deg   70 deg   85 deg\n");
  for (int i = 0; i < 5; ++i)
    std::printf("  %9.1f | %7.4f  %7.4f  %7.4f  %7.4f\n", roughnesses[i], table[i][0], table[i][1], table[i][2],
                table[i][3]);
}

// ---- Parameters ----

TEST(Bsdf, SpecularFactorZeroIsExactlyLambert) {
  const Vec3f base{0.9f, 0.4f, 0.2f};
  const Bsdf bsdf(BsdfParams::FromMetallicRoughness(base, 0, 0.4f, 0));
  EXPECT_FALSE(bsdf.Params().HasSpecular());
  Rng rng(71);
  for (int i = 0; i < 1000; ++i) {
    const Vec3f wo = SampleCosineHemisphere({rng.Uniform(), rng.Uniform()});
    const Vec3f wi = SampleCosineHemisphere({rng.Uniform(), rng.Uniform()});
    const Vec3f f = bsdf.Eval(wo, wi);
    ASSERT_EQ(f.x, base.x * InvPi);
    ASSERT_EQ(f.y, base.y * InvPi);
    ASSERT_EQ(f.z, base.z * InvPi);
    ASSERT_EQ(bsdf.SpecularProbability(wo), 0);
    ASSERT_EQ(bsdf.PDF(wo, wi), CosineHemispherePDF(wi.z));
  }
}

TEST(Bsdf, MetallicRoughnessParameters) {
  const Vec3f base{0.9f, 0.4f, 0.2f};
  const BsdfParams dielectric = BsdfParams::FromMetallicRoughness(base, 0, 0.5f);
  EXPECT_FLOAT_EQ(dielectric.diffuse.y, 0.4f);
  EXPECT_FLOAT_EQ(dielectric.f0.x, 0.04f);
  EXPECT_FLOAT_EQ(dielectric.f90.x, 1);
  EXPECT_FLOAT_EQ(dielectric.alpha, 0.25f);
  const BsdfParams metal = BsdfParams::FromMetallicRoughness(base, 1, 0);
  EXPECT_EQ(metal.diffuse.x, 0);
  EXPECT_FLOAT_EQ(metal.f0.z, 0.2f);
  EXPECT_FLOAT_EQ(metal.f90.z, 1);
  EXPECT_FLOAT_EQ(metal.alpha, MinGgxAlpha);
  // KHR_materials_specular: F0 = min(0.04 specularColor, 1) specular, F90 = specular.
  const BsdfParams tinted = BsdfParams::FromMetallicRoughness(base, 0, 0.5f, 0.5f, Vec3f{1, 2, 40});
  EXPECT_FLOAT_EQ(tinted.f0.x, 0.02f);
  EXPECT_FLOAT_EQ(tinted.f0.y, 0.04f);
  EXPECT_FLOAT_EQ(tinted.f0.z, 0.5f);
  EXPECT_FLOAT_EQ(tinted.f90.x, 0.5f);
  // Schlick: F(1) = F0, F(0) = F90.
  const Bsdf bsdf(tinted);
  EXPECT_FLOAT_EQ(bsdf.Fresnel(1).y, 0.04f);
  EXPECT_FLOAT_EQ(bsdf.Fresnel(0).y, 0.5f);
}

TEST(Bsdf, NothingBelowTheHorizon) {
  const Bsdf bsdf(BsdfParams::FromMetallicRoughness(kBaseColor, 0.5f, 0.5f));
  const Vec3f up = Direction(30, 0.2f), down{0.3f, 0.1f, -0.9f};
  EXPECT_EQ(MaxComponent(bsdf.Eval(up, Normalize(down))), 0);
  EXPECT_EQ(MaxComponent(bsdf.Eval(Normalize(down), up)), 0);
  EXPECT_EQ(bsdf.PDF(up, Normalize(down)), 0);
  EXPECT_FALSE(bsdf.Sample(Normalize(down), 0.5f, {0.5f, 0.5f}));
}

}  // namespace
}  // namespace penumbra
