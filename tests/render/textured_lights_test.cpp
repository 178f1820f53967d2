// Textured quad lights through the whole pipeline: closed forms (a constant texture is the
// untextured light, a half-black one gives half), the analytic U (a sum over the light's cells)
// against the reference without shadows, and the ratio estimator against the shadowed reference.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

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

// Textures of w x h texels: colour(x, y) for x from the left, y from the top.
template <typename F>
std::shared_ptr<const LightTexture> MakeTexture(int w, int h, F colour) {
  std::vector<Vec3f> texels;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) texels.push_back(colour(x, y));
  return std::make_shared<const LightTexture>(w, h, std::move(texels));
}

// A stained-glass pattern: coloured cells, some dark, and a bright window in one corner.
std::shared_ptr<const LightTexture> PatternTexture() {
  return MakeTexture(32, 24, [](int x, int y) {
    const int cell = (x / 8) + 4 * (y / 8);
    const Vec3f colours[4] = {{1.6f, 0.4f, 0.2f}, {0.2f, 1.2f, 0.5f}, {0.3f, 0.4f, 1.8f}, {0.05f, 0.05f, 0.05f}};
    Vec3f c = colours[cell % 4] * (0.6f + 0.1f * float(cell % 5));
    if (x >= 24 && y < 6) c = Vec3f{4, 3.6f, 3};
    return c;
  });
}

// A rectangle facing down from 1.2 m (0.8 x 0.5 m), u along +x and v along +z, above the
// floating square of GlossyFloorUnderLight(true).
AreaLight TexturedQuad(std::shared_ptr<const LightTexture> texture, Vec3f radiance = Vec3f{3}) {
  const Vec3f corner{-0.3f, 1.2f, -0.25f}, eu{0.8f, 0, 0}, ev{0, 0, 0.5f};
  AreaLight light({corner, corner + eu, corner + eu + ev, corner + ev}, radiance, false, "textured");
  light.SetTexture(std::move(texture));
  return light;
}

using test::CompareImages;
using test::FloorUnderLight;
using test::ImageComparison;
using test::RenderRatioFrame;

double MaxRelativeDifference(const Image& a, const Image& b) {
  double worst = 0;
  for (size_t i = 0; i < a.PixelCount() * 3; ++i) {
    const double x = a.Data()[i], y = b.Data()[i];
    if (std::max(x, y) > 1e-6) worst = std::max(worst, std::abs(x - y) / std::max(x, y));
  }
  return worst;
}

// A texture of one colour c is the untextured light of radiance L c: in U (the sum over the
// cells equals the whole light's integral up to float rounding in the edge sums), in the
// reference and in the ratio frame (whose samples follow another mixture: statistically).
TEST(TexturedLights, ConstantTextureIsTheUntexturedLight) {
  const Vec3f colour{0.5f, 0.75f, 1.25f}, radiance{2, 3, 4};
  const auto constant = MakeTexture(5, 3, [&](int, int) { return colour; });
  for (const float roughness : {-1.0f, 0.4f}) {
    const Scene textured = FloorUnderLight(TexturedQuad(constant, radiance), roughness, true);
    AreaLight plain = TexturedQuad(nullptr, radiance * colour);
    const Scene untextured = FloorUnderLight(plain, roughness, true);
    const double analytic = MaxRelativeDifference(test::RenderAnalyticImage(textured, 48, 32),
                                                  test::RenderAnalyticImage(untextured, 48, 32));
    EXPECT_LT(analytic, 3e-4) << roughness;
    ReferenceOptions options;
    options.spp = 1024;
    const ImageComparison reference = CompareImages(test::RenderReferenceImage(textured, 48, 32, options),
                                                    test::RenderReferenceImage(untextured, 48, 32, options));
    const ImageComparison ratio =
        CompareImages(RenderRatioFrame(textured, 48, 32, 16), RenderRatioFrame(untextured, 48, 32, 16));
    std::printf(
        "[ figures  ] constant texture vs untextured, floor %.1f: analytic max diff %.2g, reference mean %.4f relMSE "
        "%.2g, ratio 16 spp mean %.4f relMSE %.2g\n",
        roughness, analytic, reference.meanRatio, reference.relMse, ratio.meanRatio, ratio.relMse);
    EXPECT_NEAR(reference.meanRatio, 1, 0.01) << roughness;
    EXPECT_NEAR(ratio.meanRatio, 1, 0.01) << roughness;
  }
}

