// The lighting pass (RenderLighting) and the methods composed from it: exactness without
// occluders, unbiasedness of U_N and S_N against the reference renderer, convergence of the
// ratio estimator, its variance against the fully stochastic estimate, determinism, and
// that tile light culling and light subsets change nothing.

#include <gtest/gtest.h>

#include <cmath>

#include "../support/threads.h"
#include "penumbra/image/metrics.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/methods.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/scene/mesh_builder.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

Scene LoadBundled(const std::string& name) { return LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name); }

// A glossy floor (y = 0) under a square light facing down, seen from above at an angle;
// optionally a floating square that casts a soft shadow, and a second light facing up
// (which lights nothing on the floor: tile light culling skips it).
Scene FloorScene(bool occluder, bool upwardLight = false) {
  Scene scene = test::GlossyFloorScene(occluder);
  scene.lights.emplace_back(
      std::vector<Vec3f>{{-0.5f, 1.5f, -0.5f}, {0.5f, 1.5f, -0.5f}, {0.5f, 1.5f, 0.5f}, {-0.5f, 1.5f, 0.5f}},
      Vec3f{4, 4, 3.5f}, false, "down");
  if (upwardLight)
    scene.lights.emplace_back(std::vector<Vec3f>{{1, 2, 1}, {1, 2, 1.5f}, {1.5f, 2, 1.5f}, {1.5f, 2, 1}}, Vec3f(3),
                              false, "up");
  scene.ComputeBounds();
  return scene;
}

LightingOptions Options(int spp, uint64_t seed = 0, SamplerKind sampler = SamplerKind::BlueNoise,
                        ShadowSampling shadowSampling = ShadowSampling::Paper) {
  LightingOptions o;
  o.shadowSampling = shadowSampling;
  o.spp = spp;
  o.seed = seed;
  o.sampler = sampler;
  o.hardShadows = true;
  return o;
}

Image Compose(Method method, const test::LightingRender& r, LightRatio lightRatio = LightRatio::Summed) {
  return ComposeMethod(method, lightRatio, r.buffers, r.gbuffer);
}

void ExpectIdentical(const Image& a, const Image& b, const std::string& what) {
  ASSERT_EQ(a.PixelCount(), b.PixelCount());
  size_t differ = 0;
  for (size_t i = 0; i < a.PixelCount() * 3; ++i) differ += a.Data()[i] != b.Data()[i];
  EXPECT_EQ(differ, 0u) << what;
}

// Without occluders every shadow ray reaches its light, S_N = U_N exactly, and the ratio,
// average-visibility and hard-shadow methods all reproduce the analytic image bit for bit.
TEST(Lighting, WithoutOccludersEveryMethodButStochasticIsAnalytic) {
  const Scene scene = FloorScene(false);
  const test::LightingRender r = test::RenderLightingPass(scene, 40, 30, Options(2));
  const Image analytic = test::RenderAnalyticImage(scene, 40, 30);
  const Image ratio = ShadowRatio(r.buffers);
  for (size_t i = 0; i < ratio.PixelCount() * 3; ++i) ASSERT_EQ(ratio.Data()[i], 1.0f) << i;
  ExpectIdentical(Compose(Method::Ratio, r), analytic, "ratio");
  ExpectIdentical(Compose(Method::Ratio, r, LightRatio::PerLight), analytic, "per-light ratio");
  ExpectIdentical(Compose(Method::AverageVisibility, r), analytic, "average visibility");
  ExpectIdentical(Compose(Method::HardShadow, r), analytic, "hard shadow");
  EXPECT_GT(r.stats.shadowRays, 0u);
}

// Per-pixel z-scores of 'mean' (over 'seeds' renders, per-pixel variance 'variance') against a
// reference with its own mean and variance (of one render, over refSeeds renders).
struct ZScores {
  double imageZ = 0;  // of the image mean
  double beyond = 0;  // fraction of pixel channels with |z| > 4.5
  int counted = 0;
};

