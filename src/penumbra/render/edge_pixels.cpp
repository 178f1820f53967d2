// FindEdgePixels (edge_pixels.h): the scalar reference and its Highway kernel. Highway compiles
// this file once per target (foreach_target.h re-includes it); between HWY_BEFORE_NAMESPACE and
// HWY_AFTER_NAMESPACE only Highway ops are used.

#include "penumbra/render/edge_pixels.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "penumbra/render/edge_pixels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#ifndef PENUMBRA_RENDER_EDGE_PIXELS_CONSTANTS
#define PENUMBRA_RENDER_EDGE_PIXELS_CONSTANTS
namespace penumbra {
namespace {

constexpr float EdgeNormalCos = 0.95f;   // ~18 degrees
constexpr float PlaneTolerance = 0.02f;  // of the depth

// Neighbour bits, in the order the kernel and the reference test them.
enum : uint8_t { LeftBit = 1, RightBit = 2, UpBit = 4, DownBit = 8 };

// The G-buffer planes the test reads, as plain pointers.
struct EdgePlanes {
  const uint8_t* valid;
  const uint32_t* object;
  const uint32_t* material;
  const float* normal;  // shading normals, xyz interleaved
  const float* ng;      // geometric normals
  const float* position;
  const float* depth;
};

}  // namespace
}  // namespace penumbra
#endif

HWY_BEFORE_NAMESPACE();
namespace penumbra {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;
using DU = hn::RebindToUnsigned<D>;
using DI = hn::RebindToSigned<D>;
using D8 = hn::Rebind<uint8_t, D>;
using VU = hn::Vec<DU>;

// N consecutive pixels' records.
struct Records {
  V px, py, pz, nx, ny, nz;
  VU valid, object, material;
};

Records Load(const EdgePlanes& p, size_t i) {
  const D d;
  const DU du;
  const D8 d8;
  Records r;
  hn::LoadInterleaved3(d, p.position + 3 * i, r.px, r.py, r.pz);
  hn::LoadInterleaved3(d, p.normal + 3 * i, r.nx, r.ny, r.nz);
  r.valid = hn::PromoteTo(du, hn::LoadU(d8, p.valid + i));
  r.object = hn::LoadU(du, p.object + i);
  r.material = hn::LoadU(du, p.material + i);
  return r;
}

// Lanes where neighbour j makes pixel i an edge pixel: the scalar Differs, operation by operation.
M Differs(const Records& i, V gx, V gy, V gz, V tolerance, const Records& j) {
  const D d;
  const DU du;
  const V dx = hn::Sub(j.px, i.px), dy = hn::Sub(j.py, i.py), dz = hn::Sub(j.pz, i.pz);
  const V plane = hn::Abs(hn::Add(hn::Add(hn::Mul(gx, dx), hn::Mul(gy, dy)), hn::Mul(gz, dz)));
  const V cosine = hn::Add(hn::Add(hn::Mul(i.nx, j.nx), hn::Mul(i.ny, j.ny)), hn::Mul(i.nz, j.nz));
  const M geometric = hn::Or(hn::Or(hn::Lt(cosine, hn::Set(d, EdgeNormalCos)), hn::Gt(plane, tolerance)),
                             hn::RebindMask(d, hn::Or(hn::Ne(i.object, j.object), hn::Ne(i.material, j.material))));
  const M validI = hn::RebindMask(d, hn::Ne(i.valid, hn::Zero(du)));
  return hn::Or(hn::RebindMask(d, hn::Ne(i.valid, j.valid)), hn::And(validI, geometric));
}

// Neighbour bits of row y's pixels x0, x0 + N, ... while a whole vector and its right
// neighbours fit (x0 >= 1); returns the first pixel not done.
int EdgeBitsRow(const EdgePlanes& p, int width, int height, int y, int x0, uint8_t* bits) {
  const D d;
  const DI di;
  const D8 d8;
  const int n = int(hn::Lanes(d));
  const V tolerance = hn::Set(d, PlaneTolerance);
  int x = x0;
  for (; x + n + 1 <= width; x += n) {
    const size_t i = size_t(y) * size_t(width) + size_t(x);
    const Records centre = Load(p, i);
    V gx, gy, gz;
    hn::LoadInterleaved3(d, p.ng + 3 * i, gx, gy, gz);
    const V t = hn::Mul(tolerance, hn::LoadU(d, p.depth + i));
    auto bit = [&](M m, int value) { return hn::IfThenElseZero(hn::RebindMask(di, m), hn::Set(di, value)); };
    auto mask = bit(Differs(centre, gx, gy, gz, t, Load(p, i - 1)), LeftBit);
    mask = hn::Or(mask, bit(Differs(centre, gx, gy, gz, t, Load(p, i + 1)), RightBit));
    if (y > 0) mask = hn::Or(mask, bit(Differs(centre, gx, gy, gz, t, Load(p, i - size_t(width))), UpBit));
    if (y + 1 < height) mask = hn::Or(mask, bit(Differs(centre, gx, gy, gz, t, Load(p, i + size_t(width))), DownBit));
    hn::StoreU(hn::DemoteTo(d8, mask), d8, bits + x);
  }
  return x;
}

}  // namespace

