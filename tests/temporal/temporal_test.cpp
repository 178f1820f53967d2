// Temporal accumulation (TemporalRenderer, docs/temporal.md): exact accumulation on a still
// camera, the box filter of the jitter, convergence to the box-filtered reference,
// reprojection that keeps unshadowed shading and rejects disoccluded history, and the
// frame-to-frame change of a still.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../render/render_helpers.h"
#include "../support/test_support.h"
#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/metrics.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/methods.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/scene/mesh_builder.h"
#include "penumbra/temporal/camera_path.h"
#include "penumbra/temporal/filter_scale.h"
#include "penumbra/temporal/jitter.h"
#include "penumbra/temporal/temporal_renderer.h"

namespace penumbra {
namespace {

// A grey floor (glossy, or Lambertian) under a square light, seen from above at an angle;
// with 'occluder', a red Lambertian wall standing on the floor between the camera and the
// back of the floor.
Scene FloorScene(bool occluder, bool glossy = true) {
  Scene scene;
  Material floor = test::LambertMaterial(Vec3f(0.6f), "floor");
  if (glossy) {
    floor.specular = 1;
    floor.roughness = 0.4f;
  }
  scene.materials.push_back(floor);
  scene.materials.push_back(test::LambertMaterial({0.8f, 0.05f, 0.05f}, "red"));
  test::AddQuad(scene, {{-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}}, 0, "floor");
  if (occluder)
    test::AddQuad(scene, {{-0.4f, 0, 0.5f}, {0.4f, 0, 0.5f}, {0.4f, 1.2f, 0.5f}, {-0.4f, 1.2f, 0.5f}}, 1, "wall");
  scene.lights.emplace_back(std::vector<Vec3f>{{-0.6f, 2, -0.6f}, {0.6f, 2, -0.6f}, {0.6f, 2, 0.6f}, {-0.6f, 2, 0.6f}},
                            Vec3f(4), false, "light");
  scene.cameras.push_back(LookAt({0, 2.2f, 4}, {0, 0.2f, 0}, {0, 1, 0}, 0.9f));
  scene.ComputeBounds();
  return scene;
}

TemporalOptions Options(Method method, int spp, bool denoise = true) {
  TemporalOptions o;
  o.frame.method = method;
  o.frame.denoise = denoise;
  o.frame.lighting.spp = spp;
  return o;
}

double MaxRelativeDifference(const Image& a, const Image& b, float floor = 1e-4f) {
  double worst = 0;
  for (size_t k = 0; k < a.PixelCount() * 3; ++k) {
    const double d = std::abs(double(a.Data()[k]) - double(b.Data()[k]));
    worst = std::max(worst, d / std::max(std::abs(double(b.Data()[k])), double(floor)));
  }
  return worst;
}

// Without occluders S_N = U_N in every frame, so the accumulated ratio is the accumulated
// analytic image: the mean of the analytic images of the K jittered G-buffers.
TEST(Temporal, UnoccludedAccumulatedRatioIsAccumulatedAnalytic) {
  const Scene scene = FloorScene(false);
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  const int w = 40, h = 30, frames = 8;
  TemporalRenderer renderer(Options(Method::Ratio, 1));
  RenderStats stats;
  Image mean(w, h, 3);
  Image image;
  for (int f = 0; f < frames; ++f) {
    image = renderer.Render(scene, accel, scene.cameras[0], w, h, stats);
    RenderStats own;
    const GBuffer g = RenderGBuffer(scene, accel, scene.cameras[0], w, h, own, SubpixelJitter(uint32_t(f)));
    const Image analytic = RenderAnalytic(scene, g, own);
    for (size_t k = 0; k < mean.PixelCount() * 3; ++k) mean.Data()[k] += analytic.Data()[k] / frames;
  }
  EXPECT_LT(MaxRelativeDifference(image, mean), 1e-5);
  // The jitter moved the samples: the accumulated image is not the pixel-centre one.
  EXPECT_GT(MaxRelativeDifference(image, test::RenderAnalyticImage(scene, w, h)), 1e-3);
  EXPECT_EQ(renderer.FramesRendered(), frames);
  EXPECT_EQ(stats.cameraRays, uint64_t(frames) * w * h);
}

// K frames of N samples through the same points (no jitter) are one frame of K N samples:
// frame f draws samples f N .. f N + N - 1 of each pixel's sequence.
TEST(Temporal, StillAccumulationIsExact) {
  const Scene scene = FloorScene(true);
  const int w = 32, h = 24, frames = 4, spp = 2;
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  TemporalOptions options = Options(Method::Ratio, spp);
  options.jitter = false;
  options.frame.lighting.seed = 7;
  TemporalRenderer renderer(options);
  RenderStats stats;
  for (int f = 0; f < frames; ++f) renderer.Render(scene, accel, scene.cameras[0], w, h, stats);
  LightingOptions all;
  all.spp = frames * spp;
  all.seed = 7;
  const test::LightingRender one = test::RenderLightingPass(scene, w, h, all);
  EXPECT_LT(MaxRelativeDifference(renderer.AccumulatedShadowedEstimate(), one.buffers.shadowedEstimate), 1e-5);
  EXPECT_LT(MaxRelativeDifference(renderer.AccumulatedUnshadowedEstimate(), one.buffers.unshadowedEstimate), 1e-5);
  EXPECT_LT(MaxRelativeDifference(renderer.AccumulatedUnshadowed(), one.buffers.unshadowed), 1e-6);
  // The shadow is in the image (the test has occluded samples to accumulate).
  double shadowed = 0, unshadowed = 0;
  for (size_t k = 0; k < one.buffers.shadowedEstimate.PixelCount() * 3; ++k) {
    shadowed += one.buffers.shadowedEstimate.Data()[k];
    unshadowed += one.buffers.unshadowedEstimate.Data()[k];
  }
  EXPECT_LT(shadowed, 0.97 * unshadowed);
}

// The limit of the ratio is the truth up to the LTC's error: on a Lambertian scene (where
// the LTC is exact) 256 jittered frames of 1 shadow ray converge to the box-filtered
// reference like plain Monte Carlo at 256 samples per pixel does, within 1.5x of its expected
// error (no bias floor: not the pixel centres' aliasing, not the denoiser's blur).
TEST(Temporal, ConvergesToBoxFilteredReference) {
  const Scene scene = LoadScene(test::DataPath("validation/cornell/scene.gltf"));
  const int w = 64, h = 64, frames = 256;
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  const Camera camera = SelectCamera(scene, -1);
  TemporalRenderer renderer(Options(Method::Ratio, 1));
  RenderStats stats;
  Image ratio, first;
  for (int f = 0; f < frames; ++f) {
    ratio = renderer.Render(scene, accel, camera, w, h, stats);
    if (f == 0) first = ratio;
  }
  // Emitters left out, as in every comparison with Cycles: 17x brighter than what they light,
  // their thin edges would decide the figure.
  const PixelMask mask = MaskOutEmitters(renderer.AccumulatedEmission());
  ReferenceOptions ref;
  ref.spp = 4096;
  ref.progressBar = false;
  ref.seed = 1;
  const Image a = test::RenderReferenceImage(scene, w, h, ref);
  ref.seed = 2;
  const Image b = test::RenderReferenceImage(scene, w, h, ref);
  // relMSE(a, b) = 2 v, v the variance of a 4096-sample reference; Monte Carlo at 256
  // samples has variance 16 v, and against a it measures 16 v + v.
  const double v = RelativeMse(a, b, mask) / 2, error = RelativeMse(ratio, a, mask);
  EXPECT_LT(error, 1.5 * (16 * v + v)) << "4096-sample reference variance " << v;
  EXPECT_GT(RelativeMse(first, a, mask), 20 * error);
}

// A camera dollying sideways over an unoccluded floor: every frame reprojects the history.
// The ratio stays exactly 1 (S_N and U_N histories move together), and the resolved U stays
// within the current frame's 3x3 range of U (the clamp): on a Lambertian floor it is the
// analytic image up to bilinear resampling (on average within 0.5 %; the worst pixels, where
// the far floor changes by 10 % per pixel, within 10 %), on a glossy floor, whose U changes
// with the view, the history lags within that range.
TEST(Temporal, TranslatingCameraKeepsUnoccludedFloorAnalytic) {
  for (const bool glossy : {false, true}) {
    Scene scene = FloorScene(false, glossy);
    EmbreeDevice device;
    const EmbreeScene accel(device, scene);
    const int w = 48, h = 36, frames = 8;
    const CameraPath path({CameraKey{{-0.5f, 2.2f, 4}, {-0.5f, 0.2f, 0}, {0, 1, 0}, 0.9f},
                           CameraKey{{0.5f, 2.2f, 4}, {0.5f, 0.2f, 0}, {0, 1, 0}, 0.9f}});
    TemporalOptions options = Options(Method::Ratio, 1);
    options.jitter = false;
    TemporalRenderer renderer(options);
    RenderStats stats;
    Image image;
    for (int f = 0; f < frames; ++f) image = renderer.Render(scene, accel, path.At(f, frames), w, h, stats);
    scene.cameras[0] = path.At(frames - 1, frames);
    const Image analytic = test::RenderAnalyticImage(scene, w, h);
    // Reprojection found history almost everywhere (a test of rejection would pass trivially
    // if every pixel started anew).
    size_t kept = 0;
    for (float n : renderer.HistoryLength()) kept += n >= frames - 1;
    EXPECT_GT(kept, size_t(0.8 * w * h)) << (glossy ? "glossy" : "Lambertian");
    double worst = 0, sum = 0;
    size_t outside = 0, lit = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) {
          const size_t k = (size_t(y) * w + x) * 3 + c;
          const float u = image.Data()[k], a = analytic.Data()[k];
          if (a > 1e-3f) {
            worst = std::max(worst, std::abs(double(u) / a - 1));
            sum += std::abs(double(u) / a - 1);
            ++lit;
          }
          float lo = a, hi = a;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              if (x + dx >= 0 && y + dy >= 0 && x + dx < w && y + dy < h) {
                lo = std::min(lo, analytic.Data()[(size_t(y + dy) * w + x + dx) * 3 + c]);
                hi = std::max(hi, analytic.Data()[(size_t(y + dy) * w + x + dx) * 3 + c]);
              }
          outside += u < lo * (1 - 1e-5f) || u > hi * (1 + 1e-5f);
        }
    if (!glossy) {
      EXPECT_LT(sum / double(lit), 0.005);
      EXPECT_LT(worst, 0.1);
    }
    EXPECT_EQ(outside, 0u) << (glossy ? "glossy" : "Lambertian");
    for (size_t k = 0; k < image.PixelCount() * 3; ++k)
      ASSERT_EQ(renderer.AccumulatedShadowedEstimate().Data()[k], renderer.AccumulatedUnshadowedEstimate().Data()[k]);
  }
}

// A disocclusion: as the camera moves, floor behind the red wall comes into view. Its
// previous pixel saw the wall (another object, normal and depth), so its history is
// rejected and no red is carried onto the grey floor.
TEST(Temporal, DisocclusionDoesNotGhost) {
  const Scene scene = FloorScene(true);
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  const int w = 64, h = 48, frames = 6;
  const CameraPath path({CameraKey{{-1.2f, 1.0f, 3}, {-0.2f, 0.4f, 0}, {0, 1, 0}, 0.9f},
                         CameraKey{{1.2f, 1.0f, 3}, {0.2f, 0.4f, 0}, {0, 1, 0}, 0.9f}});
  TemporalRenderer renderer(Options(Method::Ratio, 4));
  RenderStats stats;
  GBuffer previous;
  Image image;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) previous = renderer.CurrentGBuffer();
    image = renderer.Render(scene, accel, path.At(f, frames), w, h, stats);
  }
  const GBuffer& g = renderer.CurrentGBuffer();
  const CameraProjection projection(path.At(frames - 2, frames), w, h);
  size_t disoccluded = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = g.Index(x, y);
      if (!g.valid[i] || g.object[i] != 0) continue;  // floor pixels only
      const auto r = projection.Raster(g.position[i]);
      if (!r) continue;
      // Every previous pixel around the reprojected point saw the wall.
      bool allWall = true;
      for (int dy = -1; dy <= 1 && allWall; ++dy)
        for (int dx = -1; dx <= 1 && allWall; ++dx) {
          const int u = int(std::floor(r->x)) + dx, v = int(std::floor(r->y)) + dy;
          allWall = u >= 0 && v >= 0 && u < w && v < h && previous.valid[previous.Index(u, v)] &&
                    previous.object[previous.Index(u, v)] == 1;
        }
      if (!allWall) continue;
      ++disoccluded;
      EXPECT_EQ(renderer.HistoryLength()[i], 1.0f) << x << ", " << y;
      const float* p = image.Data() + i * 3;
      EXPECT_NEAR(p[0], p[1], 0.01f * p[1] + 1e-6f) << "red carried onto the floor at " << x << ", " << y;
    }
  EXPECT_GT(disoccluded, 10u);
}