// A white Lambert floor straight below the centre of a square light whose texture is black on one
// half: by symmetry exactly half of the untextured light's irradiance, in U and in the reference.
TEST(TexturedLights, HalfBlackTextureGivesHalf) {
  for (const bool vertical : {false, true}) {
    Scene scene = test::WhiteFloorSeenFromAbove(0.05f);
    const float h = 1.0f, a = 0.5f, radiance = 2;
    const Vec3f corner{-a, h, -a}, eu{2 * a, 0, 0}, ev{0, 0, 2 * a};
    AreaLight light({corner, corner + eu, corner + eu + ev, corner + ev}, Vec3f(radiance), false, "half");
    light.SetTexture(MakeTexture(8, 8, [&](int x, int y) { return Vec3f((vertical ? y : x) < 4 ? 0.0f : 1.0f); }));
    AddExplicitLight(scene, std::move(light), "test");
    scene.ComputeBounds();
    // The form factor of a square of side 2a centred h above the point, halved.
    const double x = a / std::sqrt(a * a + h * h);
    const double exact = 0.5 * radiance * 4 / Pi * x * std::atan(a / std::sqrt(a * a + h * h));
    const Image analytic = test::RenderAnalyticImage(scene, 4, 4);
    ReferenceOptions options;
    options.spp = 8192;
    options.pixelCenter = true;
    const Image reference = test::RenderReferenceImage(scene, 4, 4, options);
    // The four pixels about the centre, whose offsets cancel to first order.
    double m = 0, u = 0;
    for (int py = 1; py <= 2; ++py)
      for (int px = 1; px <= 2; ++px) {
        m += reference.At(px, py, 1) / 4;
        u += analytic.At(px, py, 1) / 4;
      }
    std::printf(
        "[ figures  ] half-black texture (%s): closed form %.6f, analytic %.6f (%+.2g), reference %.6f (%+.2g)\n",
        vertical ? "v" : "u", exact, u, u / exact - 1, m, m / exact - 1);
    EXPECT_NEAR(u / exact, 1, 2e-3);
    EXPECT_NEAR(m / exact, 1, 1e-2);
  }
}

// The prefiltered U against the reference without shadows, on a textured pattern.
TEST(TexturedLights, AnalyticMatchesTheUnshadowedReference) {
  const int w = 96, h = 64;
  for (const float roughness : {-1.0f, 0.25f, 0.4f, 0.6f}) {
    const Scene scene = FloorUnderLight(TexturedQuad(PatternTexture()), roughness, false);
    ReferenceOptions options;
    options.spp = 512;
    options.pixelCenter = true;
    options.shadows = false;
    const ImageComparison c =
        CompareImages(test::RenderAnalyticImage(scene, w, h), test::RenderReferenceImage(scene, w, h, options));
    std::printf("[ figures  ] textured quad over %s floor %.2f: analytic / reference mean %.4f, relMSE %.2g\n",
                roughness < 0 ? "a Lambert" : "a GGX", roughness, c.meanRatio, c.relMse);
    EXPECT_NEAR(c.meanRatio, 1, roughness < 0 ? 0.01 : 0.02) << roughness;
    EXPECT_LT(c.relMse, 1e-2) << roughness;
  }
}

// What a user gets against what a camera sees, with the floating square's shadow: at 4 spp within
// 2 % in the mean and relMSE <= 5e-3, falling from 1 to 16 spp.
TEST(TexturedLights, RatioConvergesToTheShadowedReference) {
  const int w = 64, h = 48;
  for (const float roughness : {-1.0f, 0.4f}) {
    const Scene scene = FloorUnderLight(TexturedQuad(PatternTexture()), roughness, true);
    ReferenceOptions options;
    options.spp = 2048;
    const Image truth = test::RenderReferenceImage(scene, w, h, options);
    double worst = 0;
    for (const int spp : {1, 4, 16}) {
      const ImageComparison c = CompareImages(RenderRatioFrame(scene, w, h, spp), truth);
      std::printf("[ figures  ] textured quad over %s floor, ratio at %2d spp: mean %.4f, relMSE %.2g\n",
                  roughness < 0 ? "a Lambert" : "a GGX 0.4", spp, c.meanRatio, c.relMse);
      if (spp == 4) {
        EXPECT_NEAR(c.meanRatio, 1, 0.02) << roughness;
        EXPECT_LT(c.relMse, 5e-3) << roughness;
      }
      if (spp == 16) EXPECT_LT(c.relMse, worst) << roughness;
      worst = std::max(worst, c.relMse);
    }
  }
}

}  // namespace
}  // namespace penumbra