ZScores Compare(const test::SeedStatistics& a, int aSeeds, const test::SeedStatistics& b, int bSeeds) {
  ZScores z;
  double sumDiff = 0, sumVar = 0;
  int beyond = 0;
  for (size_t i = 0; i < a.mean.PixelCount() * 3; ++i) {
    const double va = a.variance.Data()[i] / aSeeds, vb = b.variance.Data()[i] / bSeeds;
    const double d = double(a.mean.Data()[i]) - b.mean.Data()[i];
    if (va + vb <= 0) continue;
    ++z.counted;
    sumDiff += d;
    sumVar += va + vb;
    beyond += std::abs(d) / std::sqrt(va + vb) > 4.5;
  }
  z.imageZ = sumDiff / std::sqrt(sumVar);
  z.beyond = double(beyond) / std::max(z.counted, 1);
  return z;
}

// Mean and variance over seeds of a lighting-pass image (f picks it from the buffers).
template <typename F>
test::SeedStatistics LightingSeeds(const Scene& scene, int w, int h, int spp, int count, F pick) {
  return test::SeedStatisticsOf(count, [&](int k) {
    return pick(test::RenderLightingPass(scene, w, h, Options(spp, 500 + k)));
  });
}

// U_N converges to the reference without shadows and S_N to the reference with them: both
// are unbiased (seeds differ, so the test sees the blue-noise sampler's randomisation too).
TEST(Lighting, EstimatesAreUnbiasedAgainstTheReference) {
  const Scene scene = LoadBundled("glossy/glossy.gltf");
  const int w = 24, h = 16, seeds = 12;
  ReferenceOptions ref;
  ref.spp = 64;
  ref.pixelCenter = true;
  for (const bool shadows : {false, true}) {
    ref.shadows = shadows;
    const test::SeedStatistics reference = test::RenderSeeds(scene, w, h, ref, seeds);
    const test::SeedStatistics ours = LightingSeeds(scene, w, h, 16, seeds, [&](const test::LightingRender& r) {
      return Compose(Method::Stochastic, r);  // S_N + emission
    });
    const test::SeedStatistics unshadowed = LightingSeeds(scene, w, h, 16, seeds, [&](const test::LightingRender& r) {
      Image img = r.buffers.unshadowedEstimate;  // U_N + emission
      for (size_t i = 0; i < img.PixelCount(); ++i)
        for (int c = 0; c < 3; ++c) img.Data()[i * 3 + c] += r.gbuffer.emitted[i][c];
      return img;
    });
    const ZScores z = Compare(shadows ? ours : unshadowed, seeds, reference, seeds);
    std::printf("[ figures  ] %s vs reference%s: image z %.2f, %.2f%% of %d pixel channels beyond 4.5 sigma\n",
                shadows ? "S_N" : "U_N", shadows ? "" : " --no-shadows", z.imageZ, 100 * z.beyond, z.counted);
    EXPECT_LT(std::abs(z.imageZ), 4.0);
    EXPECT_LT(z.beyond, 0.005);
  }
}

// Reference at pixel centres, many samples: the ground truth of the G-buffer methods.
Image Truth(const Scene& scene, int w, int h, int spp) {
  ReferenceOptions ref;
  ref.spp = spp;
  ref.pixelCenter = true;
  return test::RenderReferenceImage(scene, w, h, ref);
}

// Lambertian only (the bundled Cornell box): LTC is exact, so the ratio estimator converges
// to the reference as the shadow rays grow.
TEST(Lighting, LambertianRatioConvergesToTheReference) {
  const Scene scene = LoadBundled("cornell/cornell.gltf");
  const int w = 32, h = 32;
  const Image truth = Truth(scene, w, h, 4096);
  double previous = 1e30;
  for (const int spp : {1, 4, 16, 64}) {
    const test::LightingRender r = test::RenderLightingPass(scene, w, h, Options(spp));
    const double err = RelativeMse(Compose(Method::Ratio, r), truth, {});
    std::printf("[ figures  ] cornell ratio at %d spp: relMSE %.3g\n", spp, err);
    EXPECT_LT(err, previous * 0.6) << spp;
    previous = err;
  }
  EXPECT_LT(previous, 2e-4);
}