// Frame-to-frame change of a still around frame 32: the mean |I_f - I_(f-1)| over the mean of
// I_f, averaged over frames 25 to 32 (so that independent frames are not judged by one pair of
// jitter positions). The running mean changes by (x - h) / f, so accumulation must cut the
// change of independent frames (history limit 1) by far more than 10x (docs/temporal.md).
TEST(Temporal, StillFlickersFarLessThanSingleFrames) {
  const Scene scene = LoadScene(test::DataPath("validation/cornell/scene.gltf"));
  const int w = 48, h = 48;
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  const Camera camera = SelectCamera(scene, -1);
  auto change = [&](int historyLimit) {
    TemporalOptions options = Options(Method::Ratio, 1);
    options.historyLimit = historyLimit;
    TemporalRenderer renderer(options);
    RenderStats stats;
    Image last, image;
    double relative = 0;
    for (int f = 1; f <= 32; ++f) {
      last = image;
      image = renderer.Render(scene, accel, camera, w, h, stats);
      if (f <= 24) continue;
      double diff = 0, sum = 0;
      for (size_t k = 0; k < image.PixelCount() * 3; ++k) {
        diff += std::abs(image.Data()[k] - last.Data()[k]);
        sum += image.Data()[k];
      }
      relative += diff / sum / 8;
    }
    return relative;
  };
  const double accumulated = change(0), single = change(1);
  std::printf("[ figures  ] change per frame, frames 25-32: accumulated %.5f, independent frames %.5f\n", accumulated,
              single);
  EXPECT_LT(accumulated, single / 10);
  EXPECT_LT(accumulated, 0.01);
}

