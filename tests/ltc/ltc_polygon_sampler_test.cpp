// The LTC lobe conditioned on a light polygon (ltc_polygon_sampler.h): its sampler against its
// pdf q = D [R] (1 - (1 - P)^K) / P (chi-square, chi2.h, with the failures as the null
// category), the pdf's integral, its support against an independent ray-polygon test, and a
// negative control: retries derived deterministically from u fail the same chi-square test.

#include "penumbra/ltc/ltc_polygon_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../math/chi2.h"
#include "ltc_reference.h"
#include "penumbra/lights/area_light.h"
#include "penumbra/ltc/ltc_table.h"
#include "penumbra/ltc/polygon_integral.h"
#include "penumbra/math/constants.h"
#include "penumbra/math/rng.h"
#include "penumbra/math/sampling.h"

namespace penumbra {
namespace {

using test::FacingOrigin;
using test::FacingSquare;
using test::SphericalDirection;

// One test region: a lobe and a light, both in the LTC local frame, the shading point at the
// origin.
struct Case {
  std::string name;
  Ltc ltc;
  bool diffuse = false;  // integrate with ClampedCosineIntegral, as AnalyticShader does for I_D
  std::vector<Vec3f> light;
  bool twoSided = false;
  Vec3f ng{0, 0, 1};
  int maxTries = 8;
};

// What AnalyticShader does with a case: clip the light to the geometric normal's half-space and
// integrate the lobe over it; then the sampler on the same clipped polygon.
struct Prepared {
  std::vector<Vec3f> clipped;  // the sampler's polygon
  float integral = 0;          // P
  LtcPolygonSampler sampler;
  // The region's box for the chi-square test: the light clipped to the ng half-space and the
  // horizon (a clip written apart from the library's, ltc_reference.h).
  test::SphereDomain domain;
};

Prepared Prepare(const Case& c) {
  std::vector<Vec3f> scratch(2 * c.light.size());
  int count = int(c.light.size());
  const Vec3f* local = ClipToHalfSpace(c.light.data(), count, c.ng, scratch.data());
  std::vector<Vec3f> clipped(local, local + count);
  const float integral = c.diffuse ? ClampedCosineIntegral(clipped.data(), count, c.twoSided)
                                   : c.ltc.PolygonIntegral(clipped.data(), count, c.twoSided);
  const std::vector<Vec3f> region = test::ClipAboveHorizon(clipped);
  return {clipped, integral, LtcPolygonSampler(c.ltc, clipped.data(), count, c.twoSided, c.ng, integral, c.maxTries),
          region.size() >= 3 ? test::PolygonDomain(Vec3f{0}, region) : test::SphereDomain::Sphere()};
}

// The direction of the lobe's peak: the image of the cosine's pole.
Vec3f Peak(const Ltc& ltc) { return Normalize(ltc.LocalFromCosine() * Vec3f{0, 0, 1}); }

// The same square moved by half its size along its first edge: its opposite edge then passes
// through the direction of its former centre (the light "at the edge of the highlight").
std::vector<Vec3f> ShiftedByHalf(std::vector<Vec3f> square) {
  const Vec3f shift = (square[1] - square[0]) * 0.5f;
  for (Vec3f& v : square) v += shift;
  return square;
}

Ltc Ggx(float roughness, float thetaDegrees) {
  return LookupGgxLtc(roughness, std::cos(thetaDegrees * 3.14159265f / 180)).ltc;
}

// A wall at x = x0 facing the origin, y in [y0, y1], z in [z0, z1].
std::vector<Vec3f> Wall(float x0, float y0, float y1, float z0, float z1) {
  return FacingOrigin({{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}});
}

std::vector<Vec3f> Reversed(std::vector<Vec3f> v) { return {v.rbegin(), v.rend()}; }

std::vector<Case> Cases() {
  std::vector<Case> cases;
  const Ltc cosine;
  const std::vector<Vec3f> overhead = FacingOrigin({{-1, -0.5f, 1}, {-1, 0.5f, 1}, {1, 0.5f, 1}, {1, -0.5f, 1}});
  const std::vector<Vec3f> horizonWall = Wall(0.6f, -0.5f, 0.5f, -0.4f, 0.6f);
  // Crosses both the horizon (z = 0) and the plane of the tilted geometric normal.
  const std::vector<Vec3f> tiltWall = Wall(0.6f, -1, 1, -0.4f, 0.8f);
  const Vec3f tiltedNg = Normalize(Vec3f{-0.4f, 0.4f, 1});
  cases.push_back({"cosine overhead", cosine, true, overhead});
  cases.push_back({"cosine half below horizon", cosine, true, horizonWall, false, {0, 0, 1}, 4});
  cases.push_back({"cosine across ng plane", cosine, true, tiltWall, false, tiltedNg, 3});
  // 10 cm square 3 m away: P ~ 3e-4, so most rays fail even with 64 tries.
  cases.push_back(
      {"cosine small far", cosine, true, FacingSquare(SphericalDirection(30, 45), 3, 0.05f), false, {0, 0, 1}, 64});
  cases.push_back({"cosine two-sided back", cosine, true, Reversed(overhead), true});
  // GGX lobes from the table: a light centred on the highlight and one whose edge runs through it.
  for (const float roughness : {0.2f, 0.5f})
    for (const float theta : {0.0f, 60.0f}) {
      const Ltc ltc = Ggx(roughness, theta);
      const float half = roughness < 0.3f ? 0.15f : 0.5f;
      const std::vector<Vec3f> inside = FacingSquare(Peak(ltc), 2, half, 0.3f);
      char name[64];
      std::snprintf(name, sizeof name, "ggx r=%.1f %g deg", roughness, theta);
      cases.push_back({std::string(name) + " inside", ltc, false, inside, false, {0, 0, 1}, 4});
      cases.push_back({std::string(name) + " edge", ltc, false, ShiftedByHalf(inside), false, {0, 0, 1}, 4});
    }
  // A 10 cm light 2 m away on the mirror direction of a sharp lobe.
  cases.push_back({"ggx r=0.2 0 deg small far", Ggx(0.2f, 0), false, FacingSquare(Peak(Ggx(0.2f, 0)), 2, 0.05f)});
  // Mirror side, below the horizon in part, and across a tilted geometric normal's plane.
  cases.push_back({"ggx r=0.5 60 deg across horizon and ng", Ggx(0.5f, 60), false,
                   Wall(-0.8f, -0.6f, 0.6f, -0.3f, 0.9f), false, Normalize(Vec3f{0.3f, 0.6f, 1}), 3});
  cases.push_back({"ggx r=0.5 0 deg two-sided back", Ggx(0.5f, 0), false,
                   Reversed(FacingSquare(Peak(Ggx(0.5f, 0)), 2, 0.5f)), true});
  return cases;
}

Case CaseNamed(const std::string& name) {
  for (const Case& c : Cases())
    if (c.name == name) return c;
  ADD_FAILURE() << "no case " << name;
  return {};
}

test::DirectionSampler SamplerOf(const LtcPolygonSampler& sampler) {
  return [&sampler](Rng& rng) -> std::optional<Vec3f> {
    const Vec2f u{rng.Uniform(), rng.Uniform()};
    const uint64_t key = (uint64_t(rng.NextU32()) << 32) | rng.NextU32();
    return sampler.Sample(u, key);
  };
}

// Sample() is distributed as PDF(), failures included: the chi-square's null category expects
// N (1 - AcceptanceProbability()) of them.
TEST(LtcPolygonSampler, Chi2SamplerMatchesPdf) {
  const std::vector<Case> cases = Cases();
  for (const Case& c : cases) {
    const Prepared p = Prepare(c);
    ASSERT_GT(p.integral, 0) << c.name;
    test::Chi2Options options;
    options.sampleCount = 200000;
    options.sResolution = 25;
    options.phiResolution = 25;
    options.numTests = int(cases.size());
    options.seed = 5 + uint64_t(&c - cases.data());  // independent samples for each test of the family
    if (c.maxTries >= 64) {                          // few samples are accepted: fewer, larger cells
      options.sampleCount = 300000;
      options.sResolution = options.phiResolution = 15;
    }
    const test::Chi2Result r = test::Chi2Test(
        SamplerOf(p.sampler), [&](Vec3f w) { return double(p.sampler.PDF(w)); }, p.domain, options);
    EXPECT_TRUE(r.passed) << c.name << ": " << r.message;
    EXPECT_NEAR(r.pdfIntegral, p.sampler.AcceptanceProbability(), 2e-4 + 1e-3 * p.sampler.AcceptanceProbability())
        << c.name;
    std::printf("[ figures  ] %s: P %.4g, K %d, acceptance %.4f (sampled %.4f), chi2 p-value %.3g\n", c.name.c_str(),
                p.integral, c.maxTries, p.sampler.AcceptanceProbability(),
                1 - double(r.nullSamples) / options.sampleCount, r.pValue);
  }
}

// The pdf integrates to the acceptance probability 1 - (1 - P)^K: adaptive quadrature over the
// region's box (for one case of each kind: the chi-square test checks all of them to ~1e-3), and
// a stratified estimate over the whole sphere.
TEST(LtcPolygonSampler, PdfIntegratesToAcceptanceProbability) {
  for (const char* name :
       {"cosine half below horizon", "cosine across ng plane", "cosine small far", "ggx r=0.2 0 deg edge",
        "ggx r=0.2 0 deg small far", "ggx r=0.5 60 deg across horizon and ng"}) {
    const Case c = CaseNamed(name);
    const Prepared p = Prepare(c);
    const float accept = p.sampler.AcceptanceProbability();
    const double p1 = 1 - p.integral;
    EXPECT_NEAR(accept, 1 - std::pow(p1, c.maxTries), 1e-6) << c.name;
    auto pdf = [&](Vec3f w) { return double(p.sampler.PDF(Normalize(w))); };
    const double adaptive = test::IntegrateAdaptive(pdf, p.domain, 15, 15, 1e-6);
    EXPECT_NEAR(adaptive, accept, 1e-4 * accept) << c.name;
  }
  // The whole sphere, for a case whose region is not small (the stratified error is ~1e-3).
  const Prepared p = Prepare(CaseNamed("cosine across ng plane"));
  const double stratified = test::IntegrateStratified([&](Vec3f w) { return double(p.sampler.PDF(Normalize(w))); },
                                                      test::SphereDomain::Sphere(), 800);
  EXPECT_NEAR(stratified, p.sampler.AcceptanceProbability(), 3e-3);
}

// The support: PDF() is D times the constant factor inside R and exactly 0 outside, and
// Contains() agrees with RayHitsConvexPolygon (chi2.h) on the unclipped light, above both
// normals, and facing for one-sided lights - for uniform directions and for directions in the
// region's box (where its edges are).
TEST(LtcPolygonSampler, SupportIsTheClippedPolygon) {
  for (const Case& c : Cases()) {
    const Prepared p = Prepare(c);
    const float factor = p.sampler.AcceptanceProbability() / p.integral;
    Rng rng(9);
    int mismatches = 0, inside = 0;
    const int n = 40000;
    for (int i = 0; i < 2 * n; ++i) {
      const Vec2f u{rng.Uniform(), rng.Uniform()};
      const Vec3f w = i < n
                          ? SampleUniformSphere(u)
                          : Normalize(p.domain.Direction(p.domain.sMin + (p.domain.sMax - p.domain.sMin) * u.x,
                                                         p.domain.phiMin + (p.domain.phiMax - p.domain.phiMin) * u.y));
      const bool reference = test::RayHitsConvexPolygon(Vec3f{0}, c.light, w) && w.z > 0 && Dot(w, c.ng) > 0;
      const bool contains = p.sampler.Contains(w);
      mismatches += contains != reference;
      inside += contains;
      if (contains) {
        EXPECT_FLOAT_EQ(p.sampler.PDF(w), c.ltc.Evaluate(w) * factor) << c.name;
      } else {
        ASSERT_EQ(p.sampler.PDF(w), 0.0f) << c.name;
      }
    }
    // Directions within rounding of an edge may fall either way.
    EXPECT_LE(mismatches, 2) << c.name;
    EXPECT_GT(inside, 100) << c.name;
  }
}

// A one-sided light seen from behind, and a zero integral, give an empty region: nothing is
// sampled and the pdf is 0 everywhere.
TEST(LtcPolygonSampler, EmptyRegionNeverSamples) {
  const Ltc cosine;
  const std::vector<Vec3f> back = Reversed(FacingOrigin({{-1, -0.5f, 1}, {-1, 0.5f, 1}, {1, 0.5f, 1}, {1, -0.5f, 1}}));
  ASSERT_EQ(ClampedCosineIntegral(back.data(), 4, false), 0.0f);
  // Even if the caller's integral claims otherwise (the two-sided value), the winding rules.
  const float twoSided = ClampedCosineIntegral(back.data(), 4, true);
  const LtcPolygonSampler behind(cosine, back.data(), 4, false, {0, 0, 1}, twoSided);
  const LtcPolygonSampler zero(cosine, Reversed(back).data(), 4, false, {0, 0, 1}, 0);
  for (const LtcPolygonSampler* s : {&behind, &zero}) {
    EXPECT_EQ(s->AcceptanceProbability(), 0.0f);
    Rng rng(3);
    for (int i = 0; i < 2000; ++i) {
      const Vec2f u{rng.Uniform(), rng.Uniform()};
      EXPECT_FALSE(s->Sample(u, rng.NextU32()));
      const Vec3f w = SampleUniformSphere({rng.Uniform(), rng.Uniform()});
      EXPECT_FALSE(s->Contains(w));
      EXPECT_EQ(s->PDF(w), 0.0f);
    }
  }
}

// The first try is the lobe's own sample at u, whatever the key: the caller's stratification of
// u carries over to every ray whose first try hits. Later tries depend on the key.
TEST(LtcPolygonSampler, FirstTryUsesU) {
  const Prepared p = Prepare(CaseNamed("cosine half below horizon"));
  const Ltc cosine;
  Rng rng(17);
  int firstHits = 0, retriesDiffer = 0, retried = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec2f u{rng.Uniform(), rng.Uniform()};
    const Vec3f first = cosine.Sample(u).w;
    // Keys vary per ray (a fixed key would give every ray the same retries).
    const uint64_t keyA = rng.NextU32(), keyB = rng.NextU32() + (uint64_t(1) << 32);
    const auto a = p.sampler.Sample(u, keyA), b = p.sampler.Sample(u, keyB);
    EXPECT_EQ(p.sampler.Sample(u, keyA).has_value(), a.has_value());  // deterministic
    if (p.sampler.Contains(first)) {
      ++firstHits;
      ASSERT_TRUE(a && b);
      EXPECT_EQ(a->x, first.x);
      EXPECT_EQ(a->y, first.y);
      EXPECT_EQ(a->z, first.z);
      EXPECT_EQ(b->x, first.x);
    } else if (a && b) {
      ++retried;
      retriesDiffer += a->x != b->x;
    }
  }
  EXPECT_GT(firstHits, 100);
  EXPECT_GT(retried, 100);
  EXPECT_GT(retriesDiffer, retried * 9 / 10);
}

// The retry numbers are uniform and independent of k: a chi-square of pairs of tries (k, k + 1)
// on a 16^4 grid would be large; the cheap check here is the means and the correlation.
TEST(LtcPolygonSampler, RetryNumbersAreUniformAndUncorrelated) {
  const int n = 200000;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, sxNext = 0;
  for (int i = 0; i < n; ++i) {
    const uint64_t key = uint64_t(i);  // consecutive keys, the worst case for a weak hash
    const Vec2f a = LtcPolygonSampler::RetryNumbers(key, 1), b = LtcPolygonSampler::RetryNumbers(key, 2);
    ASSERT_GE(a.x, 0.0f);
    ASSERT_LT(a.x, 1.0f);
    ASSERT_LT(a.y, 1.0f);
    sx += a.x, sy += a.y, sxx += double(a.x) * a.x, sxy += double(a.x) * a.y, sxNext += double(a.x) * b.x;
  }
  const double mx = sx / n, my = sy / n, var = sxx / n - mx * mx;
  // Standard errors: 0.29 / sqrt(n) = 6.5e-4 for the means, 1 / sqrt(n) = 2.2e-3 for correlations.
  EXPECT_NEAR(mx, 0.5, 4e-3);
  EXPECT_NEAR(my, 0.5, 4e-3);
  EXPECT_NEAR(var, 1.0 / 12, 2e-3);
  EXPECT_NEAR((sxy / n - mx * my) / var, 0, 0.012);
  EXPECT_NEAR((sxNext / n - mx * mx) / var, 0, 0.012);
}

// Negative control: retries u_k = u + k (0.7548776662, 0.5698402910) mod 1 (R2 offsets) make
// every try uniform but all of them functions of u; the density of the first hit is then not
// q, and the same chi-square test rejects it. (This is why Sample() takes a key.)
TEST(LtcPolygonSampler, DeterministicRetriesFailChi2) {
  const Case c = CaseNamed("cosine half below horizon");
  const Prepared p = Prepare(c);
  const test::DirectionSampler shifted = [&](Rng& rng) -> std::optional<Vec3f> {
    const Vec2f u{rng.Uniform(), rng.Uniform()};
    for (int k = 0; k < c.maxTries; ++k) {
      float x = u.x + k * 0.7548776662f, y = u.y + k * 0.5698402910f;
      x -= std::floor(x), y -= std::floor(y);
      const Vec3f w = c.ltc.Sample({std::min(x, OneMinusEpsilon), std::min(y, OneMinusEpsilon)}).w;
      if (p.sampler.Contains(w)) return w;
    }
    return std::nullopt;
  };
  test::Chi2Options options;
  options.sampleCount = 200000;
  options.sResolution = options.phiResolution = 31;
  options.seed = 5;
  const test::Chi2Result r = test::Chi2Test(
      shifted, [&](Vec3f w) { return double(p.sampler.PDF(w)); }, p.domain, options);
  EXPECT_FALSE(r.passed) << r.message;
  EXPECT_LT(r.pValue, 1e-6) << r.message;
  std::printf("[ figures  ] deterministic R2 retries, %s: acceptance %.4f vs %.4f, chi2 p-value %.3g\n", c.name.c_str(),
              1 - double(r.nullSamples) / options.sampleCount, p.sampler.AcceptanceProbability(), r.pValue);
}

// The sampler in a mixture, as the ratio estimator uses it: when Sample() fails, the light is
// sampled by solid angle with fresh numbers (RetryNumbers(key, K)), and the combined density is
// q(w) + (1 - AcceptanceProbability()) p_light(w). The one-sample estimate of an integral over
// R (here of w.z^2, not proportional to D) is unbiased. Reusing u for the fallback is not: given
// that the first try missed, u is not uniform on the square, and here the estimate comes out
// 14 % low (z about -67 at 200k samples).
TEST(LtcPolygonSampler, LightFallbackMixtureIsUnbiased) {
  const Case c = CaseNamed("cosine half below horizon");
  const Prepared p = Prepare(c);
  const AreaLight light(c.light, Vec3f(1), false);
  const float solidAngle = light.SolidAngle(Vec3f{0});
  auto integrand = [&](Vec3f w) { return p.sampler.Contains(w) ? double(w.z) * w.z : 0.0; };
  const double truth = test::IntegrateAdaptive(integrand, p.domain, 21, 21, 1e-7);
  const float miss = 1 - p.sampler.AcceptanceProbability();
  for (const bool reuseU : {false, true}) {
    Rng rng(21);
    const int n = 200000;
    double sum = 0, sumSq = 0;
    for (int i = 0; i < n; ++i) {
      const Vec2f u{rng.Uniform(), rng.Uniform()};
      const uint64_t key = (uint64_t(rng.NextU32()) << 32) | rng.NextU32();
      std::optional<Vec3f> w = p.sampler.Sample(u, key);
      if (!w) {
        const auto ls =
            light.Sample(Vec3f{0}, reuseU ? u : LtcPolygonSampler::RetryNumbers(key, c.maxTries), solidAngle);
        if (!ls) continue;
        w = ls->wi;
      }
      const double pdf = p.sampler.PDF(*w) + miss * light.PDF(Vec3f{0}, *w, solidAngle);
      const double f = pdf > 0 ? integrand(*w) / pdf : 0;
      sum += f, sumSq += f * f;
    }
    const double mean = sum / n, standardError = std::sqrt(std::max(sumSq / n - mean * mean, 0.0) / n);
    const double z = (mean - truth) / standardError;
    std::printf("[ figures  ] fallback with %s: estimate %.6g vs quadrature %.6g (z %.2f)\n",
                reuseU ? "u reused (biased)" : "fresh numbers", mean, truth, z);
    if (reuseU) {
      EXPECT_LT(z, -10);
    } else {
      EXPECT_NEAR(mean, truth, 4.5 * standardError) << "z " << z;
    }
  }
}

}  // namespace
}  // namespace penumbra
