#include "penumbra/render/gbuffer.h"

#include <tbb/enumerable_thread_specific.h>

#include <chrono>
#include <limits>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/camera.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/timer.h"
#include "penumbra/util/flush_to_zero.h"

namespace penumbra {

SurfacePoint GBuffer::Surface(size_t i) const {
  SurfacePoint s;
  s.position = position[i];
  s.ng = geometricNormal[i];
  s.shading = Frame::FromZ(shadingNormal[i]);
  s.wo = wo[i];
  s.bsdf = bsdf[i];
  s.emitted = emitted[i];
  s.albedo = albedo[i];
  s.object = object[i];
  s.material = material[i];
  s.depth = depth[i];
  return s;
}

namespace {

// Pixel i's record of what ray met (the defaults on a miss).
void WriteRecord(const Scene& scene, const Ray& ray, const RayHit& hit, GBuffer& g, size_t i) {
  if (hit.triangle == NoHit) {
    g.valid[i] = 0;
    g.position[i] = g.geometricNormal[i] = g.shadingNormal[i] = g.wo[i] = g.emitted[i] = g.albedo[i] = Vec3f{0};
    g.depth[i] = std::numeric_limits<float>::infinity();
    g.bsdf[i] = BsdfParams{};
    g.object[i] = g.material[i] = NoHit;
    return;
  }
  const SurfacePoint s = ResolveSurface(scene, ray, hit);
  g.valid[i] = 1;
  g.position[i] = s.position;
  g.geometricNormal[i] = s.ng;
  g.shadingNormal[i] = s.shading.z;
  g.wo[i] = s.wo;
  g.depth[i] = s.depth;
  g.bsdf[i] = s.bsdf;
  g.emitted[i] = s.emitted;
  g.albedo[i] = s.albedo;
  g.object[i] = s.object;
  g.material[i] = s.material;
}

}  // namespace

void TileCameraRays(const CameraRays& camera, const Tile& tile, int width, std::vector<Ray>& rays,
                    std::vector<size_t>& pixels, Vec2f subpixel) {
  rays.clear();
  pixels.clear();
  for (int by = tile.y0; by < tile.y1; by += 4)
    for (int bx = tile.x0; bx < tile.x1; bx += 4)
      for (int y = by; y < std::min(by + 4, tile.y1); ++y)
        for (int x = bx; x < std::min(bx + 4, tile.x1); ++x) {
          rays.push_back(camera.Generate(float(x) + subpixel.x, float(y) + subpixel.y));
          pixels.push_back(size_t(y) * width + x);
        }
}

GBuffer RenderGBuffer(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                      RenderStats& stats, Vec2f subpixel) {
  GBuffer g;
  RenderGBuffer(scene, accel, camera, width, height, g, stats, subpixel);
  return g;
}

void RenderGBuffer(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                   GBuffer& g, RenderStats& stats, Vec2f subpixel) {
  const auto start = std::chrono::steady_clock::now();
  g.width = width;
  g.height = height;
  g.camera = camera;
  g.subpixel = subpixel;
  const size_t n = size_t(width) * height;
  // resize() keeps the memory of a frame of the same size: a frame loop allocates and clears
  // nothing, since the tiles below write every pixel (a miss gets the defaults).
  g.valid.resize(n);
  g.position.resize(n);
  g.geometricNormal.resize(n);
  g.shadingNormal.resize(n);
  g.wo.resize(n);
  g.depth.resize(n);
  g.bsdf.resize(n);
  g.emitted.resize(n);
  g.albedo.resize(n);
  g.object.resize(n);
  g.material.resize(n);

  const CameraRays cameraRays(camera, width, height);
  constexpr int TileSize = 16;
  struct TileRays {
    std::vector<Ray> rays;
    std::vector<RayHit> hits;
    std::vector<size_t> pixels;
  };
  tbb::enumerable_thread_specific<TileRays> workers;
  ParallelForTiles(width, height, TileSize, [&](const Tile& tile) {
    const FlushToZeroScope ftz;
    TileRays& w = workers.local();
    TileCameraRays(cameraRays, tile, width, w.rays, w.pixels, subpixel);
    w.hits.resize(w.rays.size());
    accel.IntersectCamera(w.rays, w.hits);
    // Records are written in raster order within the tile (the rays are in 4x4 blocks), so
    // that each plane's rows are filled line by line.
    const int tileWidth = tile.x1 - tile.x0;
    for (int y = tile.y0; y < tile.y1; ++y)
      for (int x = tile.x0; x < tile.x1; ++x) {
        const int bx = (x - tile.x0) & ~3, by = (y - tile.y0) & ~3;
        const int blockWidth = std::min(4, tile.x1 - tile.x0 - bx), blockHeight = std::min(4, tile.y1 - tile.y0 - by);
        const size_t k = size_t(by) * tileWidth + size_t(bx) * blockHeight + size_t((y - tile.y0 - by) * blockWidth + (x - tile.x0 - bx));
        WriteRecord(scene, w.rays[k], w.hits[k], g, size_t(y) * width + x);
      }
  });
  stats.cameraRays += n;
  stats.AddPass("gbuffer", MillisecondsSince(start));
}

Image AlbedoImage(const GBuffer& g) {
  Image img(g.width, g.height, 3);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) img.SetRgb(x, y, g.albedo[g.Index(x, y)]);
  return img;
}

Image NormalImage(const GBuffer& g) {
  Image img(g.width, g.height, 3);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) img.SetRgb(x, y, g.shadingNormal[g.Index(x, y)]);
  return img;
}

Image DepthImage(const GBuffer& g) {
  Image img(g.width, g.height, 1);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) img.At(x, y, 0) = g.depth[g.Index(x, y)];
  return img;
}

}  // namespace penumbra
