// The SIMD search for edge pixels finds exactly the scalar reference's pixels, on every ISA:
// on rendered G-buffers whose widths leave partial vectors, with and without the image's
// contrast test, and on hostile records (random coverage, objects, normals, NaN and infinite
// values).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/math/rng.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/edge_pixels.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/simd_isa.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

void ExpectSameOnEveryIsa(const GBuffer& g, const Image* image, float contrast, const std::string& what) {
  const std::vector<uint32_t> scalar = FindEdgePixels(g, image, contrast, SimdIsa::Scalar);
  for (SimdIsa isa : SupportedSimdIsas())
    EXPECT_EQ(FindEdgePixels(g, image, contrast, isa), scalar) << what << " on " << SimdIsaName(isa);
}

TEST(EdgePixels, SimdFindsTheScalarPixelsOnRenderedScenes) {
  for (const std::string name : {"glossy/glossy.gltf", "cornell/cornell.gltf", "many-lights/many_lights.gltf"}) {
    const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name);
    EmbreeDevice device;
    const EmbreeScene accel(device, scene);
    // 16-lane vectors: 97 and 33 leave partial vectors, 16 one whole vector plus the first
    // pixel, 1 and 2 no vector at all.
    for (const auto& [w, h] :
         {std::pair{97, 61}, std::pair{33, 20}, std::pair{16, 9}, std::pair{2, 3}, std::pair{1, 5}}) {
      RenderStats stats;
      const GBuffer g = RenderGBuffer(scene, accel, SelectCamera(scene, -1), w, h, stats);
      const std::string what = name + " at " + std::to_string(w) + "x" + std::to_string(h);
      ExpectSameOnEveryIsa(g, nullptr, 0, what);
      const Image analytic = test::RenderAnalyticImage(scene, w, h);
      ExpectSameOnEveryIsa(g, &analytic, 0.05f, what + " with contrast");
      if (w == 97) EXPECT_GT(FindEdgePixels(g, nullptr, 0, SimdIsa::Scalar).size(), 50u) << what;
    }
  }
}

TEST(EdgePixels, SimdFindsTheScalarPixelsOnHostileRecords) {
  const int w = 53, h = 11;
  const size_t n = size_t(w) * h;
  Rng rng(3);
  GBuffer g;
  g.Resize(w, h);
  const float specials[] = {std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            0.0f,
                            -0.0f,
                            1e30f,
                            1e-30f};
  auto value = [&](float scale) {
    return rng.Uniform() < 0.05f ? specials[size_t(rng.Uniform() * 7) % 7] : (2 * rng.Uniform() - 1) * scale;
  };
  for (size_t i = 0; i < n; ++i) {
    g.valid[i] = rng.Uniform() < 0.9f;
    g.object[i] = rng.Uniform() < 0.8f ? 1 : uint32_t(rng.Uniform() * 4);
    g.material[i] = rng.Uniform() < 0.9f ? 0 : NoHit;
    // Mostly smooth, a plane with small bumps; sometimes anything.
    const Vec3f n0 = Normalize(Vec3f{0.1f * value(1), 1, 0.1f * value(1)});
    g.shadingNormal[i] = rng.Uniform() < 0.9f ? n0 : Vec3f{value(1), value(1), value(1)};
    g.geometricNormal[i] = rng.Uniform() < 0.9f ? Vec3f{0, 1, 0} : Vec3f{value(1), value(1), value(1)};
    g.position[i] = Vec3f{float(i % w), 0.01f * value(1), float(i / w)};
    if (rng.Uniform() < 0.05f) g.position[i].y = value(1e3f);
    g.depth[i] = rng.Uniform() < 0.95f ? 5 + rng.Uniform() : value(10);
  }
  Image image(w, h, 3);
  for (size_t i = 0; i < n; ++i)
    image.SetRgb(int(i % w), int(i / w), Vec3f(rng.Uniform() < 0.05f ? value(1) : rng.Uniform()));
  ExpectSameOnEveryIsa(g, nullptr, 0, "hostile records");
  ExpectSameOnEveryIsa(g, &image, 0.05f, "hostile records with contrast");
}

}  // namespace
}  // namespace penumbra
