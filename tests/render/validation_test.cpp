// The reference renderer against Blender Cycles (tests/data/validation): per-channel means
// within 1%, and a relative MSE no larger than both renderers' Monte Carlo noise explain. On
// the Lambertian Cornell box, where the LTC is exact, also the ratio estimator accumulated
// over jittered frames (TemporalRenderer): no further from Cycles than Monte Carlo with as
// many samples per pixel.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "../support/test_support.h"
#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/image_io.h"
#include "penumbra/image/metrics.h"
#include "penumbra/render/camera.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/temporal/temporal_renderer.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

// ratioFrames > 0: also the denoised ratio at 1 shadow ray per frame over that many frames.
void ExpectMatchesCycles(const std::string& name, int spp, int ratioFrames = 0) {
  const std::string dir = test::DataPath("validation/" + name + "/");
  const Image reference = ReadExr(dir + "reference_256.exr");
  const PixelMask mask = MaskOutEmitters(ReadExr(dir + "emission_256.exr"));
  std::ifstream noiseFile(test::DataPath("validation/noise.json"));
  const nlohmann::json noise = nlohmann::json::parse(noiseFile);
  // The reference is the mean of two seeds: its variance is a quarter of their relMSE.
  const double referenceVariance = noise[name]["cycles_seed_relmse"].get<double>() / 4;

  ReferenceOptions options;
  options.spp = spp;
  options.seed = 11;
  const Image a = test::RenderReferenceFile(dir + "scene.gltf", 256, 256, options);
  options.seed = 12;
  const Image b = test::RenderReferenceFile(dir + "scene.gltf", 256, 256, options);

  const Vec3f meanA = MaskedMean(a, mask), meanRef = MaskedMean(reference, mask);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(meanA[c] / meanRef[c], 1.0, 0.01) << name << " channel " << c;
  // Our variance from two seeds; an unbiased render's error is both variances together.
  const double ownVariance = RelativeMse(a, b, mask) / 2;
  const double error = RelativeMse(a, reference, mask);
  EXPECT_LT(error, 1.3 * (ownVariance + referenceVariance))
      << name << ": relMSE " << error << ", own noise " << ownVariance << ", Cycles noise " << referenceVariance;
  std::printf("[ figures  ] %s %d spp: mean ratio %.5f %.5f %.5f, relMSE %.3g (own noise %.3g + Cycles %.3g)\n",
              name.c_str(), spp, meanA.x / meanRef.x, meanA.y / meanRef.y, meanA.z / meanRef.z, error, ownVariance,
              referenceVariance);
  if (ratioFrames == 0) return;

  const Scene scene = LoadScene(dir + "scene.gltf");
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  TemporalOptions temporal;
  temporal.frame.method = Method::Ratio;
  TemporalRenderer renderer(temporal);
  RenderStats stats;
  Image ratio;
  for (int f = 0; f < ratioFrames; ++f) ratio = renderer.Render(scene, accel, SelectCamera(scene, -1), 256, 256, stats);
  const Vec3f meanRatio = MaskedMean(ratio, mask);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(meanRatio[c] / meanRef[c], 1.0, 0.01) << name << " ratio, channel " << c;
  // Monte Carlo at ratioFrames samples: variance ownVariance * spp / ratioFrames.
  const double monteCarlo = ownVariance * spp / ratioFrames + referenceVariance;
  const double ratioError = RelativeMse(ratio, reference, mask);
  EXPECT_LT(ratioError, 1.5 * monteCarlo) << name << ": ratio --frames " << ratioFrames << " relMSE " << ratioError;
  std::printf(
      "[ figures  ] %s ratio --frames %d: mean ratio %.5f %.5f %.5f, relMSE %.3g (Monte Carlo at %d spp: %.3g)\n",
      name.c_str(), ratioFrames, meanRatio.x / meanRef.x, meanRatio.y / meanRef.y, meanRatio.z / meanRef.z, ratioError,
      ratioFrames, monteCarlo);
}

TEST(ValidationCycles, CornellBox) { ExpectMatchesCycles("cornell", 64, 64); }
TEST(ValidationCycles, GlossyFloorWithOccluders) { ExpectMatchesCycles("glossy", 64); }

}  // namespace
}  // namespace penumbra
