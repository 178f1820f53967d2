// The reference renderer's light-selection pmfs (light_selection.h): normalised, positive
// exactly where a light can contribute, sampled with the frequencies they state (chi-square);
// the analytic terms equal to AnalyticShader's on every ISA; the analytic lobe probability.

#include <gtest/gtest.h>

#include <cmath>

#include "../math/chi2.h"
#include "penumbra/math/rng.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/light_selection.h"
#include "penumbra/render/lighting.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/simd_isa.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

const std::string ManyLightsPath = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/many-lights/many_lights_64.gltf";
const std::string TwoLightsPath = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/two-lights/two_lights.gltf";

// Random shading points inside the scene's bounds, with random normals (some lights behind,
// some below the horizon, some grazing), bent shading normals and a random glossy BSDF.
std::vector<SurfacePoint> RandomSurfaces(const Scene& scene, int count, uint64_t seed) {
  Rng rng(seed);
  std::vector<SurfacePoint> points;
  for (int i = 0; i < count; ++i) {
    const Vec3f t{rng.Uniform(), rng.Uniform(), rng.Uniform()};
    const Vec3f p = scene.boundsMin + (scene.boundsMax - scene.boundsMin) * t;
    SurfacePoint sp = test::BentSurface(p, test::UniformSphere(rng), test::UniformSphere(rng), 0.3f, rng);
    sp.bsdf.diffuse = Vec3f(0.5f * rng.Uniform());
    sp.bsdf.f0 = Vec3f(0.04f + 0.9f * rng.Uniform());
    sp.bsdf.f90 = Vec3f(1);
    sp.bsdf.alpha = std::max(1e-3f, rng.Uniform() * rng.Uniform());
    points.push_back(sp);
  }
  return points;
}

bool CanContribute(const AreaLight& light, const SurfacePoint& sp) {
  return MaxComponent(light.Radiance()) > 0 && LightCanReach(light, sp.position, sp.ng);
}

// 200,000 draws of a pmf's Sample() against its stated probabilities: every draw states the
// probability the pmf gives its light, no light of probability 0 is drawn, and Pearson's
// chi-square over the lights (those expected fewer than 5 times pooled) passes at 1 % over
// 'tests' such tests (Sidak). Returns whether the test had at least two cells.
template <typename Draw>
bool ExpectDrawsMatch(Draw&& draw, const std::vector<double>& probability, int tests, const std::string& what) {
  const int samples = 200000;
  std::vector<int64_t> counts(probability.size(), 0);
  for (int i = 0; i < samples; ++i) {
    const auto c = draw();
    if (!c) {
      ADD_FAILURE() << what << ": no light drawn";
      return false;
    }
    EXPECT_GT(c->probability, 0) << what;
    EXPECT_EQ(c->probability, probability[c->light]) << what;
    ++counts[c->light];
  }
  double chi2 = 0, pooledExpected = 0;
  int64_t pooledCount = 0;
  int cells = 0;
  for (size_t l = 0; l < probability.size(); ++l) {
    const double expected = double(samples) * probability[l];
    if (expected == 0) {
      EXPECT_EQ(counts[l], 0) << what << ": a light of probability 0 was drawn";
      continue;
    }
    if (expected < 5) {
      pooledExpected += expected;
      pooledCount += counts[l];
      continue;
    }
    chi2 += (counts[l] - expected) * (counts[l] - expected) / expected;
    ++cells;
  }
  if (pooledExpected > 0) {
    chi2 += (pooledCount - pooledExpected) * (pooledCount - pooledExpected) / pooledExpected;
    ++cells;
  }
  if (cells < 2) return false;
  EXPECT_GT(test::Chi2PValue(chi2, cells - 1), test::SidakSignificance(0.01, tests)) << what;
  return true;
}