[[maybe_unused]] int EdgeBitsRowSimd(const EdgePlanes& p, int width, int height, int y, int x0, uint8_t* bits) {
  return EdgeBitsRow(p, width, height, y, x0, bits);
}

}  // namespace HWY_NAMESPACE
}  // namespace penumbra
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace penumbra {
namespace {

// Whether neighbour j makes pixel i an edge pixel (the reference of the kernel's Differs).
bool Differs(const EdgePlanes& p, size_t i, size_t j) {
  if (p.valid[i] != p.valid[j]) return true;
  if (!p.valid[i]) return false;
  if (p.object[i] != p.object[j] || p.material[i] != p.material[j]) return true;
  const auto vec = [](const float* plane, size_t k) { return Vec3f{plane[3 * k], plane[3 * k + 1], plane[3 * k + 2]}; };
  if (Dot(vec(p.normal, i), vec(p.normal, j)) < EdgeNormalCos) return true;
  return std::abs(Dot(vec(p.ng, i), vec(p.position, j) - vec(p.position, i))) > PlaneTolerance * p.depth[i];
}

uint8_t EdgeBits(const EdgePlanes& p, int width, int height, int x, int y) {
  const size_t i = size_t(y) * size_t(width) + size_t(x);
  uint8_t bits = 0;
  if (x > 0 && Differs(p, i, i - 1)) bits |= LeftBit;
  if (x + 1 < width && Differs(p, i, i + 1)) bits |= RightBit;
  if (y > 0 && Differs(p, i, i - size_t(width))) bits |= UpBit;
  if (y + 1 < height && Differs(p, i, i + size_t(width))) bits |= DownBit;
  return bits;
}

// The SIMD part of a row (returns x0 on the scalar ISA: nothing done).
int EdgeBitsRowIsa(SimdIsa isa, const EdgePlanes& p, int width, int height, int y, int x0, uint8_t* bits) {
  switch (isa) {
#if HWY_TARGETS & HWY_AVX3
    case SimdIsa::Avx512: return N_AVX3::EdgeBitsRowSimd(p, width, height, y, x0, bits);
#endif
#if HWY_TARGETS & HWY_AVX2
    case SimdIsa::Avx2: return N_AVX2::EdgeBitsRowSimd(p, width, height, y, x0, bits);
#endif
#if HWY_TARGETS & HWY_SSE4
    case SimdIsa::Sse4: return N_SSE4::EdgeBitsRowSimd(p, width, height, y, x0, bits);
#endif
    default: return x0;
  }
}

}  // namespace

std::vector<uint32_t> FindEdgePixels(const GBuffer& g, const Image* image, float contrast, SimdIsa isa) {
  if (isa != SimdIsa::Scalar && !IsSimdIsaSupported(isa)) isa = SupportedSimdIsas().back();
  const int width = g.width, height = g.height;
  const EdgePlanes planes{g.valid.data(),
                          g.object.data(),
                          g.material.data(),
                          &g.shadingNormal.data()->x,
                          &g.geometricNormal.data()->x,
                          &g.position.data()->x,
                          g.depth.data()};
  auto contrasts = [&](int x, int y, int qx, int qy) {
    if (!image) return true;
    const float a = Luminance(image->Rgb(x, y)), b = Luminance(image->Rgb(qx, qy));
    return std::abs(a - b) > contrast * std::max(a, b);
  };
  // Rows in chunks, each chunk's edge pixels in raster order, the chunks joined in order.
  constexpr int ChunkRows = 8;
  std::vector<std::vector<uint32_t>> chunks(size_t((height + ChunkRows - 1) / ChunkRows));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks.size()), [&](const tbb::blocked_range<size_t>& range) {
    std::vector<uint8_t> bits(static_cast<size_t>(width));
    for (size_t c = range.begin(); c < range.end(); ++c)
      for (int y = int(c) * ChunkRows; y < std::min(height, int(c + 1) * ChunkRows); ++y) {
        // The first pixel (no left neighbour), the kernel's vectors, the rest.
        bits[0] = EdgeBits(planes, width, height, 0, y);
        for (int x = width > 1 ? EdgeBitsRowIsa(isa, planes, width, height, y, 1, bits.data()) : 1; x < width; ++x)
          bits[size_t(x)] = EdgeBits(planes, width, height, x, y);
        for (int x = 0; x < width; ++x) {
          const uint8_t b = bits[size_t(x)];
          if (!b) continue;
          if (((b & LeftBit) && contrasts(x, y, x - 1, y)) || ((b & RightBit) && contrasts(x, y, x + 1, y)) ||
              ((b & UpBit) && contrasts(x, y, x, y - 1)) || ((b & DownBit) && contrasts(x, y, x, y + 1)))
            chunks[c].push_back(uint32_t(size_t(y) * size_t(width) + size_t(x)));
        }
      }
  });
  std::vector<uint32_t> pixels;
  for (const std::vector<uint32_t>& chunk : chunks) pixels.insert(pixels.end(), chunk.begin(), chunk.end());
  return pixels;
}

}  // namespace penumbra
#endif  // HWY_ONCE