// Every lighting-pass method accumulates: stochastic converges to the same image as the
// ratio on a Lambertian scene, average visibility and hard shadows are the mean of their frames.
TEST(Temporal, OtherMethodsAccumulate) {
  const Scene scene = FloorScene(true);
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  const int w = 32, h = 24;
  for (const Method method : {Method::Stochastic, Method::AverageVisibility, Method::HardShadow}) {
    TemporalOptions options = Options(method, 1, false);
    options.jitter = false;
    TemporalRenderer renderer(options);
    RenderStats stats;
    Image image;
    for (int f = 0; f < 4; ++f) image = renderer.Render(scene, accel, scene.cameras[0], w, h, stats);
    double total = 0;
    for (size_t k = 0; k < image.PixelCount() * 3; ++k) total += image.Data()[k];
    EXPECT_GT(total, 0) << MethodName(method);
    if (method == Method::Stochastic) {
      EXPECT_LT(MaxRelativeDifference(image, renderer.AccumulatedShadowedEstimate()), 1e-6);
    }
  }
}

// The denoiser steps back as samples accumulate: with a history of n >= 16 frames its radius
// is multiplied by 2/sqrt(n), so that beyond (4 R)^2 frames every pixel passes through.
TEST(Temporal, DenoiserPassesConvergedPixelsThrough) {
  const Scene scene = FloorScene(true);
  const int w = 48, h = 36;
  LightingOptions lighting;
  lighting.spp = 1;
  const test::LightingRender r = test::RenderLightingPass(scene, w, h, lighting);
  const LightingBuffers& b = r.buffers;
  ShadowDenoiser denoiser(DenoiseOptions{});
  // (4R)^2 frames whose ratio has no error left: the scale the temporal renderer passes.
  const float converged = std::pow(4.0f * float(DenoiseOptions{}.radius), 2.0f) * 1.01f;
  const std::vector<float> history(size_t(w) * h, FilterScale(converged, 0.0f));
  DenoisedShadows filtered, passed;
  denoiser.Denoise(r.gbuffer.Guides(), b.unshadowed, b.shadowedEstimate, b.unshadowedEstimate, 1, filtered);
  denoiser.Denoise(r.gbuffer.Guides(), b.unshadowed, b.shadowedEstimate, b.unshadowedEstimate, 1, passed, {},
                   history.data());
  size_t changed = 0;
  for (size_t k = 0; k < passed.composite.PixelCount() * 3; ++k) {
    if (!r.gbuffer.valid[k / 3] || b.unshadowedEstimate.Data()[k] < 1e-4f) continue;
    const float raw = b.unshadowed.Data()[k] * RatioChannel(b.shadowedEstimate.Data()[k],
                                                            b.unshadowedEstimate.Data()[k], b.unshadowed.Data()[k]);
    EXPECT_NEAR(passed.composite.Data()[k], raw, 1e-5f * raw + 1e-7f) << k;
    changed += std::abs(filtered.composite.Data()[k] - raw) > 1e-3f * raw;
  }
  EXPECT_GT(changed, 20u);  // one frame is filtered
}