// The point of the paper: on a glossy receiver the shading noise of the fully stochastic
// estimate cancels in the ratio, leaving the visibility noise of the penumbra alone.
// The bundled glossy scene's highlight is cut by the sphere's and box's reflections: where the
// few lobe samples miss the light, the ratio falls back on the visibility of low-weight light
// samples, and at 1-2 spp it is worse than stochastic there (the denoiser pools the
// neighbours' samples). Lobe samples conditioned on the light (--shadow-sampling conditioned)
// cut that error 2-5x (docs/methods.md, "Conditioned lobe samples"). Average visibility stays wrong as the
// rays grow, the ratio converges.
TEST(Lighting, RatioBeatsStochasticOnGlossyReceivers) {
  struct Figures {
    double ratio = 0, stochastic = 0, averageVisibility = 0;
  };
  for (const bool bundled : {false, true}) {
    const Scene scene = bundled ? LoadBundled("glossy/glossy.gltf") : FloorScene(true);
    const int w = 64, h = 48;
    const Image truth = Truth(scene, w, h, 2048);
    for (const int spp : {1, 2, 8}) {
      Figures f[2];
      for (const ShadowSampling mode : {ShadowSampling::Paper, ShadowSampling::Conditioned}) {
        Figures& m = f[int(mode)];
        const int seeds = 3;
        for (int k = 0; k < seeds; ++k) {
          const test::LightingRender r =
              test::RenderLightingPass(scene, w, h, Options(spp, 100 + k, SamplerKind::BlueNoise, mode));
          m.ratio += RelativeMse(Compose(Method::Ratio, r), truth, {}) / seeds;
          m.stochastic += RelativeMse(Compose(Method::Stochastic, r), truth, {}) / seeds;
          m.averageVisibility += RelativeMse(Compose(Method::AverageVisibility, r), truth, {}) / seeds;
        }
        std::printf(
            "[ figures  ] %s, %s MIS, %d spp: relMSE ratio %.3g, stochastic %.3g (%.1fx), average visibility %.3g\n",
            bundled ? "glossy" : "glossy floor", mode == ShadowSampling::Paper ? "paper" : "conditioned", spp, m.ratio,
            m.stochastic, m.stochastic / m.ratio, m.averageVisibility);
      }
      const Figures& paper = f[int(ShadowSampling::Paper)];
      const Figures& conditioned = f[int(ShadowSampling::Conditioned)];
      SCOPED_TRACE(std::string(bundled ? "glossy" : "glossy floor") + " at " + std::to_string(spp) + " spp");
      // Measured (3 seeds): the floor's ratio 1.6x, 1.6x, 2.0x better than stochastic at 1, 2, 8 spp.
      if (!bundled) {
        EXPECT_LT(paper.ratio * 1.25, paper.stochastic);
      }
      // Measured: 3.22 -> 1.51, 1.23 -> 0.22, 0.079 -> 0.020.
      if (bundled) {
        EXPECT_LT(conditioned.ratio * 1.5, paper.ratio);
      }
      // Measured 0.88 and 0.82 against 0.079 and 0.020.
      if (bundled && spp == 8) {
        EXPECT_GT(paper.averageVisibility, 5 * paper.ratio);
        EXPECT_GT(conditioned.averageVisibility, 5 * conditioned.ratio);
      }
    }
  }
}

TEST(Lighting, SameSeedSameImageOnAnyThreadCount) {
  const Scene scene = LoadBundled("two-lights/two_lights.gltf");
  auto render = [&](int threads, uint64_t seed) {
    return test::RunOnThreads(threads, [&] { return test::RenderLightingPass(scene, 48, 32, Options(2, seed)); });
  };
  const test::LightingRender a = render(1, 3), c = render(2, 4);
  for (const int threads : test::kThreadCounts) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const test::LightingRender b = render(threads, 3);
    ExpectIdentical(a.buffers.shadowedEstimate, b.buffers.shadowedEstimate, "S_N");
    ExpectIdentical(a.buffers.unshadowedEstimate, b.buffers.unshadowedEstimate, "U_N");
    ExpectIdentical(a.buffers.perLightRatio, b.buffers.perLightRatio, "per-light ratio");
  }
  size_t differ = 0;
  for (size_t i = 0; i < a.buffers.shadowedEstimate.PixelCount() * 3; ++i)
    differ += a.buffers.shadowedEstimate.Data()[i] != c.buffers.shadowedEstimate.Data()[i];
  EXPECT_GT(differ, 100u) << "another seed gives other samples";
}

