#include "penumbra/render/gbuffer.h"

#include <tbb/enumerable_thread_specific.h>

#include <chrono>
#include <limits>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/gbuffer_simd.h"
#include "penumbra/util/flush_to_zero.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/prefetch.h"
#include "penumbra/util/timer.h"

namespace penumbra {

void GBuffer::Resize(int w, int h) {
  width = w;
  height = h;
  const size_t n = size_t(w) * size_t(h);
  valid.resize(n);
  position.resize(n);
  geometricNormal.resize(n);
  shadingNormal.resize(n);
  wo.resize(n);
  depth.resize(n);
  bsdf.resize(n);
  emitted.resize(n);
  albedo.resize(n);
  object.resize(n);
  material.resize(n);
}

DenoiseGuides GBuffer::Guides() const {
  const size_t n = size_t(width) * size_t(height);
  const auto plane = [n](const auto& v) { return v.size() == n ? v.data() : nullptr; };
  return {width, height, plane(valid), plane(position), plane(geometricNormal), plane(depth)};
}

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

constexpr int TileSize = 16;

// Where pixel (x, y)'s camera ray lies among the tile's packets (TileCameraPackets): packet *
// 16 + lane.
size_t PacketLane(const Tile& tile, int x, int y) {
  const int bx = (x - tile.x0) & ~3, by = (y - tile.y0) & ~3;
  const int blocksPerRow = (tile.x1 - tile.x0 + 3) / 4, blockWidth = std::min(4, tile.x1 - tile.x0 - bx);
  const int packet = (by / 4) * blocksPerRow + bx / 4;
  return size_t(packet) * RayPacket16::Lanes + size_t((y - tile.y0 - by) * blockWidth + (x - tile.x0 - bx));
}

// Record j of what ray met (the defaults on a miss).
void WriteRecord(const Scene& scene, const Ray& ray, const RayHit& hit, GBufferRecords& r, size_t j) {
  if (hit.triangle == NoHit) {
    r.valid[j] = 0;
    r.position[j] = r.geometricNormal[j] = r.shadingNormal[j] = r.wo[j] = r.emitted[j] = r.albedo[j] = Vec3f{0};
    r.depth[j] = std::numeric_limits<float>::infinity();
    r.bsdf[j] = BsdfParams{};
    r.object[j] = r.material[j] = NoHit;
    return;
  }
  const SurfacePoint s = ResolveSurface(scene, ray, hit);
  r.valid[j] = 1;
  r.position[j] = s.position;
  r.geometricNormal[j] = s.ng;
  r.shadingNormal[j] = s.shading.z;
  r.wo[j] = s.wo;
  r.depth[j] = s.depth;
  r.bsdf[j] = s.bsdf;
  r.emitted[j] = s.emitted;
  r.albedo[j] = s.albedo;
  r.object[j] = s.object;
  r.material[j] = s.material;
}

}  // namespace

void TileCameraPackets(const CameraRays& camera, const Tile& tile, std::vector<RayPacket16>& packets, Vec2f subpixel) {
  packets.resize(size_t((tile.x1 - tile.x0 + 3) / 4) * size_t((tile.y1 - tile.y0 + 3) / 4));
  RayPacket16* out = packets.data();
  for (int by = tile.y0; by < tile.y1; by += 4)
    for (int bx = tile.x0; bx < tile.x1; bx += 4)
      camera.GenerateBlock(bx, by, std::min(4, tile.x1 - bx), std::min(4, tile.y1 - by), subpixel, *out++);
}

GBuffer RenderGBuffer(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                      RenderStats& stats, Vec2f subpixel, SimdIsa isa) {
  GBuffer g;
  RenderGBuffer(scene, accel, camera, width, height, g, stats, subpixel, isa);
  return g;
}

void RenderGBuffer(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                   GBuffer& g, RenderStats& stats, Vec2f subpixel, SimdIsa isa) {
  const auto start = std::chrono::steady_clock::now();
  // Resize keeps the memory of a frame of the same size: a frame loop allocates and clears
  // nothing, since the tiles below write every pixel (a miss gets the defaults).
  g.Resize(width, height);
  g.camera = camera;
  g.subpixel = subpixel;
  const size_t n = size_t(width) * height;

  const CameraRays cameraRays(camera, width, height);
  const GBufferSimdScene simdScene(scene);
  static_assert(TileSize <= int(GBufferRow::MaxPixels));
  struct TileRays {
    std::vector<RayPacket16> packets;
    std::vector<RayHit> hits;
    GBufferRecords records;
  };
  tbb::enumerable_thread_specific<TileRays> workers;
  ParallelForTiles(width, height, TileSize, [&](const Tile& tile) {
    const FlushToZeroScope ftz;
    TileRays& w = workers.local();
    TileCameraPackets(cameraRays, tile, w.packets, subpixel);
    w.hits.resize(w.packets.size() * RayPacket16::Lanes);
    accel.IntersectCamera(w.packets, w.hits);
    // Records are made row by row in raster order (the rays are in 4x4 blocks): the SIMD
    // kernel's whole vectors, then what it leaves to ResolveSurface; each row is then written
    // to the G-buffer's planes in one burst per plane.
    const int tileWidth = tile.x1 - tile.x0;
    for (int y = tile.y0; y < tile.y1; ++y) {
      GBufferRow row;
      size_t ray[GBufferRow::MaxPixels];
      for (int j = 0; j < tileWidth; ++j) {
        ray[j] = PacketLane(tile, tile.x0 + j, y);
        const RayHit& hit = w.hits[ray[j]];
        const RayPacket16& packet = w.packets[ray[j] / RayPacket16::Lanes];
        const size_t lane = ray[j] % RayPacket16::Lanes;
        row.t[j] = hit.t, row.u[j] = hit.u, row.v[j] = hit.v, row.triangle[j] = hit.triangle;
        row.dx[j] = packet.dx[lane], row.dy[j] = packet.dy[lane], row.dz[j] = packet.dz[lane];
      }
      uint32_t scalar = 0;
      const size_t done = ResolveRowSimd(isa, simdScene, row, size_t(tileWidth), w.records, scalar);
      for (size_t j = 0; j < size_t(tileWidth); ++j)
        if (j >= done || (scalar >> j & 1)) {
          Ray r;
          r.origin = w.packets[ray[j] / RayPacket16::Lanes].origin;
          r.direction = {row.dx[j], row.dy[j], row.dz[j]};
          WriteRecord(scene, r, w.hits[ray[j]], w.records, j);
        }
      CommitRecords(w.records, size_t(tileWidth), g, size_t(y) * width + tile.x0);
    }
    FinishRecords();
  });
  stats.cameraRays += n;
  stats.AddPass("gbuffer", MillisecondsSince(start));
}

void PrefetchShadingRecords(const GBuffer& g, const Tile& tile) {
  const size_t width = size_t(g.width);
  PrefetchTile(g.valid.data(), width, tile);
  PrefetchTile(g.position.data(), width, tile);
  PrefetchTile(g.geometricNormal.data(), width, tile);
  PrefetchTile(g.shadingNormal.data(), width, tile);
  PrefetchTile(g.wo.data(), width, tile);
  PrefetchTile(g.bsdf.data(), width, tile);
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
