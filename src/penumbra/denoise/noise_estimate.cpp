#include "penumbra/denoise/noise_estimate.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "penumbra/denoise/denoise_options.h"
#include "penumbra/denoise/fast_math.h"
#include "penumbra/math/rng.h"
#include "penumbra/util/flush_to_zero.h"

namespace penumbra {

namespace {

using denoise_detail::KeepBits;
using denoise_detail::KeepIf;
using denoise_detail::LaneMask;

constexpr int Block = NoiseEstimator::Block;

// floor(v) for |v| < 2^31, exactly, in a form that vectorises without SSE4.1.
inline int FloorToInt(float v) {
  const int t = int(v);
  return t - (v < float(t) ? 1 : 0);
}

// One line's samples: the table's entries for it.
struct Line {
  bool yMajor;
  const int* floor;   // [k + R]
  const float* frac;  // [k + R]
};

Line LineAt(const NoiseEstimator::LineTable& table, int step, int l) {
  const size_t entry = size_t(step) * table.lineCount + l, samples = 2 * table.halfLength + 1;
  return {table.yMajor[entry] != 0, &table.floor[entry * samples], &table.frac[entry * samples]};
}

uint64_t SeedKey(uint64_t seed) { return MixBits(seed * 0x9e3779b97f4a7c15ull + 0x6e6f697365ull); }  // "noise"

// The start-angle step of the run of Block pixels holding pixel (x, y).
inline int AngleStep(uint64_t seedKey, int width, int x, int y) {
  const uint64_t run = uint64_t(y) * uint64_t((width + Block - 1) / Block) + uint64_t(x / Block);
  return int(MixBits(seedKey + run) >> 56);  // AngleSteps = 256
}

// A line's value from the sum of |Δ²| over 'seconds' second differences.
inline float LineValue(float sum, float seconds, float full, float halfLength) {
  return std::min(1.0f, std::sqrt(sum / seconds * full / halfLength) / 1.5f);
}

// The reference: one line through (x, y), sample by sample, keeping the samples (and their
// interpolation partners) inside the image, contiguous around the pixel.
float LineNoise(const PaddedPlane& ratio, int x, int y, const Line& line, int halfLength) {
  const int width = ratio.Width(), height = ratio.Height(), R = halfLength;
  // Name the line's axes: it steps by 1 along the major axis, by floor + frac along the minor.
  const int a = line.yMajor ? y : x, extentA = line.yMajor ? height : width;
  const int b = line.yMajor ? x : y, extentB = line.yMajor ? width : height;
  const ptrdiff_t strideA = line.yMajor ? ratio.Stride() : 1, strideB = line.yMajor ? 1 : ratio.Stride();
  const auto inside = [&](int k) {
    const int fl = line.floor[k + R];
    return a + k >= 0 && a + k < extentA && b + fl >= 0 && b + fl + (line.frac[k + R] > 0 ? 1 : 0) <= extentB - 1;
  };
  int k0 = 0, k1 = 0;
  while (k1 < R && inside(k1 + 1)) ++k1;
  while (k0 > -R && inside(k0 - 1)) --k0;
  if (k1 - k0 + 1 < 3) return 0;

  const float* centre = ratio.Row(y) + x;
  float sum = 0, prev2 = 0, prev1 = 0;
  for (int k = k0; k <= k1; ++k) {
    const float* p = centre + k * strideA + line.floor[k + R] * strideB;
    const float f = line.frac[k + R];
    const float lo = p[0], hi = p[strideB];
    const float v = lo + f * (hi - lo);
    if (k >= k0 + 2) sum += std::fabs(prev2 - 2.0f * prev1 + v);
    prev2 = prev1;
    prev1 = v;
  }
  return LineValue(sum, float(k1 - k0 - 1), float(2 * R - 1), float(R));
}

// Eight floats in one vector: GCC and Clang lower it to one AVX2 register or two SSE ones.
// (No function takes or returns one, so that no ABI depends on the target.)
typedef float Float8 __attribute__((vector_size(32)));
typedef int32_t Int8 __attribute__((vector_size(32)));
static_assert(Block == 8);

// Σ|Δ²| along one line for the Block pixels of a run starting at (x0, y), all interior
// (every sample inside the image): the same operations as LineNoise, eight pixels at once.
[[gnu::always_inline]] inline void InteriorSums(const PaddedPlane& ratio, int x0, int y, const Line& line,
                                                int halfLength, float* __restrict sum) {
  const ptrdiff_t stride = ratio.Stride();
  const ptrdiff_t strideA = line.yMajor ? stride : 1, strideB = line.yMajor ? 1 : stride;
  const float* centre = ratio.Row(y) + x0;
  Float8 prev2 = {}, prev1 = {}, total = {};
  for (int s = 0; s <= 2 * halfLength; ++s) {
    const float* lo = centre + (s - halfLength) * strideA + line.floor[s] * strideB;
    Float8 a, b;
    std::memcpy(&a, lo, sizeof a);
    std::memcpy(&b, lo + strideB, sizeof b);
    const Float8 v = a + line.frac[s] * (b - a);
    if (s >= 2) {
      const Float8 d = prev2 - 2.0f * prev1 + v;
      total += (Float8)((Int8)d & 0x7fffffff);  // |d|
    }
    prev2 = prev1;
    prev1 = v;
  }
  std::memcpy(sum, &total, sizeof total);
}

// Near the border (or a run cut short by the image's width): the line values of the n
// pixels from (x0, y), keeping per pixel only the second differences whose three samples
// are inside the image, as LineNoise does. (For a straight line through a convex image the
// inside samples are the contiguous run LineNoise keeps.)
[[gnu::always_inline]] inline void BorderValues(const PaddedPlane& ratio, int x0, int y, int n, const Line& line,
                                                int halfLength, float* __restrict value) {
  const int width = ratio.Width(), height = ratio.Height(), R = halfLength;
  const ptrdiff_t stride = ratio.Stride();
  const ptrdiff_t strideA = line.yMajor ? stride : 1, strideB = line.yMajor ? 1 : stride;
  const float* centre = ratio.Row(y) + x0;
  float prev2[Block] = {}, prev1[Block] = {}, in2[Block] = {}, in1[Block] = {}, sum[Block] = {}, seconds[Block] = {};
  for (int s = 0; s <= 2 * R; ++s) {
    const int k = s - R, fl = line.floor[s];
    const float f = line.frac[s];
    const int partner = f > 0 ? 1 : 0;
    // Where this sample is inside: a range of columns, or none.
    int lo = 0, hi = -1;  // x0 + i in [lo, hi]
    if (!line.yMajor) {
      if (y + fl >= 0 && y + fl + partner <= height - 1) lo = -k, hi = width - 1 - k;
    } else {
      if (y + k >= 0 && y + k < height) lo = -fl, hi = width - 1 - fl - partner;
    }
    const float* a = centre + k * strideA + fl * strideB;
    const float* b = a + strideB;
    for (int i = 0; i < n; ++i) {
      const float v = a[i] + f * (b[i] - a[i]);
      const float in = (x0 + i >= lo) & (x0 + i <= hi) ? 1.0f : 0.0f;
      if (s >= 2) {
        const bool keep = in2[i] * in1[i] * in != 0;
        sum[i] += KeepIf(keep, std::fabs(prev2[i] - 2.0f * prev1[i] + v));
        seconds[i] += keep ? 1.0f : 0.0f;
      }
      prev2[i] = prev1[i], prev1[i] = v;
      in2[i] = in1[i], in1[i] = in;
    }
  }
  for (int i = 0; i < n; ++i)
    value[i] = seconds[i] >= 1 ? LineValue(sum[i], seconds[i], float(2 * R - 1), float(R)) : 0.0f;
}

// Rows [y0, y1) of the estimate.
[[gnu::always_inline]] inline void EstimateRowsBody(const PaddedPlane& ratio, const NoiseEstimator::LineTable& lines,
                                                    const uint8_t* active, uint64_t seedKey, int y0, int y1,
                                                    float* noise) {  // active: per run of Block
  const int width = ratio.Width(), height = ratio.Height(), R = lines.halfLength, L = lines.lineCount;
  const float full = float(2 * R - 1);
  const FlushToZeroScope ftz;
  for (int y = y0; y < y1; ++y) {
    const bool borderRow = y < R + 1 || y > height - R - 2;
    for (int x0 = 0; x0 < width; x0 += Block) {
      const int n = std::min(Block, width - x0);
      float* out = noise + size_t(y) * width + x0;
      if (!active[size_t(y) * ((width + Block - 1) / Block) + x0 / Block]) {
        std::fill_n(out, n, 0.0f);
        continue;
      }
      const int step = AngleStep(seedKey, width, x0, y);
      float best[Block] = {}, line[Block];
      if (!borderRow && n == Block && x0 >= R + 1 && x0 + Block - 1 <= width - R - 2) {
        // Interior: every line is whole, so keep the largest sum and take the (monotonic)
        // line value once: the same bits as taking the largest line value.
        for (int l = 0; l < L; ++l) {
          InteriorSums(ratio, x0, y, LineAt(lines, step, l), R, line);
          for (int i = 0; i < Block; ++i) best[i] = std::max(best[i], line[i]);
        }
        for (int i = 0; i < Block; ++i) out[i] = LineValue(best[i], full, full, float(R));
      } else {
        for (int l = 0; l < L; ++l) {
          BorderValues(ratio, x0, y, n, LineAt(lines, step, l), R, line);
          for (int i = 0; i < n; ++i) best[i] = std::max(best[i], line[i]);
        }
        std::copy_n(best, n, out);
      }
    }
  }
}

// Compiled for AVX-512 and AVX2 too where the compiler can dispatch at run time: the same IEEE
// operations on wider vectors (no fused multiply-adds: -ffp-contract=off), so every clone
// gives the same bits.
#if defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define PENUMBRA_NOISE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
#endif
#ifndef PENUMBRA_NOISE_CLONES
#define PENUMBRA_NOISE_CLONES
#endif

PENUMBRA_NOISE_CLONES void EstimateRows(const PaddedPlane& ratio, const NoiseEstimator::LineTable& lines,
                                        const uint8_t* active, uint64_t seedKey, int y0, int y1, float* noise) {
  EstimateRowsBody(ratio, lines, active, seedKey, y0, y1, noise);
}

}  // namespace

void PaddedPlane::Resize(int width, int height, int pad) {
  if (width == width_ && height == height_ && pad == pad_) return;
  width_ = width;
  height_ = height;
  pad_ = pad;
  // The border is never written afterwards; any finite value will do.
  data_.assign(size_t(width + 2 * pad) * (height + 2 * pad), 1.0f);
}

void NoiseEstimator::MarkActive(const PaddedPlane& ratio, int halo) {
  const int width = ratio.Width(), height = ratio.Height(), blocks = (width + Block - 1) / Block;
  varies_.resize(size_t(blocks) * height);
  active_.resize(size_t(blocks) * height);
  // Per row: which runs of Block pixels hold a pixel that differs from its right or lower
  // neighbour; then, into varies_, which runs have one within halo columns (rounded up to
  // whole runs: more runs are sampled than need be, never fewer).
  const int haloRuns = (halo + Block - 1) / Block;
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    uint8_t own[16384 / Block];
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const float* __restrict r = ratio.Row(y);
      const float* __restrict below = y + 1 < height ? ratio.Row(y + 1) : r;
      for (int b = 0; b < blocks; ++b) {
        const int x0 = b * Block, x1 = std::min(width, x0 + Block);
        bool differs = false;
        for (int x = x0; x < x1; ++x) differs |= (x + 1 < width && r[x] != r[x + 1]) | (r[x] != below[x]);
        own[b] = differs;
      }
      uint8_t* out = varies_.data() + size_t(y) * blocks;
      for (int b = 0; b < blocks; ++b) {
        uint8_t any = 0;
        for (int c = std::max(0, b - haloRuns); c <= std::min(blocks - 1, b + haloRuns); ++c) any |= own[c];
        out[b] = any;
      }
    }
  });
  // Then within halo rows: from here on a run is active where its pixels' windows are not
  // all one value.
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      uint8_t* __restrict out = active_.data() + size_t(y) * blocks;
      std::fill(out, out + blocks, uint8_t(0));
      for (int yy = std::max(0, y - halo); yy <= std::min(height - 1, y + halo); ++yy) {
        const uint8_t* __restrict v = varies_.data() + size_t(yy) * blocks;
        for (int b = 0; b < blocks; ++b) out[b] |= v[b];
      }
    }
  });
}

