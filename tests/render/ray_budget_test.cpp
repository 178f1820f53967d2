// The ray budget (LightingOptions::rayBudget): K shadow rays per pixel over all lights, each
// choosing its light with probability p_l = Lum(U_l) / sum Lum(U_l'). Tests: without occluders
// S_N = U_N, so the ratio is the analytic image exactly; U_N and S_N are unbiased (z-tests
// against the paper's one-ray-per-light estimates, over seeds); the error falls as 1/K; the image
// does not depend on the thread count; and the options that need per-light terms are refused.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

#include "../support/threads.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/methods.h"
#include "penumbra/scene/loaders.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

Scene LoadBundled(const std::string& name) { return LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name); }

LightingOptions Budget(int rays, uint64_t seed, SimdIsa isa = DefaultSimdIsa()) {
  LightingOptions o;
  o.rayBudget = rays;
  o.seed = seed;
  o.isa = isa;
  return o;
}

LightingOptions PerLight(int spp, uint64_t seed) {
  LightingOptions o;
  o.spp = spp;
  o.seed = seed;
  return o;
}

// A glossy floor under three lights of different power and shape (two rectangles and a
// triangle, which the scalar sampler serves), one facing away from it; 'occluder': a floating
// square between them and the floor.
Scene ThreeLights(bool occluder) {
  Scene scene = test::GlossyFloorScene(occluder);
  scene.lights.emplace_back(
      std::vector<Vec3f>{{-0.5f, 1.5f, -0.5f}, {0.5f, 1.5f, -0.5f}, {0.5f, 1.5f, 0.5f}, {-0.5f, 1.5f, 0.5f}},
      Vec3f{4, 4, 3.5f}, false, "big");
  scene.lights.emplace_back(std::vector<Vec3f>{{1, 1, 0.5f}, {1.2f, 1, 0.5f}, {1.2f, 1, 0.7f}, {1, 1, 0.7f}},
                            Vec3f{40, 30, 20}, false, "small");
  scene.lights.emplace_back(std::vector<Vec3f>{{-1.5f, 1.2f, 0}, {-1.1f, 1.2f, 0.3f}, {-1.2f, 1.2f, -0.4f}},
                            Vec3f{2, 3, 6}, true, "triangle");
  scene.lights.emplace_back(std::vector<Vec3f>{{1, 2, 1}, {1, 2, 1.5f}, {1.5f, 2, 1.5f}, {1.5f, 2, 1}}, Vec3f(3), false,
                            "up");
  scene.ComputeBounds();
  return scene;
}

// Without occluders every ray that reaches its light is visible: S_N = U_N per pixel, the ratio
// is 1 and the ratio image is the analytic one bit for bit, on the SIMD and the scalar paths.
TEST(RayBudget, WithoutOccludersTheRatioIsAnalytic) {
  const Scene scene = ThreeLights(false);
  const Image analytic = test::RenderAnalyticImage(scene, 40, 30);
  for (const SimdIsa isa : {DefaultSimdIsa(), SimdIsa::Scalar}) {
    SCOPED_TRACE(SimdIsaName(isa));
    const test::LightingRender r = test::RenderLightingPass(scene, 40, 30, Budget(3, 1, isa));
    const Image ratio = ShadowRatio(r.buffers);
    for (size_t i = 0; i < ratio.PixelCount() * 3; ++i) ASSERT_EQ(ratio.Data()[i], 1.0f) << i;
    const Image image = ComposeMethod(Method::Ratio, LightRatio::Summed, r.buffers, r.gbuffer);
    size_t differ = 0;
    for (size_t i = 0; i < image.PixelCount() * 3; ++i) differ += image.Data()[i] != analytic.Data()[i];
    EXPECT_EQ(differ, 0u);
    size_t lit = 0;  // pixels that some light reaches
    for (size_t i = 0; i < r.buffers.unshadowed.PixelCount(); ++i) lit += r.buffers.unshadowed.Data()[3 * i] > 0;
    // K = 3 samples per lit pixel, whatever the light count; those that miss their light (a lobe
    // sample beside it) are not traced.
    EXPECT_LE(r.stats.shadowRays, 3 * lit);
    EXPECT_GE(r.stats.shadowRays, 2 * lit);
  }
}

// Mean and variance over seeds of U_N or S_N.
test::SeedStatistics Seeds(const Scene& scene, int w, int h, int count,
                           const std::function<LightingOptions(uint64_t)>& options, bool shadowed) {
  return test::SeedStatisticsOf(count, [&](int k) {
    const test::LightingRender r = test::RenderLightingPass(scene, w, h, options(700 + k));
    return shadowed ? r.buffers.shadowedEstimate : r.buffers.unshadowedEstimate;
  });
}

