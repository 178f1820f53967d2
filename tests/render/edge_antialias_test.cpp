// Edge anti-aliasing of G-buffer frames (render/edge_antialias.h): it finds exactly the
// pixels that straddle surfaces, box-filters them (the analytic image converges to the
// box-filtered reference there), keeps the shadows' factors, leaves every other pixel alone,
// and is deterministic on any thread count.

#include <gtest/gtest.h>

#include <utility>

#include "../support/threads.h"
#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/metrics.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/edge_antialias.h"
#include "penumbra/render/frame.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

// A Lambertian floor seen at an angle, a floating quad over it (a silhouette and a shadow)
// and a light above: every edge is a change of object.
Scene FloorAndPanel() {
  Scene scene;
  scene.materials.push_back(test::LambertMaterial(Vec3f(0.8f), "floor"));
  scene.materials.push_back(test::LambertMaterial(Vec3f(0.3f, 0.6f, 0.2f), "panel"));
  test::AddQuad(scene, {{-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}}, 0, "floor");
  test::AddQuad(scene, {{-0.6f, 0.7f, -0.5f}, {-0.2f, 0.7f, 0.6f}, {0.7f, 0.7f, 0.4f}, {0.4f, 0.7f, -0.6f}}, 1,
                "panel");
  scene.lights.emplace_back(std::vector<Vec3f>{{-0.4f, 2, -0.4f}, {0.4f, 2, -0.4f}, {0.4f, 2, 0.4f}, {-0.4f, 2, 0.4f}},
                            Vec3f(6), false, "light");
  Camera camera;
  camera.position = {0.3f, 2.2f, 3.2f};
  camera.forward = Normalize(Vec3f{-0.3f, -2.0f, -3.2f});
  camera.right = Normalize(Cross(camera.forward, Vec3f{0, 1, 0}));
  camera.up = Cross(camera.right, camera.forward);
  camera.yfov = 0.9f;
  scene.cameras.push_back(camera);
  return scene;
}

constexpr int W = 64, H = 48;

PixelMask EdgeMask(const std::vector<uint32_t>& edges) {
  PixelMask mask(size_t(W) * H, 0);
  for (uint32_t p : edges) mask[p] = 1;
  return mask;
}

struct Rendered {
  GBuffer gbuffer;
  Image image;
};

// --method analytic, edges sub-sampled with 'samples' rays (0: pixel centres only).
Rendered AnalyticFrame(const Scene& scene, int samples) {
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  RenderStats stats;
  Rendered r{RenderGBuffer(scene, accel, scene.cameras[0], W, H, stats), {}};
  r.image = RenderAnalytic(scene, r.gbuffer, stats);
  EdgeAntialiasOptions options;
  options.samples = samples;
  AntialiasEdges(scene, accel, r.gbuffer, nullptr, options, r.image, stats);
  return r;
}

Rendered RatioFrame(const Scene& scene, int samples, int spp) {
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  RenderStats stats;
  Rendered r{RenderGBuffer(scene, accel, scene.cameras[0], W, H, stats), {}};
  FrameOptions options;
  options.lighting.spp = spp;
  options.edgeSamples = samples;
  FrameRenderer renderer(options);
  r.image = renderer.Render(scene, accel, r.gbuffer, stats);
  return r;
}

TEST(EdgeAntialias, FindsExactlyThePixelsBesideAnotherSurface) {
  const Scene scene = FloorAndPanel();
  const Rendered r = AnalyticFrame(scene, 0);
  const GBuffer& g = r.gbuffer;
  const PixelMask edge = EdgeMask(FindEdgePixels(g));
  int count = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      // The floor and the panel are planes: only a change of coverage or object beside a pixel
      // (4-neighbourhood) makes it an edge pixel.
      bool differs = false;
      for (const auto& [dx, dy] : {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
        const int qx = x + dx, qy = y + dy;
        if (qx < 0 || qy < 0 || qx >= W || qy >= H) continue;
        const size_t i = g.Index(x, y), q = g.Index(qx, qy);
        differs |= g.valid[i] != g.valid[q] || (g.valid[i] && g.object[i] != g.object[q]);
      }
      EXPECT_EQ(edge[g.Index(x, y)], differs ? 1 : 0) << x << ", " << y;
      count += differs;
    }
  EXPECT_GT(count, 60);  // the panel's outline and the floor's far edge
  EXPECT_LT(count, W * H / 4);
}