TEST(Lighting, TileCullingSkipsLightsWithoutChangingTheImage) {
  const Scene scene = FloorScene(true, true);
  LightingOptions options = Options(2);
  const test::LightingRender culled = test::RenderLightingPass(scene, 64, 48, options);
  options.tileCulling = false;
  const test::LightingRender full = test::RenderLightingPass(scene, 64, 48, options);
  ExpectIdentical(culled.buffers.shadowedEstimate, full.buffers.shadowedEstimate, "S_N");
  ExpectIdentical(culled.buffers.unshadowed, full.buffers.unshadowed, "U");
  // The upward light reaches no floor tile.
  EXPECT_GE(culled.stats.culledTileLights * 2, culled.stats.tileLights - 2) << culled.stats.tileLights;
  EXPECT_EQ(full.stats.culledTileLights, 0u);
}

// A light's samples depend on its index, not on which other lights the pass renders:
// rendering the lights one at a time gives the same per-light estimates.
TEST(Lighting, LightsRenderedSeparatelyAddUp) {
  const Scene scene = LoadBundled("two-lights/two_lights.gltf");
  ASSERT_EQ(scene.lights.size(), 2u);
  LightingOptions options = Options(2);
  const test::LightingRender both = test::RenderLightingPass(scene, 48, 32, options);
  options.lights = {0};
  const test::LightingRender first = test::RenderLightingPass(scene, 48, 32, options);
  options.lights = {1};
  const test::LightingRender second = test::RenderLightingPass(scene, 48, 32, options);
  for (size_t i = 0; i < both.buffers.shadowedEstimate.PixelCount() * 3; ++i) {
    const float sum = first.buffers.shadowedEstimate.Data()[i] + second.buffers.shadowedEstimate.Data()[i];
    ASSERT_NEAR(both.buffers.shadowedEstimate.Data()[i], sum, 1e-6f * std::abs(sum) + 1e-30f) << i;
    const float ratio = first.buffers.perLightRatio.Data()[i] + second.buffers.perLightRatio.Data()[i];
    ASSERT_NEAR(both.buffers.perLightRatio.Data()[i], ratio, 1e-6f * std::abs(ratio) + 1e-30f) << i;
  }
}

// Both ways of combining lights converge to the reference (two-lights scene: glossy, two
// lights of different colours), and are measured against each other.
TEST(Lighting, SummedAndPerLightRatiosBothConverge) {
  const Scene scene = LoadBundled("two-lights/two_lights.gltf");
  const int w = 48, h = 32;
  const Image truth = Truth(scene, w, h, 2048);
  const Image analytic = test::RenderAnalyticImage(scene, w, h);
  const double ltcError = RelativeMse(analytic,
                                      test::RenderReferenceImage(scene, w, h,
                                                                 [] {
                                                                   ReferenceOptions o;
                                                                   o.spp = 2048;
                                                                   o.pixelCenter = true;
                                                                   o.shadows = false;
                                                                   return o;
                                                                 }()),
                                      {});
  for (const int spp : {2, 64}) {
    const test::LightingRender r = test::RenderLightingPass(scene, w, h, Options(spp));
    const double summed = RelativeMse(Compose(Method::Ratio, r), truth, {});
    const double perLight = RelativeMse(Compose(Method::Ratio, r, LightRatio::PerLight), truth, {});
    std::printf("[ figures  ] two-lights at %d spp: relMSE summed %.3g, per-light %.3g (LTC alone: %.3g)\n", spp,
                summed, perLight, ltcError);
    if (spp == 64) {
      EXPECT_LT(summed, 3 * ltcError + 1e-4);
      EXPECT_LT(perLight, 3 * ltcError + 1e-4);
    }
  }
}

}  // namespace
}  // namespace penumbra