void NoiseEstimator::LineTable::Build(int R, int L) {
  if (halfLength == R && lineCount == L) return;
  halfLength = R;
  lineCount = L;
  const size_t entries = size_t(AngleSteps) * L, samples = 2 * R + 1;
  yMajor.resize(entries);
  slope.resize(entries);
  floor.resize(entries * samples);
  frac.resize(entries * samples);
  for (int a = 0; a < AngleSteps; ++a)
    for (int l = 0; l < L; ++l) {
      const size_t e = size_t(a) * L + l;
      const double theta = ((a + 0.5) / AngleSteps + l) * std::numbers::pi / L;
      const double c = std::cos(theta), s = std::sin(theta);
      yMajor[e] = std::fabs(s) > std::fabs(c);
      slope[e] = float(yMajor[e] ? c / s : s / c);
      for (int k = -R; k <= R; ++k) {
        const float off = float(k) * slope[e];
        floor[e * samples + k + R] = FloorToInt(off);
        frac[e * samples + k + R] = off - float(floor[e * samples + k + R]);
      }
    }
}

float NoiseEstimator::EstimateAt(const PaddedPlane& ratio, int x, int y, int halfLength, int lineCount, uint64_t seed) {
  lines_.Build(halfLength, lineCount);
  const int step = AngleStep(SeedKey(seed), ratio.Width(), x, y);
  float best = 0;
  for (int l = 0; l < lineCount; ++l)
    best = std::max(best, LineNoise(ratio, x, y, LineAt(lines_, step, l), halfLength));
  return best;
}