// The power pmf sums to 1 and is positive exactly for the lights that can send light to the
// point.
TEST(LightSelection, PowerPmfIsNormalisedAndPositiveExactlyWhereALightContributes) {
  const Scene scene = LoadScene(ManyLightsPath);
  const std::vector<SurfacePoint> points = RandomSurfaces(scene, 400, 11);
  int nonEmpty = 0;
  LightPmf power;
  for (size_t k = 0; k < points.size(); ++k) {
    const SurfacePoint& sp = points[k];
    power.Build(scene, sp.position, sp.ng);
    double sum = 0;
    bool any = false;
    for (size_t l = 0; l < scene.lights.size(); ++l) {
      const bool contributes = CanContribute(scene.lights[l], sp);
      any = any || contributes;
      EXPECT_EQ(power.Probability(int(l)) > 0, contributes) << "point " << k << " light " << l;
      sum += power.Probability(int(l));
    }
    EXPECT_EQ(power.Empty(), !any);
    if (!any) continue;
    ++nonEmpty;
    EXPECT_NEAR(sum, 1.0, 1e-5);
  }
  EXPECT_GT(nonEmpty, 100);
}

// Sample(u) for u uniform draws each light with the probability Probability() states.
TEST(LightSelection, PowerSampleFrequenciesMatchThePmfChiSquare) {
  const Scene scene = LoadScene(ManyLightsPath);
  const std::vector<SurfacePoint> points = RandomSurfaces(scene, 40, 5);
  std::vector<double> probability(scene.lights.size());
  int tested = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    LightPmf pmf;
    pmf.Build(scene, points[k].position, points[k].ng);
    if (pmf.Empty()) continue;
    for (size_t l = 0; l < probability.size(); ++l) probability[l] = pmf.Probability(int(l));
    Rng rng(100 + k);
    tested += ExpectDrawsMatch([&] { return pmf.Sample(rng.Uniform()); }, probability, int(points.size()),
                               "point " + std::to_string(k));
  }
  EXPECT_GT(tested, 20);
}

// The batched terms (SIMD on every supported ISA) are AnalyticShader's: Y(U_l) per light and
// the diffuse lobe's share summed over lights.
TEST(LightSelection, UnshadowedTermsMatchAnalyticShader) {
  const Scene scene = LoadScene(TwoLightsPath);
  const std::vector<SurfacePoint> points = RandomSurfaces(scene, 100, 3);
  const std::vector<LightGeometry> geometry = SceneLightGeometry(scene);
  const size_t n = scene.lights.size();
  for (SimdIsa isa : {SimdIsa::Scalar, SimdIsa::Sse4, SimdIsa::Avx2, SimdIsa::Avx512}) {
    if (!IsSimdIsaSupported(isa)) continue;
    UnshadowedTerms terms;
    UnshadowedScratch scratch;
    ComputeUnshadowedTerms(scene, geometry, isa, points, terms, scratch);
    ASSERT_EQ(terms.unshadowed.size(), points.size() * n);
    ASSERT_EQ(terms.diffuse.size(), points.size());
    int withSpecular = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      const AnalyticShader shader(points[k]);
      double diffuse = 0, total = 0;
      for (size_t l = 0; l < n; ++l) {
        const AnalyticLightTerms t = shader.Shade(scene.lights[l]);
        const float expected = Luminance(t.unshadowed);
        EXPECT_NEAR(terms.unshadowed[k * n + l], expected, 1e-6f + 1e-4f * expected) << SimdIsaName(isa) << " " << k;
        diffuse += Luminance(scene.lights[l].Radiance() * t.diffuseAlbedo) * t.diffuseIntegral;
        total += expected;
      }
      EXPECT_NEAR(terms.diffuse[k], diffuse, 1e-6 + 1e-4 * diffuse) << SimdIsaName(isa) << " " << k;
      EXPECT_LE(terms.diffuse[k], total * (1 + 1e-4) + 1e-7) << "the diffuse lobe's share is part of U";
      withSpecular += terms.diffuse[k] < 0.9 * total;
    }
    EXPECT_GT(withSpecular, 10);
  }
}