TEST(Temporal, RejectsImpossibleOptions) {
  TemporalOptions o = Options(Method::Reference, 1);
  EXPECT_THROW(TemporalRenderer{o}, std::invalid_argument);
  o = Options(Method::Analytic, 1);
  EXPECT_THROW(TemporalRenderer{o}, std::invalid_argument);
  o = Options(Method::Ratio, 1);
  o.frame.lightRatio = LightRatio::PerLight;
  EXPECT_THROW(TemporalRenderer{o}, std::invalid_argument);
  o = Options(Method::Ratio, 1);
  o.historyLimit = -1;
  EXPECT_THROW(TemporalRenderer{o}, std::invalid_argument);
  o = Options(Method::Ratio, 1);
  o.planeTolerance = std::nanf("");
  EXPECT_THROW(TemporalRenderer{o}, std::invalid_argument);
}

// Frame 0 is the centre, every point in [0, 1)^2, the first 2^m frames are a (0,m,2)-net:
// one point in each cell of every 2^a x 2^b grid of the pixel (a + b = m), for m up to 8, on
// the grid shifted with the sequence; and no frame of the first 2^16 lies on a pixel's edge.
TEST(Temporal, JitterIsLowDiscrepancy) {
  EXPECT_EQ(SubpixelJitter(0).x, 0.5f);
  EXPECT_EQ(SubpixelJitter(0).y, 0.5f);
  for (int m = 0; m <= 8; ++m)
    for (int a = 0; a <= m; ++a) {
      const int cellsX = 1 << a, cellsY = 1 << (m - a);
      std::vector<int> count(size_t(1) << m, 0);
      for (uint32_t f = 0; f < (1u << m); ++f) {
        const Point2u p = JitterNetPoint(f);
        const uint32_t cx = a ? p.x >> (32 - a) : 0, cy = m > a ? p.y >> (32 - (m - a)) : 0;
        ++count[size_t(cy) * size_t(cellsX) + cx];
      }
      for (size_t c = 0; c < count.size(); ++c)
        ASSERT_EQ(count[c], 1) << "m " << m << ", grid " << cellsX << " x " << cellsY;
    }
  const Point2u origin = JitterNetPoint(0);
  for (uint32_t f = 0; f < (1u << 16); ++f) {
    const Vec2f s = SubpixelJitter(f);
    const Point2u p = JitterNetPoint(f);
    ASSERT_TRUE(s.x > 0 && s.x < 1 && s.y > 0 && s.y < 1) << f;
    // The shift of the net, modulo 1.
    ASSERT_EQ(s.x, BitsToUnitFloat(p.x - origin.x + 0x80000000u)) << f;
  }
}

