#include "penumbra/denoise/bilateral.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "penumbra/denoise/denoise_options.h"
#include "penumbra/denoise/fast_math.h"
#include "penumbra/image/image.h"
#include "penumbra/util/flush_to_zero.h"
#include "penumbra/util/prefetch.h"

namespace penumbra {

namespace {

using denoise_detail::FastExp;
using denoise_detail::FastLog2;
using denoise_detail::KeepBits;
using denoise_detail::KeepIf;
using denoise_detail::LaneMask;
using denoise_detail::SelectBits;

// The guide planes of a tile's region: the surface point, its geometric normal, log2 of
// the depth and of the analytic U's luminance, and 1 on surfaces / 0 on the background.
enum Guide { PositionX, PositionY, PositionZ, NormalX, NormalY, NormalZ, Log2Depth, Log2Analytic, Mask, GuideCount };
// Per centre pixel: the largest tap offset, and q = e^(−1/σ²), q²: the spatial weight
// e^(−t²/σ²) = q^(t²) follows by two products per tap (q^(t²) = q^((t−1)²)·q^(2t−1)).
enum Footprint { TapLimit, SpatialQ, SpatialQ2, FootprintCount };

constexpr int Chunk = 32;  // centre pixels per vector loop
constexpr int MaxRegion = TileFilter::MaxTile + 2 * MaxDenoiseRadius;
// Luminances of U below this are taken as this (U = 0 facing away from the light).
constexpr float AnalyticFloor = 1e-30f;

// One row of every guide plane, at some column.
struct GuideRow {
  const float* plane[GuideCount];
};

// Where a tile's working planes are, and how big.
struct TileLayout {
  int width, height;       // image
  int x0, y0, x1, y1;      // the tile
  int gx0, gy0, gx1, gy1;  // the region: the tile and its border of R, inside the image
  int regionWidth() const { return gx1 - gx0; }
  int regionHeight() const { return gy1 - gy0; }
  int tileWidth() const { return x1 - x0; }
  int tileHeight() const { return y1 - y0; }
  size_t regionPlane() const { return size_t(regionWidth()) * regionHeight(); }
  size_t columnPlane() const { return size_t(tileWidth()) * regionHeight(); }  // region rows, tile columns
};

struct Scratch {
  float* guides;      // GuideCount planes of the region
  float* signal;      // C planes of the region: S_N (and U_N)
  float* footprint;   // FootprintCount planes: region rows, tile columns
  float* horizontal;  // C planes: region rows, tile columns
  float* result;      // C planes: the tile
  float* ring;        // R·(R + 1)·Chunk pair weights of the vertical pass
};

// exp(−Σ stop·distance(p, q))·mask_p·mask_q for the n pairs (p + i, q + i). Symmetric in p, q.
[[gnu::always_inline]] inline void PairWeights(int n, const GuideRow& p, const GuideRow& q, const EdgeStops& stops,
                                               float* __restrict weight) {
  const float* __restrict ppx = p.plane[PositionX];
  const float* __restrict ppy = p.plane[PositionY];
  const float* __restrict ppz = p.plane[PositionZ];
  const float* __restrict pnx = p.plane[NormalX];
  const float* __restrict pny = p.plane[NormalY];
  const float* __restrict pnz = p.plane[NormalZ];
  const float* __restrict pld = p.plane[Log2Depth];
  const float* __restrict pla = p.plane[Log2Analytic];
  const float* __restrict pm = p.plane[Mask];
  const float* __restrict qpx = q.plane[PositionX];
  const float* __restrict qpy = q.plane[PositionY];
  const float* __restrict qpz = q.plane[PositionZ];
  const float* __restrict qnx = q.plane[NormalX];
  const float* __restrict qny = q.plane[NormalY];
  const float* __restrict qnz = q.plane[NormalZ];
  const float* __restrict qld = q.plane[Log2Depth];
  const float* __restrict qla = q.plane[Log2Analytic];
  const float* __restrict qm = q.plane[Mask];
  const float kd = stops.depth, kn = stops.normal, kp = stops.plane, ka = stops.analytic;
#pragma GCC ivdep
  for (int i = 0; i < n; ++i) {
    // The four distances: depth, normal, plane (sin² of the angle between the offset and
    // either surface's tangent plane), analytic.
    const float dx = qpx[i] - ppx[i], dy = qpy[i] - ppy[i], dz = qpz[i] - ppz[i];
    const float alongP = dx * pnx[i] + dy * pny[i] + dz * pnz[i];
    const float alongQ = dx * qnx[i] + dy * qny[i] + dz * qnz[i];
    const float d2 = dx * dx + dy * dy + dz * dz;
    const float a2 = alongP * alongP, b2 = alongQ * alongQ;
    const float offPlane = (a2 > b2 ? a2 : b2) / (d2 > 1e-30f ? d2 : 1e-30f);
    const float normalGap = 1.0f - (pnx[i] * qnx[i] + pny[i] * qny[i] + pnz[i] * qnz[i]);
    const float exponent =
        kd * std::fabs(qld[i] - pld[i]) + ka * std::fabs(qla[i] - pla[i]) + kn * normalGap + kp * offPlane;
    weight[i] = pm[i] * qm[i] * FastExp(-exponent);
  }
}

// Advances the spatial weights of n centres to offset t: spatial[i] = e^(−t²/σ²) within the
// centre's tap limit, else 0.
[[gnu::always_inline]] inline void SpatialStep(int n, float t, const float* __restrict limit,
                                               const float* __restrict q2, float* __restrict power,
                                               float* __restrict step, float* __restrict spatial) {
#pragma GCC ivdep
  for (int i = 0; i < n; ++i) {
    power[i] *= step[i];  // q^(t²)
    step[i] *= q2[i];     // q^(2t + 1)
    spatial[i] = KeepIf(t <= limit[i], power[i]);
  }
}

// acc += w·in and wsum += w with w = spatial·pair, for n centres.
template <int C>
[[gnu::always_inline]] inline void AddTaps(int n, const float* __restrict spatial, const float* __restrict pair,
                                           const float* const* in, float* __restrict wsum, float* const* acc) {
  const float* __restrict in0 = in[0];
  const float* __restrict in1 = in[1];
  const float* __restrict in2 = in[2];
  const float* __restrict in3 = in[C > 3 ? 3 : 0];
  const float* __restrict in4 = in[C > 3 ? 4 : 0];
  const float* __restrict in5 = in[C > 3 ? 5 : 0];
  float* __restrict acc0 = acc[0];
  float* __restrict acc1 = acc[1];
  float* __restrict acc2 = acc[2];
  float* __restrict acc3 = acc[C > 3 ? 3 : 0];
  float* __restrict acc4 = acc[C > 3 ? 4 : 0];
  float* __restrict acc5 = acc[C > 3 ? 5 : 0];
#pragma GCC ivdep
  for (int i = 0; i < n; ++i) {
    const float w = spatial[i] * pair[i];
    wsum[i] += w;
    acc0[i] += w * in0[i];
    acc1[i] += w * in1[i];
    acc2[i] += w * in2[i];
    if constexpr (C > 3) {
      acc3[i] += w * in3[i];
      acc4[i] += w * in4[i];
      acc5[i] += w * in5[i];
    }
  }
}

GuideRow GuidesAt(const Scratch& s, const TileLayout& l, int y, int x) {
  GuideRow row;
  const size_t offset = size_t(y - l.gy0) * l.regionWidth() + (x - l.gx0);
  for (int g = 0; g < GuideCount; ++g) row.plane[g] = s.guides + g * l.regionPlane() + offset;
  return row;
}

// Gather the region's guides and inputs (planar), and the footprint of its centres. Row
// by row, in loops simple enough to vectorise; a pixel whose surface data is not finite
// counts as background.
[[gnu::always_inline]] inline void Gather(const FilterSources& src, const TileLayout& l, int planes, const Scratch& s) {
  const DenoiseGuides& g = src.guides;
  const size_t regionPlane = l.regionPlane();
  const int n = l.regionWidth();
  uint32_t ok[MaxRegion];  // lane masks: all ones on surfaces
  for (int y = l.gy0; y < l.gy1; ++y) {
    const size_t first = size_t(y) * l.width + l.gx0, local = size_t(y - l.gy0) * n;
    const uint8_t* __restrict valid = src.valid + first;
    const float* __restrict position = &g.position[first].x;
    const float* __restrict normal = &g.geometricNormal[first].x;
    const float* __restrict depth = g.depth + first;
    const float* __restrict analytic = src.unshadowed->Data() + 3 * first;
    float* __restrict plane[GuideCount];
    for (int k = 0; k < GuideCount; ++k) plane[k] = s.guides + k * regionPlane + local;
    // Decide which pixels are surfaces (v − v is 0 exactly for finite v, NaN otherwise).
    // Branch-free selects throughout, so that the loops vectorise.
    for (int x = 0; x < n; ++x) {
      const float check = (position[3 * x] - position[3 * x]) + (position[3 * x + 1] - position[3 * x + 1]) +
                          (position[3 * x + 2] - position[3 * x + 2]) + (normal[3 * x] - normal[3 * x]) +
                          (normal[3 * x + 1] - normal[3 * x + 1]) + (normal[3 * x + 2] - normal[3 * x + 2]) +
                          (depth[x] - depth[x]);
      ok[x] = LaneMask((uint32_t(valid[x]) != 0) & (check == 0) & (depth[x] > 0));
    }
    for (int k = 0; k < 3; ++k) {
      float* __restrict p = plane[PositionX + k];
      float* __restrict q = plane[NormalX + k];
      for (int x = 0; x < n; ++x) {
        p[x] = KeepBits(ok[x], position[3 * x + k]);
        q[x] = KeepBits(ok[x], normal[3 * x + k]);
      }
    }
    {
      float* __restrict mask = plane[Mask];
      float* __restrict logDepth = plane[Log2Depth];
      float* __restrict logAnalytic = plane[Log2Analytic];
      for (int x = 0; x < n; ++x) {
        mask[x] = KeepBits(ok[x], 1.0f);
        logDepth[x] = KeepBits(ok[x], FastLog2(SelectBits(ok[x], depth[x], 1.0f)));
        const float u = 0.2126f * analytic[3 * x] + 0.7152f * analytic[3 * x + 1] + 0.0722f * analytic[3 * x + 2];
        // The floor for dark, negative and NaN luminances alike.
        const uint32_t usable = LaneMask((u > AnalyticFloor) & (u < 3e38f));
        logAnalytic[x] = KeepBits(ok[x], FastLog2(SelectBits(usable, u, AnalyticFloor)));
      }
    }
    for (int c = 0; c < planes; ++c) {
      const float* __restrict in = (c < 3 ? src.shadowed->Data() : src.estimate->Data()) + 3 * first + c % 3;
      float* __restrict out = s.signal + c * regionPlane + local;
      // (Inputs are kept by the background mask only, not by ok: a surface whose G-buffer
      // data is not finite still passes its own finite input through.)
      for (int x = 0; x < n; ++x)
        out[x] = KeepBits(LaneMask(valid[x] != 0) & LaneMask(in[3 * x] - in[3 * x] == 0), in[3 * x]);
    }
  }
  const float R = float(src.radius);
  const size_t columnPlane = l.columnPlane();
  for (int y = l.gy0; y < l.gy1; ++y) {
    const size_t first = size_t(y) * l.width + l.x0, local = size_t(y - l.gy0) * l.tileWidth();
    const float* __restrict sigma = src.sigma + first;
    float* __restrict limit = s.footprint + TapLimit * columnPlane + local;
    float* __restrict q = s.footprint + SpatialQ * columnPlane + local;
    float* __restrict q2 = s.footprint + SpatialQ2 * columnPlane + local;
    const int w = l.tileWidth();
    for (int x = 0; x < w; ++x) {
      const uint32_t filters = LaneMask(sigma[x] > 0.5f);
      const float safe = SelectBits(filters, sigma[x], 1.0f);
      const float inv = 1.0f / (safe * safe);
      const float e = FastExp(-inv);
      // ceil(2.5σ) without a libm call (2.5σ <= 80 is far from int's limits).
      const float span = 2.5f * safe, truncated = float(int(span));
      const float up = truncated + KeepBits(LaneMask(truncated < span), 1.0f);
      limit[x] = KeepBits(filters, up < R ? up : R);
      q[x] = KeepBits(filters, e);
      q2[x] = KeepBits(filters, e * e);
    }
  }
}

float MaxOf(const float* v, int n) {
  float m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, v[i]);
  return m;
}

// The horizontal pass over the region's rows, for the tile's columns.
template <int C>
[[gnu::always_inline]] inline void Horizontal(const FilterSources& src, const TileLayout& l, const Scratch& s) {
  const size_t regionPlane = l.regionPlane(), columnPlane = l.columnPlane();
  float wsum[Chunk], power[Chunk], step[Chunk], spatial[Chunk], pair[Chunk + MaxDenoiseRadius];
  float accBuffer[C][Chunk];
  for (int y = l.gy0; y < l.gy1; ++y) {
    const size_t regionRow = size_t(y - l.gy0) * l.regionWidth(), columnRow = size_t(y - l.gy0) * l.tileWidth();
    for (int cx0 = l.x0; cx0 < l.x1; cx0 += Chunk) {
      const int cx1 = std::min(l.x1, cx0 + Chunk), n = cx1 - cx0;
      const size_t centre = columnRow + (cx0 - l.x0);
      const float* limit = s.footprint + TapLimit * columnPlane + centre;
      const float* in[C];
      float* acc[C];
      for (int c = 0; c < C; ++c) in[c] = s.signal + c * regionPlane + regionRow + (cx0 - l.gx0);
      const int taps = int(MaxOf(limit, n));
      if (taps == 0) {  // the whole chunk passes through
        for (int c = 0; c < C; ++c) std::copy_n(in[c], n, s.horizontal + c * columnPlane + centre);
        continue;
      }
      // The centre tap has weight 1.
      for (int c = 0; c < C; ++c) {
        acc[c] = accBuffer[c];
        std::copy_n(in[c], n, acc[c]);
      }
      std::fill_n(wsum, n, 1.0f);
      std::fill_n(power, n, 1.0f);
      std::copy_n(s.footprint + SpatialQ * columnPlane + centre, n, step);
      const float* q2 = s.footprint + SpatialQ2 * columnPlane + centre;
      // Taps in increasing t, +t then −t: each pixel sums in the same order whatever the tile.
      for (int t = 1; t <= taps; ++t) {
        SpatialStep(n, float(t), limit, q2, power, step, spatial);
        // Weigh the pairs (x, x + t) with x or x + t a centre, once for both.
        const int e0 = std::max(cx0 - t, l.gx0), e1 = std::min(cx1, l.gx1 - t);
        if (e0 >= e1) continue;
        PairWeights(e1 - e0, GuidesAt(s, l, y, e0), GuidesAt(s, l, y, e0 + t), src.stops, pair);
        const int plusEnd = std::min(cx1, l.gx1 - t);  // centres whose tap x + t is inside
        if (plusEnd > cx0) {
          const float* tap[C];
          for (int c = 0; c < C; ++c) tap[c] = in[c] + t;
          AddTaps<C>(plusEnd - cx0, spatial, pair + (cx0 - e0), tap, wsum, acc);
        }
        const int minusBegin = std::max(cx0, l.gx0 + t);  // centres whose tap x − t is inside
        if (minusBegin < cx1) {
          const int skip = minusBegin - cx0;
          const float* tap[C];
          float* accAt[C];
          for (int c = 0; c < C; ++c) tap[c] = in[c] + skip - t, accAt[c] = acc[c] + skip;
          AddTaps<C>(cx1 - minusBegin, spatial + skip, pair + (minusBegin - t - e0), tap, wsum + skip, accAt);
        }
      }
      for (int i = 0; i < n; ++i) wsum[i] = 1.0f / wsum[i];
      for (int c = 0; c < C; ++c) {
        float* out = s.horizontal + c * columnPlane + centre;
        for (int i = 0; i < n; ++i) out[i] = acc[c][i] * wsum[i];
      }
    }
  }
}

// The vertical pass over the tile, from the horizontal pass's region rows. The pair
// weights of rows (y, y + t), computed for centre y's tap at +t, are kept in a ring for
// centre y + t's tap at −t (or computed then, if row y had fewer taps).
template <int C>
[[gnu::always_inline]] inline void Vertical(const FilterSources& src, const TileLayout& l, const Scratch& s) {
  const int R = src.radius;
  const size_t columnPlane = l.columnPlane(), resultPlane = size_t(l.tileWidth()) * l.tileHeight();
  float wsum[Chunk], power[Chunk], step[Chunk], spatial[Chunk], pair[Chunk];
  float accBuffer[C][Chunk];
  int ringRow[MaxDenoiseRadius][MaxDenoiseRadius + 1];  // which row's pairs each slot holds
  const auto ring = [&](int t, int y) { return s.ring + (size_t(t - 1) * (R + 1) + size_t(y % (R + 1))) * Chunk; };
  for (int cx0 = l.x0; cx0 < l.x1; cx0 += Chunk) {
    const int cx1 = std::min(l.x1, cx0 + Chunk), n = cx1 - cx0, column = cx0 - l.x0;
    const auto at = [&](int plane, int y) {
      return size_t(plane) * columnPlane + size_t(y - l.gy0) * l.tileWidth() + column;
    };
    for (int t = 0; t < R; ++t) std::fill_n(ringRow[t], R + 1, -1);
    for (int y = l.y0; y < l.y1; ++y) {
      const float* limit = s.footprint + at(TapLimit, y);
      const size_t out = size_t(y - l.y0) * l.tileWidth() + column;
      const float* in[C];
      float* acc[C];
      for (int c = 0; c < C; ++c) in[c] = s.horizontal + at(c, y);
      const int taps = int(MaxOf(limit, n));
      if (taps == 0) {  // the whole chunk passes through
        for (int c = 0; c < C; ++c) std::copy_n(in[c], n, s.result + c * resultPlane + out);
        continue;
      }
      for (int c = 0; c < C; ++c) {
        acc[c] = accBuffer[c];
        std::copy_n(in[c], n, acc[c]);
      }
      std::fill_n(wsum, n, 1.0f);
      std::fill_n(power, n, 1.0f);
      std::copy_n(s.footprint + at(SpatialQ, y), n, step);
      const float* q2 = s.footprint + at(SpatialQ2, y);
      // Taps in increasing t, +t then −t: each pixel sums in the same order whatever the tile.
      for (int t = 1; t <= taps; ++t) {
        SpatialStep(n, float(t), limit, q2, power, step, spatial);
        const float* tap[C];
        if (y + t < l.gy1) {
          float* weights = ring(t, y);
          PairWeights(n, GuidesAt(s, l, y, cx0), GuidesAt(s, l, y + t, cx0), src.stops, weights);
          ringRow[t - 1][y % (R + 1)] = y;
          for (int c = 0; c < C; ++c) tap[c] = s.horizontal + at(c, y + t);
          AddTaps<C>(n, spatial, weights, tap, wsum, acc);
        }
        if (y - t >= l.gy0) {
          const float* weights = pair;
          if (ringRow[t - 1][(y - t) % (R + 1)] == y - t) weights = ring(t, y - t);
          else PairWeights(n, GuidesAt(s, l, y - t, cx0), GuidesAt(s, l, y, cx0), src.stops, pair);
          for (int c = 0; c < C; ++c) tap[c] = s.horizontal + at(c, y - t);
          AddTaps<C>(n, spatial, weights, tap, wsum, acc);
        }
      }
      for (int i = 0; i < n; ++i) wsum[i] = 1.0f / wsum[i];
      for (int c = 0; c < C; ++c) {
        float* o = s.result + c * resultPlane + out;
        for (int i = 0; i < n; ++i) o[i] = acc[c][i] * wsum[i];
      }
    }
  }
}

template <int C>
[[gnu::always_inline]] inline void FilterBody(const FilterSources& src, const TileLayout& l, const Scratch& s,
                                              FilterStageTimes* times) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  Gather(src, l, C, s);
  const auto t1 = Clock::now();
  Horizontal<C>(src, l, s);
  const auto t2 = Clock::now();
  Vertical<C>(src, l, s);
  const auto t3 = Clock::now();
  if (times) {
    times->gather += std::chrono::duration<double, std::milli>(t1 - t0).count();
    times->horizontal += std::chrono::duration<double, std::milli>(t2 - t1).count();
    times->vertical += std::chrono::duration<double, std::milli>(t3 - t2).count();
  }
}

