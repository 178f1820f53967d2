// The reference renderer against Blender Cycles (tests/data/validation, from
// shared/validation): per-channel means within 1%, and a relative MSE no larger than
// both renderers' Monte Carlo noise explain.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "../support/test_support.h"
#include "penumbra/image/image_io.h"
#include "penumbra/image/metrics.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

void ExpectMatchesCycles(const std::string& name, int spp) {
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
}

TEST(ValidationCycles, CornellBox) { ExpectMatchesCycles("cornell", 64); }
TEST(ValidationCycles, GlossyFloorWithOccluders) { ExpectMatchesCycles("glossy", 64); }

}  // namespace
}  // namespace penumbra