void NoiseEstimator::Estimate(const PaddedPlane& ratio, int halfLength, int lineCount, uint64_t seed,
                              std::span<float> noise) {
  const int width = ratio.Width(), height = ratio.Height(), R = halfLength;
  if (width < 1 || height < 1 || noise.size() != size_t(width) * height)
    throw std::invalid_argument("NoiseEstimator: image sizes do not match");
  if (R < 2 || R > MaxNoiseRadius || lineCount < 1 || lineCount > MaxNoiseLines)
    throw std::invalid_argument("NoiseEstimator: line half length or count out of range");
  if (ratio.Pad() < R + 2) throw std::invalid_argument("NoiseEstimator: the ratio needs a border of R_e + 2");
  if (width > 16384) throw std::invalid_argument("NoiseEstimator: images are at most 16384 pixels wide");
  lines_.Build(R, lineCount);
  // Windows of half size R_e + 1 hold every sample and its interpolation partner.
  MarkActive(ratio, R + 1);
  const uint64_t seedKey = SeedKey(seed);
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    EstimateRows(ratio, lines_, active_.data(), seedKey, rows.begin(), rows.end(), noise.data());
  });
}

void BoxBlur3x3(std::span<const float> in, std::span<const uint8_t> valid, int width, int height,
                std::span<float> out) {
  const size_t n = size_t(width) * height;
  if (in.size() != n || valid.size() != n || out.size() != n)
    throw std::invalid_argument("BoxBlur3x3: image sizes do not match");
  constexpr int Span = 256;
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    const FlushToZeroScope ftz;
    // Column sums over the three rows for a span of columns, with one column either side
    // (0 outside the image): sum[i] is column x0 − 1 + i.
    float sum[Span + 2], count[Span + 2];
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const int y0 = std::max(0, y - 1), y1 = std::min(height - 1, y + 1);
      for (int x0 = 0; x0 < width; x0 += Span) {
        const int m = std::min(Span, width - x0);
        const int c0 = std::max(0, x0 - 1), c1 = std::min(width, x0 + m + 1);  // columns [c0, c1)
        std::fill_n(sum, m + 2, 0.0f);
        std::fill_n(count, m + 2, 0.0f);
        float* __restrict s = sum + (c0 - (x0 - 1));
        float* __restrict k = count + (c0 - (x0 - 1));
        const int span = c1 - c0;
        for (int yy = y0; yy <= y1; ++yy) {
          const float* __restrict v = in.data() + size_t(yy) * width + c0;
          const uint8_t* __restrict ok = valid.data() + size_t(yy) * width + c0;
          for (int i = 0; i < span; ++i) {
            s[i] += KeepBits(LaneMask(ok[i] != 0), v[i]);
            k[i] += KeepBits(LaneMask(ok[i] != 0), 1.0f);
          }
        }
        const uint8_t* __restrict ok = valid.data() + size_t(y) * width + x0;
        float* __restrict o = out.data() + size_t(y) * width + x0;
        for (int i = 0; i < m; ++i) {
          const float total = sum[i] + sum[i + 1] + sum[i + 2], pixels = count[i] + count[i + 1] + count[i + 2];
          o[i] = KeepBits(LaneMask(ok[i] != 0), total / (pixels > 0 ? pixels : 1.0f));
        }
      }
    }
  });
}

}  // namespace penumbra