// Where a pixel straddles the panel and the floor, the camera sees the mean over the pixel:
// the box-filtered reference (unshadowed, the truth of the analytic image on Lambert
// surfaces, whose LTC is exact). Pixel centres miss it by the coverage; 64 sub-samples meet it.
TEST(EdgeAntialias, AnalyticEdgesConvergeToTheBoxFilteredReference) {
  const Scene scene = FloorAndPanel();
  ReferenceOptions ref;
  ref.spp = 1024;
  ref.shadows = false;
  ref.progressBar = false;
  const Image truth = test::RenderReferenceImage(scene, W, H, ref);
  const Rendered centre = AnalyticFrame(scene, 0), aa = AnalyticFrame(scene, 64);
  const PixelMask edges = EdgeMask(FindEdgePixels(centre.gbuffer));
  const double centreError = RelativeMse(centre.image, truth, edges), aaError = RelativeMse(aa.image, truth, edges);
  // The reference's own noise at 1024 spp on these pixels, from a second seed.
  ref.seed = 7;
  const double noise = RelativeMse(test::RenderReferenceImage(scene, W, H, ref), truth, edges) / 2;
  std::printf("[ figures  ] analytic edge pixels relMSE: centres %.3g, 64 sub-samples %.3g, reference noise %.3g\n",
              centreError, aaError, noise);
  EXPECT_LT(aaError, centreError / 50);  // measured: 480x
  EXPECT_GT(aaError, noise);             // what is left is the 64 sub-samples' own variance
  // Off the edges nothing changes.
  PixelMask rest(edges.size());
  for (size_t i = 0; i < rest.size(); ++i) rest[i] = !edges[i];
  EXPECT_EQ(Mse(aa.image, centre.image, rest), 0.0);
}

// The ratio frame: sub-samples keep the shadow of the pixel they borrow from (its denoised
// S/U), so the panel's shadow on the floor stays where it is and the edge pixels approach
// the box-filtered shadowed reference.
TEST(EdgeAntialias, RatioEdgesKeepTheirShadowsAndApproachTheBoxFilter) {
  const Scene scene = FloorAndPanel();
  ReferenceOptions ref;
  ref.spp = 1024;
  ref.progressBar = false;
  const Image truth = test::RenderReferenceImage(scene, W, H, ref);
  const Rendered centre = RatioFrame(scene, 0, 16), aa = RatioFrame(scene, 16, 16);
  const PixelMask edges = EdgeMask(FindEdgePixels(centre.gbuffer));
  const double centreError = RelativeMse(centre.image, truth, edges), aaError = RelativeMse(aa.image, truth, edges);
  PixelMask all(edges.size(), 1);
  std::printf("[ figures  ] ratio 16 spp relMSE, edge pixels: centres %.3g, 16 sub-samples %.3g; image: %.3g, %.3g\n",
              centreError, aaError, RelativeMse(centre.image, truth, all), RelativeMse(aa.image, truth, all));
  EXPECT_LT(aaError, centreError / 4);                                                        // measured: 21x
  EXPECT_LT(RelativeMse(aa.image, truth, all), RelativeMse(centre.image, truth, all) / 1.5);  // measured: 3.6x
  const Vec3f meanAa = MaskedMean(aa.image, all), meanTruth = MaskedMean(truth, all);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(meanAa[c] / meanTruth[c], 1.0, 0.01) << c;
}

// Without occluders S_N = U_N, every factor is exactly 1, and the ratio frame is the
// anti-aliased analytic image bit for bit.
TEST(EdgeAntialias, UnshadowedRatioFrameIsTheAntialiasedAnalyticImage) {
  Scene scene = FloorAndPanel();
  scene.lights[0] = AreaLight(
      std::vector<Vec3f>{{-0.4f, 0.5f, -0.4f}, {0.4f, 0.5f, -0.4f}, {0.4f, 0.5f, 0.4f}, {-0.4f, 0.5f, 0.4f}}, Vec3f(6),
      false, "light");  // under the panel: nothing casts a shadow
  const Rendered analytic = AnalyticFrame(scene, 16), ratio = RatioFrame(scene, 16, 2);
  ASSERT_FALSE(FindEdgePixels(ratio.gbuffer).empty());
  size_t differ = 0;
  for (size_t i = 0; i < ratio.image.PixelCount() * 3; ++i) differ += ratio.image.Data()[i] != analytic.image.Data()[i];
  EXPECT_EQ(differ, 0u);
}

TEST(EdgeAntialias, SameImageOnAnyThreadCount) {
  const Scene scene = FloorAndPanel();
  const Image one = test::RunOnThreads(1, [&] { return RatioFrame(scene, 16, 1).image; });
  for (int threads : test::kThreadCounts) {
    const Image other = test::RunOnThreads(threads, [&] { return RatioFrame(scene, 16, 1).image; });
    PixelMask all(size_t(W) * H, 1);
    EXPECT_EQ(Mse(one, other, all), 0.0) << threads;
  }
}

}  // namespace
}  // namespace penumbra