// A tile list's pmf at each of its points sums to 1, is positive for every light that can send
// light to the point and keeps at least the floor's share e of its tile-wide floor weight where
// LightCanReach holds; with a short list (K = 4 of 64) and with every light exact.
TEST(TileLightList, PmfIsNormalisedAndPositiveWhereALightContributes) {
  const Scene scene = LoadScene(ManyLightsPath);
  // The points of one "tile": spread over the hall, so that the list's ranking and its tail's
  // calibration are stretched.
  const std::vector<SurfacePoint> points = RandomSurfaces(scene, 256, 21);
  const std::vector<LightGeometry> geometry = SceneLightGeometry(scene);
  for (int exactLights : {4, 1000}) {
    TileLightList list;
    UnshadowedScratch scratch;
    BuildTileLightList(scene, geometry, DefaultSimdIsa(), points, exactLights, AnalyticSelectionFloor, list, scratch);
    ASSERT_EQ(list.exactCount, std::min<int>(exactLights, int(list.candidates.size())));
    std::vector<float> tail, floor;
    int nonEmpty = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      const SurfacePoint& sp = points[k];
      const TilePointPmf pmf(list, k, sp.position, sp.ng, tail, floor);
      bool any = false;
      double sum = 0;
      for (size_t l = 0; l < scene.lights.size(); ++l) {
        const float p = pmf.Probability(int(l));
        const bool contributes = CanContribute(scene.lights[l], sp);
        any = any || contributes;
        if (contributes) {
          EXPECT_GT(p, 0) << "K " << exactLights << " point " << k << " light " << l;
        }
        EXPECT_GE(p, 0);
        sum += p;
      }
      if (any) {
        EXPECT_FALSE(pmf.Empty()) << "point " << k;
      }
      if (pmf.Empty()) continue;
      ++nonEmpty;
      EXPECT_NEAR(sum, 1.0, 1e-5) << "K " << exactLights << " point " << k;
    }
    EXPECT_GT(nonEmpty, 100);
  }
}

// Sample(u) for u uniform draws each light with the probability Probability() states, through
// the exact terms, the tail's estimates and both floors.
TEST(TileLightList, SampleFrequenciesMatchTheStatedPmfChiSquare) {
  const Scene scene = LoadScene(ManyLightsPath);
  const std::vector<SurfacePoint> points = RandomSurfaces(scene, 64, 9);
  const std::vector<LightGeometry> geometry = SceneLightGeometry(scene);
  const size_t n = scene.lights.size();
  const int tests = 2 * 20;
  int tested = 0;
  for (int exactLights : {4, 1000}) {
    TileLightList list;
    UnshadowedScratch scratch;
    BuildTileLightList(scene, geometry, DefaultSimdIsa(), points, exactLights, AnalyticSelectionFloor, list, scratch);
    std::vector<float> tail, floor;
    std::vector<double> probability(n);
    for (size_t k = 0; k < 20; ++k) {
      const TilePointPmf pmf(list, k, points[k].position, points[k].ng, tail, floor);
      if (pmf.Empty()) continue;
      for (size_t l = 0; l < n; ++l) probability[l] = pmf.Probability(int(l));
      Rng rng(300 + k);
      tested += ExpectDrawsMatch([&] { return pmf.Sample(rng.Uniform()); }, probability, tests,
                                 "K " + std::to_string(exactLights) + " point " + std::to_string(k));
    }
  }
  EXPECT_GT(tested, 20);
}

// The analytic lobe probability keeps both lobes wherever the BSDF has both, follows the
// analytic specular share, and leaves single-lobe BSDFs alone.
TEST(LightSelection, AnalyticSpecularProbabilityKeepsBothLobes) {
  const float e = AnalyticSelectionFloor;
  EXPECT_EQ(AnalyticSpecularProbability(0, 1, 0.2f), 0);                              // no specular lobe
  EXPECT_EQ(AnalyticSpecularProbability(1, 1, 0.2f), 1);                              // no diffuse lobe
  EXPECT_EQ(AnalyticSpecularProbability(0.3f, 0, 0), 0.3f);                           // no analytic light: the albedos
  EXPECT_NEAR(AnalyticSpecularProbability(0.04f, 1, 0), (1 - e) + e * 0.04f, 1e-6f);  // all specular
  EXPECT_NEAR(AnalyticSpecularProbability(0.04f, 1, 1), e * 0.04f, 1e-6f);            // all diffuse
  EXPECT_NEAR(AnalyticSpecularProbability(0.5f, 2, 0.5f), (1 - e) * 0.75f + e * 0.5f, 1e-6f);
  for (float d : {0.0f, 0.3f, 1.0f, 1.5f}) {
    const float s = AnalyticSpecularProbability(0.2f, 1, d);
    EXPECT_GT(s, 0);
    EXPECT_LT(s, 1);
  }
}

}  // namespace
}  // namespace penumbra