// One entry per plane count, compiled for AVX-512 and AVX2 too where the compiler can dispatch
// at run time: the same IEEE operations on 16 or 8 lanes instead of 4 (no fused multiply-adds:
// this file is compiled with -ffp-contract=off), so every clone gives the same bits.
#if defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define PENUMBRA_DENOISE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
#endif
#ifndef PENUMBRA_DENOISE_CLONES
#define PENUMBRA_DENOISE_CLONES
#endif

PENUMBRA_DENOISE_CLONES void FilterTile3(const FilterSources& src, const TileLayout& l, const Scratch& s,
                                         FilterStageTimes* times) {
  FilterBody<3>(src, l, s, times);
}
PENUMBRA_DENOISE_CLONES void FilterTile6(const FilterSources& src, const TileLayout& l, const Scratch& s,
                                         FilterStageTimes* times) {
  FilterBody<6>(src, l, s, times);
}

}  // namespace

void TileFilter::Filter(const FilterSources& src, const Tile& tile, FilterStageTimes* times) {
  if (!src.guides.position || !src.guides.geometricNormal || !src.guides.depth || !src.unshadowed || !src.shadowed ||
      !src.valid || !src.sigma)
    throw std::invalid_argument("TileFilter: missing input");
  if (src.radius < 1 || src.radius > MaxDenoiseRadius) throw std::invalid_argument("TileFilter: radius out of range");
  const int width = src.guides.width, height = src.guides.height, R = src.radius;
  if (tile.x1 - tile.x0 > MaxTile || tile.y1 - tile.y0 > MaxTile || tile.x0 < 0 || tile.y0 < 0 || tile.x1 > width ||
      tile.y1 > height || tile.x0 >= tile.x1 || tile.y0 >= tile.y1)
    throw std::invalid_argument("TileFilter: tile outside the image or larger than MaxTile");
  const TileLayout l{width,
                     height,
                     tile.x0,
                     tile.y0,
                     tile.x1,
                     tile.y1,
                     std::max(0, tile.x0 - R),
                     std::max(0, tile.y0 - R),
                     std::min(width, tile.x1 + R),
                     std::min(height, tile.y1 + R)};
  const int planes = src.estimate ? 6 : 3;
  // The region's rows of every input, asked for at once (util/prefetch.h).
  const Tile area{tile.index, l.gx0, l.gy0, l.gx1, l.gy1};
  const DenoiseGuides& g = src.guides;
  PrefetchTile(src.valid, size_t(width), area);
  PrefetchTile(g.position, size_t(width), area);
  PrefetchTile(g.geometricNormal, size_t(width), area);
  PrefetchTile(g.depth, size_t(width), area);
  PrefetchTile(src.sigma, size_t(width), area);
  for (const Image* image : {src.unshadowed, src.shadowed, src.estimate})
    if (image) PrefetchTile(reinterpret_cast<const Vec3f*>(image->Data()), size_t(width), area);
  // Sized for the largest tile once; the layout within is compact for this one.
  constexpr size_t region = size_t(MaxRegion) * MaxRegion, columns = size_t(MaxRegion) * MaxTile;
  guides_.resize(GuideCount * region);
  signal_.resize(6 * region);
  footprint_.resize(FootprintCount * columns);
  horizontal_.resize(6 * columns + size_t(MaxDenoiseRadius) * (MaxDenoiseRadius + 1) * Chunk);
  result_.resize(6 * size_t(MaxTile) * MaxTile);
  resultPlane_ = size_t(l.tileWidth()) * l.tileHeight();
  const Scratch s{guides_.data(),     signal_.data(), footprint_.data(),
                  horizontal_.data(), result_.data(), horizontal_.data() + 6 * columns};
  const FlushToZeroScope ftz;
  if (planes == 6) FilterTile6(src, l, s, times);
  else FilterTile3(src, l, s, times);
}

}  // namespace penumbra
