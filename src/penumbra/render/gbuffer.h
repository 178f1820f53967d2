#pragma once
// The G-buffer pass: one primary ray per pixel, through the pixel centre or a given
// sub-pixel position (the temporal renderer's jitter), and what it sees, stored per pixel (structure of arrays). Later
// passes (analytic shading, shadow rays, the denoiser) all read from it, so that every method shades the same points.

#include <cstdint>
#include <vector>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/denoise/denoise_guides.h"
#include "penumbra/image/image.h"
#include "penumbra/math/ray.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/surface.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/pixel_memory.h"
#include "penumbra/util/render_stats.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {

struct GBuffer {
  int width = 0, height = 0;
  Camera camera;               // what the rays were cast from
  Vec2f subpixel{0.5f, 0.5f};  // and where in every pixel
  PixelVector<uint8_t> valid;  // 1 where the ray hit a surface
  PixelVector<Vec3f> position, geometricNormal, shadingNormal, wo;
  PixelVector<float> depth;  // distance along the ray, +inf on a miss
  PixelVector<BsdfParams> bsdf;
  PixelVector<Vec3f> emitted, albedo;
  PixelVector<uint32_t> object, material;

  size_t Index(int x, int y) const { return size_t(y) * width + x; }
  // Sets the size and sizes every plane to it (keeping the memory of a frame of the same size).
  void Resize(int w, int h);
  // The surface point of pixel i, with its shading frame rebuilt.
  SurfacePoint Surface(size_t i) const;
  // The denoiser's view of its planes (denoise/denoise_guides.h); a plane whose size is not
  // width × height is given as null, which the denoiser refuses.
  DenoiseGuides Guides() const;
};

// subpixel: where in every pixel the ray goes, in [0, 1)^2 ((0.5, 0.5): the centre). The
// records' geometry runs in the SIMD kernel of gbuffer_simd.h on 'isa' (the same records on
// every ISA; the scalar ISA: ResolveSurface alone).
GBuffer RenderGBuffer(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                      RenderStats& stats, Vec2f subpixel = {0.5f, 0.5f}, SimdIsa isa = DefaultSimdIsa());
// The same into an existing G-buffer, reusing its memory when the size is unchanged (a
// frame loop allocates nothing).
void RenderGBuffer(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                   GBuffer& g, RenderStats& stats, Vec2f subpixel = {0.5f, 0.5f}, SimdIsa isa = DefaultSimdIsa());

// The camera rays of one tile through the same sub-pixel position of every pixel, a packet per
// 4x4 block (coherent 16-ray packets when the tile is whole), the blocks in raster order.
void TileCameraPackets(const CameraRays& camera, const Tile& tile, std::vector<RayPacket16>& packets,
                       Vec2f subpixel = {0.5f, 0.5f});

// Prefetches the planes of a tile's records that the lighting pass reads (util/prefetch.h).
void PrefetchShadingRecords(const GBuffer& g, const Tile& tile);

// AOV images from the G-buffer: base colour, shading normal (world, in [-1, 1]), and depth.
Image AlbedoImage(const GBuffer& g);
Image NormalImage(const GBuffer& g);
Image DepthImage(const GBuffer& g);

}  // namespace penumbra
