// The G-buffer's SIMD records are the scalar ResolveSurface's, bit for bit, on every ISA: on
// the bundled scenes (emitters seen by the camera), a textured scene (its textured pixels
// left to the scalar path), widths that leave partial vectors, and jittered sub-pixel rays.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {
namespace {

template <class Plane>
bool SameBits(const Plane& a, const Plane& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

void ExpectSameRecords(const GBuffer& a, const GBuffer& b, const std::string& what) {
  EXPECT_TRUE(SameBits(a.valid, b.valid)) << what << ": valid";
  EXPECT_TRUE(SameBits(a.position, b.position)) << what << ": position";
  EXPECT_TRUE(SameBits(a.geometricNormal, b.geometricNormal)) << what << ": geometricNormal";
  EXPECT_TRUE(SameBits(a.shadingNormal, b.shadingNormal)) << what << ": shadingNormal";
  EXPECT_TRUE(SameBits(a.wo, b.wo)) << what << ": wo";
  EXPECT_TRUE(SameBits(a.depth, b.depth)) << what << ": depth";
  EXPECT_TRUE(SameBits(a.bsdf, b.bsdf)) << what << ": bsdf";
  EXPECT_TRUE(SameBits(a.emitted, b.emitted)) << what << ": emitted";
  EXPECT_TRUE(SameBits(a.albedo, b.albedo)) << what << ": albedo";
  EXPECT_TRUE(SameBits(a.object, b.object)) << what << ": object";
  EXPECT_TRUE(SameBits(a.material, b.material)) << what << ": material";
}

TEST(GBufferSimd, RecordsAreTheScalarRecordsOnEveryIsa) {
  const std::string root = std::string(PENUMBRA_SOURCE_DIR);
  for (const std::string path :
       {"/scenes/glossy/glossy.gltf", "/scenes/cornell/cornell.gltf", "/scenes/two-lights/two_lights.gltf",
        "/scenes/many-lights/many_lights.gltf", "/tests/data/scenes/hierarchy.gltf", "/tests/data/scenes/room.obj"}) {
    const Scene scene = LoadScene(root + path);
    EmbreeDevice device;
    const EmbreeScene accel(device, scene);
    // The test scenes' own cameras look at a corner of them; the default camera frames them.
    const bool testScene = path.find("/tests/") == 0;
    const Camera camera = testScene ? DefaultCamera(scene) : SelectCamera(scene, -1);
    for (const auto& [w, h] : {std::pair{97, 61}, std::pair{35, 18}, std::pair{3, 2}})
      for (const Vec2f subpixel : {Vec2f{0.5f, 0.5f}, Vec2f{0.13f, 0.91f}}) {
        RenderStats stats;
        const GBuffer scalar = RenderGBuffer(scene, accel, camera, w, h, stats, subpixel, SimdIsa::Scalar);
        size_t valid = 0, textured = 0;
        for (size_t i = 0; i < scalar.valid.size(); ++i) {
          valid += scalar.valid[i];
          textured += scalar.valid[i] && scene.materials[scalar.material[i]].baseColorTexture.Valid();
        }
        if (w == 97) EXPECT_GT(valid, 200u) << path;  // the records under test are hits
        if (w == 97 && path.find("hierarchy") != std::string::npos) EXPECT_GT(textured, 100u) << path;
        for (SimdIsa isa : SupportedSimdIsas()) {
          const GBuffer simd = RenderGBuffer(scene, accel, camera, w, h, stats, subpixel, isa);
          ExpectSameRecords(simd, scalar,
                            path + " " + std::to_string(w) + "x" + std::to_string(h) + " on " + SimdIsaName(isa));
        }
      }
  }
}

}  // namespace
}  // namespace penumbra
