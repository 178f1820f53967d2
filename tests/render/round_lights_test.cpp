// Disk, sphere and tube lights through the whole pipeline: closed forms of a Lambert floor under each
// (both the analytic method and the reference renderer), the analytic U against the reference
// without shadows on Lambert and GGX floors, and the ratio estimator against the shadowed
// reference with an occluder.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/metrics.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/methods.h"
#include "penumbra/scene/light_surface.h"
#include "penumbra/scene/loaders.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

enum class Shape { Disk, Sphere, Tube };
const char* Name(Shape s) { return s == Shape::Disk ? "disk" : s == Shape::Sphere ? "sphere" : "tube"; }

// The disk faces down from 1.2 m (radius 0.35), the sphere floats at 1 m (radius 0.25), the
// tube (radius 0.08) lies across at 1 m: all above the floating square of
// GlossyFloorScene(true) (y = 0.6), which shadows the floor.
AreaLight ShapeLight(Shape shape) {
  if (shape == Shape::Disk)
    return AreaLight::Disk({0.1f, 1.2f, 0}, {0.2f, -1, 0}, 0.35f, Vec3f{5, 4.5f, 4}, false, "disk");
  if (shape == Shape::Sphere) return AreaLight::Sphere({0.1f, 1.0f, 0}, 0.25f, Vec3f{8, 7, 6}, "sphere");
  return AreaLight::Tube({-0.5f, 1.0f, -0.2f}, {0.6f, 1.1f, 0.2f}, 0.08f, Vec3f{12, 11, 10}, "tube");
}

Scene FloorScene(Shape shape, float roughness, bool occluder) {
  return test::FloorUnderLight(ShapeLight(shape), roughness, occluder);
}

// A white Lambert floor seen straight down through the centre pixel, the light's centre h above
// it: L r^2 / h^2 under a sphere, L R^2 / (R^2 + h^2) under a disk facing down.
TEST(RoundLights, LambertFloorMatchesTheClosedForms) {
  for (const Shape shape : {Shape::Disk, Shape::Sphere}) {
    Scene scene = test::WhiteFloorSeenFromAbove(0.2f);
    const float h = 1.5f, r = 0.4f, radiance = 2;
    if (shape == Shape::Disk)
      AddExplicitLight(scene, AreaLight::Disk({0, h, 0}, {0, -1, 0}, r, Vec3f(radiance), false, "disk"), "test");
    else AddExplicitLight(scene, AreaLight::Sphere({0, h, 0}, r, Vec3f(radiance), "sphere"), "test");
    scene.ComputeBounds();
    const double exact = shape == Shape::Disk ? radiance * r * r / (r * r + h * h) : radiance * r * r / (h * h);
    const Image analytic = test::RenderAnalyticImage(scene, 5, 5);
    ReferenceOptions options;
    options.spp = 4096;
    options.pixelCenter = true;
    const Image reference = test::RenderReferenceImage(scene, 5, 5, options);
    const double a = analytic.At(2, 2, 1), m = reference.At(2, 2, 1);
    std::printf(
        "[ figures  ] Lambert floor under a %s: closed form %.6f, analytic %.6f (%+.2g), reference %.6f (%+.2g)\n",
        Name(shape), exact, a, a / exact - 1, m, m / exact - 1);
    EXPECT_NEAR(a / exact, 1, 1e-3) << Name(shape);
    EXPECT_NEAR(m / exact, 1, 5e-3) << Name(shape);
  }
}

using test::CompareImages;
using test::RenderRatioFrame;

