#pragma once
// The G-buffer pass's surface records in SIMD (Google Highway): the geometric part of
// ResolveSurface (surface.h) — barycentric position and shading normal, the geometric normal,
// facing the viewer — for N consecutive pixels of a row, in the scalar code's order of float
// operations, so every record is bit-identical to it (tests/render/gbuffer_simd_test.cpp).
// Lanes the kernel does not resolve (textured or normal-mapped materials, emitters) are left
// to the scalar ResolveSurface.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "penumbra/bsdf/bsdf.h"
#include "penumbra/math/ray.h"
#include "penumbra/scene/scene.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {

struct GBuffer;

// What the kernel reads of the scene, per frame: the mesh's arrays and, per material, whether
// its record is the same at every point (no texture, no normal map) and then its BSDF.
struct GBufferSimdScene {
  const TriangleMesh* mesh = nullptr;
  std::vector<int32_t> plainMaterial;    // 1: untextured, 0: the scalar path
  std::vector<BsdfParams> materialBsdf;  // of the untextured material, as ResolveSurface makes it
  std::vector<Vec3f> materialBaseColor;  // its albedo
  bool usable = false;                   // the mesh's indices fit the kernel's 32-bit gathers

  explicit GBufferSimdScene(const Scene& scene);
};

// Up to 16 consecutive pixels of one row: the camera rays' hits and directions.
struct GBufferRow {
  static constexpr size_t MaxPixels = 16;
  float t[MaxPixels], u[MaxPixels], v[MaxPixels];
  uint32_t triangle[MaxPixels];
  float dx[MaxPixels], dy[MaxPixels], dz[MaxPixels];
};

// The records of those pixels, plane by plane as the G-buffer holds them, before they are
// written to it in one burst per plane (CommitRecords).
struct GBufferRecords {
  static constexpr size_t MaxPixels = GBufferRow::MaxPixels;
  alignas(64) Vec3f position[MaxPixels], geometricNormal[MaxPixels], shadingNormal[MaxPixels], wo[MaxPixels];
  alignas(64) BsdfParams bsdf[MaxPixels];
  alignas(64) Vec3f emitted[MaxPixels], albedo[MaxPixels];
  alignas(64) float depth[MaxPixels];
  alignas(64) uint32_t object[MaxPixels], material[MaxPixels];
  alignas(64) uint8_t valid[MaxPixels];
};

// Resolves the records of row's first 'count' pixels (count <= GBufferRow::MaxPixels), as many
// as whole vectors of the ISA cover; returns how many that was (0 on the scalar ISA), and in
// 'scalar' a bit per pixel (bit k: pixel k) that hit a surface the kernel does not resolve (the
// caller's ResolveSurface overwrites its record).
size_t ResolveRowSimd(SimdIsa isa, const GBufferSimdScene& scene, const GBufferRow& row, size_t count,
                      GBufferRecords& records, uint32_t& scalar);

// Writes records 0 .. count - 1 to g's pixels first .. first + count - 1, with streaming stores
// where a plane's row is 16-byte aligned (its cache lines are not read first: the G-buffer is
// written whole and read by later passes); FinishRecords makes them visible to other threads.
void CommitRecords(const GBufferRecords& records, size_t count, GBuffer& g, size_t first);
void FinishRecords();

}  // namespace penumbra