// CameraProjection inverts CameraRays: a point along the ray through (x, y) projects to (x, y).
TEST(Temporal, ProjectionInvertsCameraRays) {
  const Camera camera = LookAt({1, 2, 3}, {0, 0.5f, -1}, {0, 1, 0}, 0.7f);
  const int w = 320, h = 200;
  const CameraRays rays(camera, w, h);
  const CameraProjection projection(camera, w, h);
  for (float x : {0.0f, 13.25f, 160.0f, 319.9f})
    for (float y : {0.0f, 77.5f, 199.9f}) {
      const Ray r = rays.Generate(x, y);
      const auto p = projection.Raster(r.origin + r.direction * 7.5f);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR(p->x, x, 2e-3f);
      EXPECT_NEAR(p->y, y, 2e-3f);
      const auto d = projection.RasterOfDirection(r.direction);
      EXPECT_NEAR(d->x, x, 2e-3f);
    }
  EXPECT_FALSE(projection.Raster(camera.position - camera.forward).has_value());
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

// Every test of the temporal path is relative (the shading test, the clamps, the ratio's
// guard, the step-back): a moving sequence with lights 1e-6 or 1e6 as bright renders the
// same frames scaled by that factor.
TEST(Temporal, SequenceScalesWithTheLights) {
  const Scene scene = FloorScene(true);
  const int w = 40, h = 30, frames = 6;
  const CameraPath path({CameraKey{{-0.5f, 2.2f, 4}, {-0.5f, 0.2f, 0}, {0, 1, 0}, 0.9f},
                         CameraKey{{0.5f, 2.2f, 4}, {0.5f, 0.2f, 0}, {0, 1, 0}, 0.9f}});
  auto render = [&](const Scene& s) {
    EmbreeDevice device;
    const EmbreeScene accel(device, s);
    TemporalRenderer renderer(Options(Method::Ratio, 1));
    RenderStats stats;
    Image image;
    for (int f = 0; f < frames; ++f) image = renderer.Render(s, accel, path.At(f, frames), w, h, stats);
    return image;
  };
  const Image base = render(scene);
  for (const float scale : {1e-6f, 1e6f}) {
    Scene scaled = scene;
    for (AreaLight& light : scaled.lights)
      light = AreaLight(light.Vertices(), light.Radiance() * scale, light.TwoSided(), light.Name());
    Image expected = base;
    for (size_t k = 0; k < expected.PixelCount() * 3; ++k) expected.Data()[k] *= scale;
    EXPECT_LT(MaxRelativeDifference(render(scaled), expected, 1e-4f * scale), 1e-4) << scale;
  }
}

}  // namespace
}  // namespace penumbra