// The bounds: analytic within 1 % of Monte Carlo on Lambert, 2 % on GGX at roughness 0.4
// (and the quads' whole-image goal of 0.5 %, docs/ltc.md, where the LTC allows it).
TEST(RoundLights, AnalyticMatchesTheUnshadowedReference) {
  const int w = 96, h = 64;
  for (const Shape shape : {Shape::Disk, Shape::Sphere, Shape::Tube})
    for (const float roughness : {-1.0f, 0.25f, 0.4f, 0.6f}) {
      const Scene scene = FloorScene(shape, roughness, false);
      const Image analytic = test::RenderAnalyticImage(scene, w, h);
      ReferenceOptions options;
      options.spp = 512;
      options.pixelCenter = true;
      options.shadows = false;
      const test::ImageComparison c = CompareImages(analytic, test::RenderReferenceImage(scene, w, h, options));
      std::printf("[ figures  ] %s over %s floor %.2f: analytic / reference mean %.4f, relMSE %.2g\n", Name(shape),
                  roughness < 0 ? "a Lambert" : "a GGX", roughness, c.meanRatio, c.relMse);
      EXPECT_NEAR(c.meanRatio, 1, roughness < 0 ? 0.003 : 0.02) << Name(shape) << " " << roughness;
      EXPECT_LT(c.relMse, roughness < 0 ? 2e-4 : 2e-3) << Name(shape) << " " << roughness;
    }
}

// What a user gets (--method ratio: denoised, edges antialiased) against what a camera sees
// (the shadowed reference, box-filtered), with the floating square's soft shadow: at 4 spp within
// 2 % in the mean and relMSE <= 5e-3 (the check), and at 16 spp the error is below that
// of 1 and 4 spp. (Edge pixels on a light's silhouette carry a floor of sub-sample noise: the
// analytic frame alone is 1-2e-3 from the truth on the tube.)
TEST(RoundLights, RatioConvergesToTheShadowedReference) {
  const int w = 64, h = 48;
  for (const Shape shape : {Shape::Disk, Shape::Sphere, Shape::Tube})
    for (const float roughness : {-1.0f, 0.4f}) {
      const Scene scene = FloorScene(shape, roughness, true);
      ReferenceOptions options;
      options.spp = 2048;
      const Image truth = test::RenderReferenceImage(scene, w, h, options);
      double worst = 0;
      for (const int spp : {1, 4, 16}) {
        const test::ImageComparison c = CompareImages(RenderRatioFrame(scene, w, h, spp), truth);
        std::printf("[ figures  ] %s over %s floor, ratio at %2d spp: mean %.4f, relMSE %.2g\n", Name(shape),
                    roughness < 0 ? "a Lambert" : "a GGX 0.4", spp, c.meanRatio, c.relMse);
        if (spp == 4) {
          EXPECT_NEAR(c.meanRatio, 1, 0.02) << Name(shape) << " " << roughness;
          EXPECT_LT(c.relMse, 5e-3) << Name(shape) << " " << roughness;
        }
        if (spp == 16) EXPECT_LT(c.relMse, worst) << Name(shape) << " " << roughness;
        worst = std::max(worst, c.relMse);
      }
    }
}

// The bundled scene of every shape (its quad textured): loads, and its ratio frame is finite and lit by
// each light.
TEST(RoundLights, BundledSceneHasEveryShape) {
  const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/round-lights/round_lights.json");
  ASSERT_EQ(scene.lights.size(), 4u);
  const LightShape shapes[] = {LightShape::Polygon, LightShape::Disk, LightShape::Sphere, LightShape::Tube};
  for (int l = 0; l < 4; ++l) EXPECT_EQ(scene.lights[l].Shape(), shapes[l]) << l;
  ASSERT_NE(scene.lights[0].Texture(), nullptr);  // the quad is textured (stained_glass.png)
  EXPECT_EQ(scene.lights[0].Texture()->Width(), 48);
  double previous = -1;
  for (int k = 1; k <= 4; ++k) {
    const Image image = RenderRatioFrame(WithFirstLights(scene, k), 48, 32, 2);
    double sum = 0;
    for (size_t i = 0; i < image.PixelCount() * 3; ++i) {
      ASSERT_TRUE(std::isfinite(image.Data()[i]) && image.Data()[i] >= 0) << i;
      sum += image.Data()[i];
    }
    EXPECT_GT(sum, previous * 1.01) << "light " << k - 1 << " adds nothing";
    previous = sum;
  }
}

}  // namespace
}  // namespace penumbra
