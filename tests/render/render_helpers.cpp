#include "render_helpers.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/math/constants.h"

#include "penumbra/image/metrics.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/frame.h"
#include "penumbra/scene/light_surface.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/scene/mesh_builder.h"

namespace penumbra::test {

Material LambertMaterial(Vec3f albedo, const std::string& name) {
  Material m;
  m.name = name;
  m.baseColor = albedo;
  m.metallic = 0;
  m.specular = 0;
  m.doubleSided = true;
  return m;
}

void AddQuad(Scene& scene, std::vector<Vec3f> corners, uint32_t material, const std::string& name) {
  const uint32_t object = uint32_t(scene.objectNames.size());
  scene.objectNames.push_back(name);
  PrimitiveData data;
  data.positions = std::move(corners);
  data.indices = {0, 1, 2, 0, 2, 3};
  AppendPrimitive(scene, data, Transform{}, material, object, "test", name);
}

Vec3f UniformSphere(Rng& rng) {
  const float z = 1 - 2 * rng.Uniform(), phi = TwoPi * rng.Uniform();
  const float r = std::sqrt(std::max(0.0f, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

Scene GlossyFloorScene(bool occluder) {
  Scene scene;
  Material floor = LambertMaterial(Vec3f(0.6f, 0.5f, 0.4f), "floor");
  floor.specular = 1;
  floor.roughness = 0.35f;
  scene.materials.push_back(floor);
  AddQuad(scene, {{-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}}, 0, "floor");
  if (occluder)
    AddQuad(scene, {{-0.3f, 0.6f, -0.3f}, {-0.3f, 0.6f, 0.3f}, {0.3f, 0.6f, 0.3f}, {0.3f, 0.6f, -0.3f}}, 0, "blocker");
  Camera camera;
  camera.position = {0, 2.5f, 3};
  camera.forward = Normalize(Vec3f{0, -2.5f, -3});
  camera.right = {1, 0, 0};
  camera.up = Cross(camera.right, camera.forward);
  camera.yfov = 0.9f;
  scene.cameras.push_back(camera);
  scene.ComputeBounds();
  return scene;
}

Scene WhiteFloorSeenFromAbove(float yfov) {
  Scene scene;
  scene.materials.push_back(LambertMaterial(Vec3f(1), "floor"));
  AddQuad(scene, {{-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}}, 0, "floor");
  Camera camera;
  camera.position = {0, 0.5f, 0};
  camera.forward = {0, -1, 0};
  camera.right = {1, 0, 0};
  camera.up = Cross(camera.right, camera.forward);
  camera.yfov = yfov;
  scene.cameras.push_back(camera);
  return scene;
}

Scene FloorUnderLight(AreaLight light, float roughness, bool occluder) {
  Scene scene = GlossyFloorScene(occluder);
  Material& floor = scene.materials[0];
  if (roughness < 0) {
    floor = LambertMaterial(Vec3f(0.8f), "floor");
  } else {
    floor.baseColor = Vec3f(1);
    floor.metallic = 1;
    floor.roughness = roughness;
  }
  AddExplicitLight(scene, std::move(light), "test");
  scene.ComputeBounds();
  return scene;
}

Image RenderRatioFrame(const Scene& scene, int width, int height, int spp) {
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  RenderStats stats;
  const GBuffer g = RenderGBuffer(scene, accel, SelectCamera(scene, -1), width, height, stats);
  FrameOptions options;
  options.lighting.spp = spp;
  FrameRenderer renderer(options);
  return renderer.Render(scene, accel, g, stats);
}

ImageComparison CompareImages(const Image& candidate, const Image& reference) {
  return {MaskedMean(candidate, {}).y / MaskedMean(reference, {}).y, RelativeMse(candidate, reference, {})};
}

SurfacePoint BentSurface(Vec3f p, Vec3f ng, Vec3f wo, float bend, Rng& rng) {
  SurfacePoint s;
  s.position = p;
  s.ng = Normalize(ng);
  Vec3f n = s.ng;
  if (bend > 0) n = Normalize(s.ng + UniformSphere(rng) * bend);
  if (Dot(n, s.ng) <= 0) n = s.ng;
  s.shading = Frame::FromZ(n);
  s.wo = Normalize(Dot(wo, s.ng) < 0 ? -wo : wo);
  return s;
}

GBuffer GBufferOf(const std::vector<SurfacePoint>& points) {
  GBuffer g;
  g.width = int(points.size());
  g.height = 1;
  for (const SurfacePoint& s : points) {
    g.valid.push_back(1);
    g.position.push_back(s.position);
    g.geometricNormal.push_back(s.ng);
    g.shadingNormal.push_back(s.shading.z);
    g.wo.push_back(s.wo);
    g.depth.push_back(s.depth);
    g.bsdf.push_back(s.bsdf);
    g.emitted.push_back(s.emitted);
    g.albedo.push_back(s.albedo);
    g.object.push_back(s.object);
    g.material.push_back(s.material);
  }
  return g;
}

std::vector<uint32_t> AllPixels(const GBuffer& g) {
  std::vector<uint32_t> pixels(size_t(g.width) * g.height);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = uint32_t(i);
  return pixels;
}

Image RenderAnalyticImage(const Scene& scene, int width, int height) {
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  RenderStats stats;
  const GBuffer g = RenderGBuffer(scene, accel, SelectCamera(scene, -1), width, height, stats);
  return RenderAnalytic(scene, g, stats);
}

Image RenderReferenceImage(const Scene& scene, int width, int height, const ReferenceOptions& options) {
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  RenderStats stats;
  ReferenceOptions quiet = options;
  quiet.progressBar = false;
  return RenderReference(scene, accel, SelectCamera(scene, -1), width, height, quiet, stats);
}

LightingRender RenderLightingPass(const Scene& scene, int width, int height, const LightingOptions& options) {
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  LightingRender r;
  r.gbuffer = RenderGBuffer(scene, accel, SelectCamera(scene, -1), width, height, r.stats);
  r.buffers = RenderLighting(scene, accel, r.gbuffer, options, r.stats);
  return r;
}

Image RenderReferenceFile(const std::string& path, int width, int height, const ReferenceOptions& options) {
  return RenderReferenceImage(LoadScene(path), width, height, options);
}

SeedStatistics SeedStatisticsOf(int count, const std::function<Image(int)>& render) {
  Image sum, sumSq;
  for (int k = 0; k < count; ++k) {
    const Image img = render(k);
    if (k == 0) sum = sumSq = Image(img.Width(), img.Height(), img.Channels());
    for (size_t i = 0; i < img.PixelCount() * size_t(img.Channels()); ++i) {
      sum.Data()[i] += img.Data()[i];
      sumSq.Data()[i] += img.Data()[i] * img.Data()[i];
    }
  }
  SeedStatistics s{Image(sum.Width(), sum.Height(), sum.Channels()), Image(sum.Width(), sum.Height(), sum.Channels())};
  for (size_t i = 0; i < sum.PixelCount() * size_t(sum.Channels()); ++i) {
    const double m = sum.Data()[i] / count;
    s.mean.Data()[i] = float(m);
    s.variance.Data()[i] = float(std::max(0.0, (sumSq.Data()[i] - count * m * m) / (count - 1)));
  }
  return s;
}

SeedStatistics RenderSeeds(const Scene& scene, int width, int height, ReferenceOptions options, int count) {
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  const Camera camera = SelectCamera(scene, -1);
  options.progressBar = false;
  return SeedStatisticsOf(count, [&](int k) {
    options.seed = 1000 + k;
    RenderStats stats;
    return RenderReference(scene, accel, camera, width, height, options, stats);
  });
}

}  // namespace penumbra::test