// U_N and S_N under a budget of 8 rays and with the paper's 4 rays per light estimate the same
// sums over lights: the image means agree within 4 sigma and no more than 0.5 % of the pixel
// channels differ by 4.5 sigma (Bonferroni-like slack for ~1000 channels), on a scene of three
// lights (rectangles and a triangle) with an occluder, on the bundled 16-light room, and on the
// scalar paths (the scalar ISA; the conditioned lobe samples). With white noise: the z-score of
// the image mean assumes independent pixels, which the blue-noise sampler's shared sequences
// are not (with it, 64 seeds gave image z from -2.3 to +3.8 depending on the seeds); the
// estimator's unbiasedness does not depend on the sampler.
TEST(RayBudget, EstimatesAreUnbiased) {
  const int w = 24, h = 16, seeds = 16;
  struct Variant {
    const char* name;
    bool manyLights;
    SimdIsa isa;
    ShadowSampling sampling;
  };
  for (const Variant v : {Variant{"three-lights", false, DefaultSimdIsa(), ShadowSampling::Paper},
                          Variant{"many-lights", true, DefaultSimdIsa(), ShadowSampling::Paper},
                          Variant{"three-lights scalar", false, SimdIsa::Scalar, ShadowSampling::Paper},
                          Variant{"three-lights conditioned", false, DefaultSimdIsa(), ShadowSampling::Conditioned}}) {
    const char* name = v.name;
    const Scene scene = v.manyLights ? LoadBundled("many-lights/many_lights.gltf") : ThreeLights(true);
    for (const bool shadowed : {false, true}) {
      const test::SeedStatistics budget = Seeds(
          scene, w, h, seeds,
          [&](uint64_t s) {
            LightingOptions o = Budget(8, s, v.isa);
            o.shadowSampling = v.sampling;
            o.sampler = SamplerKind::White;
            return o;
          },
          shadowed);
      const test::SeedStatistics perLight = Seeds(
          scene, w, h, seeds,
          [&](uint64_t s) {
            LightingOptions o = PerLight(4, s);
            o.shadowSampling = v.sampling;
            o.sampler = SamplerKind::White;
            return o;
          },
          shadowed);
      double diff = 0, var = 0;
      int counted = 0, beyond = 0;
      for (size_t i = 0; i < budget.mean.PixelCount() * 3; ++i) {
        const double v = (budget.variance.Data()[i] + perLight.variance.Data()[i]) / seeds;
        if (!(v > 0)) continue;
        const double d = double(budget.mean.Data()[i]) - perLight.mean.Data()[i];
        diff += d;
        var += v;
        ++counted;
        beyond += std::abs(d) / std::sqrt(v) > 4.5;
      }
      const double z = diff / std::sqrt(var);
      std::printf("[ figures  ] %s %s: budget 8 vs 4 per light, image z %.2f, %d of %d channels beyond 4.5 sigma\n",
                  name, shadowed ? "S_N" : "U_N", z, beyond, counted);
      EXPECT_GT(counted, w * h);
      EXPECT_LT(std::abs(z), 4.0) << name;
      EXPECT_LE(beyond, counted / 200) << name;
    }
  }
}

// The error falls with K: from K = 2 to K = 32 the mean squared error of S_N (against the
// per-light estimate at 64 rays per light) falls by 16 for independent samples, more for the
// stratified ones (34x measured); at least 5x is asserted.
TEST(RayBudget, ErrorFallsWithTheBudget) {
  const Scene scene = LoadBundled("many-lights/many_lights.gltf");
  const int w = 32, h = 24;
  const Image truth = test::RenderLightingPass(scene, w, h, PerLight(64, 99)).buffers.shadowedEstimate;
  auto mse = [&](int rays) {
    double sum = 0;
    for (int s = 0; s < 4; ++s) {
      const Image img = test::RenderLightingPass(scene, w, h, Budget(rays, 10 + s)).buffers.shadowedEstimate;
      for (size_t i = 0; i < img.PixelCount() * 3; ++i) sum += std::pow(double(img.Data()[i]) - truth.Data()[i], 2);
    }
    return sum;
  };
  const double coarse = mse(2), fine = mse(32);
  std::printf("[ figures  ] many-lights S_N MSE: budget 2 %.3g, budget 32 %.3g (%.1fx)\n", coarse, fine, coarse / fine);
  EXPECT_GT(coarse / fine, 5.0);
}

TEST(RayBudget, SameImageOnAnyThreadCount) {
  const Scene scene = ThreeLights(true);
  auto render = [&](int threads) {
    return test::RunOnThreads(threads, [&] { return test::RenderLightingPass(scene, 48, 32, Budget(4, 3)); });
  };
  const test::LightingRender a = render(1);
  for (const int threads : test::kThreadCounts) {
    const test::LightingRender b = render(threads);
    for (size_t i = 0; i < a.buffers.shadowedEstimate.PixelCount() * 3; ++i) {
      ASSERT_EQ(a.buffers.shadowedEstimate.Data()[i], b.buffers.shadowedEstimate.Data()[i]) << threads << " threads";
      ASSERT_EQ(a.buffers.unshadowedEstimate.Data()[i], b.buffers.unshadowedEstimate.Data()[i])
          << threads << " threads";
    }
  }
}

// Methods that read per-light terms cannot share one budget of rays among the lights.
TEST(RayBudget, MethodsThatNeedPerLightTermsAreRefused) {
  EXPECT_NO_THROW(CheckRayBudget(Method::Ratio, LightRatio::Summed, 8));
  EXPECT_NO_THROW(CheckRayBudget(Method::Stochastic, LightRatio::Summed, 8));
  EXPECT_NO_THROW(CheckRayBudget(Method::AverageVisibility, LightRatio::Summed, 0));
  EXPECT_THROW(CheckRayBudget(Method::Ratio, LightRatio::PerLight, 8), std::invalid_argument);
  EXPECT_THROW(CheckRayBudget(Method::AverageVisibility, LightRatio::Summed, 8), std::invalid_argument);
  EXPECT_THROW(CheckRayBudget(Method::HardShadow, LightRatio::Summed, 8), std::invalid_argument);
  FrameOptions frame;
  frame.method = Method::AverageVisibility;
  frame.lighting.rayBudget = 4;
  EXPECT_THROW(FrameRenderer{frame}, std::invalid_argument);
  LightingOptions spp = Budget(4, 0);
  spp.spp = 2;
  const Scene scene = ThreeLights(false);
  EXPECT_THROW(test::RenderLightingPass(scene, 8, 8, spp), std::invalid_argument);
}

}  // namespace
}  // namespace penumbra
