// --method analytic (LTC) against the reference renderer without shadows (the unshadowed
// truth U), same pixel centres.

#include <gtest/gtest.h>

#include "penumbra/image/metrics.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/camera.h"
#include "penumbra/scene/loaders.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

struct Comparison {
  Vec3f meanRatio;
  double relMse;
};

Comparison CompareWithReference(const std::string& name, int spp) {
  const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name);
  const int w = 96, h = 64;
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  RenderStats stats;
  const GBuffer g = RenderGBuffer(scene, accel, SelectCamera(scene, -1), w, h, stats);
  const Image analytic = RenderAnalytic(scene, g, stats);
  ReferenceOptions options;
  options.spp = spp;
  options.pixelCenter = true;
  options.shadows = false;
  const Image reference = test::RenderReferenceImage(scene, w, h, options);
  const Vec3f a = MaskedMean(analytic, {}), r = MaskedMean(reference, {});
  const Comparison c{a / r, RelativeMse(analytic, reference, {})};
  std::printf("[ figures  ] %s: analytic / reference mean %.5f %.5f %.5f, relMSE %.3g\n", name.c_str(), c.meanRatio.x,
              c.meanRatio.y, c.meanRatio.z, c.relMse);
  return c;
}

// Diffuse only: LTC with M = identity is Lambert's exact formula.
TEST(AnalyticVsReference, DiffuseCornellMatchesWithinMonteCarloError) {
  const Comparison c = CompareWithReference("cornell/cornell.gltf", 256);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.meanRatio[k], 1.0, 1e-3);
  EXPECT_LT(c.relMse, 1e-6);
}

// Glossy: the LTC fit's error (a few per cent at roughness 0.3 in the highlight).
TEST(AnalyticVsReference, GlossyScenesWithinTheLtcError) {
  for (const char* name : {"glossy/glossy.gltf", "two-lights/two_lights.gltf"}) {
    const Comparison c = CompareWithReference(name, 256);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.meanRatio[k], 1.0, 0.03) << name;
    EXPECT_LT(c.relMse, 5e-3) << name;
  }
}

}  // namespace
}  // namespace penumbra
