#include "penumbra/denoise/denoiser.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "penumbra/denoise/fast_math.h"
#include "penumbra/util/flush_to_zero.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/timer.h"

namespace penumbra {

namespace {

using denoise_detail::KeepBits;
using denoise_detail::LaneMask;
using denoise_detail::SelectBits;

// The fused filter and composite pass works on tiles this size, the largest the filter takes.
constexpr int TileSize = TileFilter::MaxTile;

// Compiled for AVX-512 and AVX2 too where the compiler can dispatch at run time (the same bits:
// no fused multiply-adds, -ffp-contract=off).
#if defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define PENUMBRA_COMPOSITE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
#endif
#ifndef PENUMBRA_COMPOSITE_CLONES
#define PENUMBRA_COMPOSITE_CLONES
#endif

// Resizes only when the size differs, so that reused outputs allocate nothing.
void EnsureImage(Image& image, int width, int height, int channels) {
  if (image.Width() != width || image.Height() != height || image.Channels() != channels)
    image = Image(width, height, channels);
}

template <typename F>
void ParallelRows(int height, F&& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    const FlushToZeroScope ftz;
    for (int y = rows.begin(); y != rows.end(); ++y) body(y);
  });
}

void CheckSize(const Image& image, int width, int height, const char* name) {
  if (image.Width() != width || image.Height() != height || image.Channels() != 3)
    throw std::invalid_argument(std::string("ShadowDenoiser: the ") + name + " image is " +
                                std::to_string(image.Width()) + "x" + std::to_string(image.Height()) + "x" +
                                std::to_string(image.Channels()) + ", not RGB at the G-buffer's " +
                                std::to_string(width) + "x" + std::to_string(height));
}

// One row of the prepare pass: which pixels hit a surface, and the luminance ratio S_N/U_N
// (1 on the background and where U_N is dark). (Surfaces whose G-buffer data is not
// finite are dropped later, by the filter's gather, which reads that data anyway.)
void PrepareRow(int width, const uint8_t* __restrict hit, const float* __restrict shadowed,
                const float* __restrict estimate, const float* __restrict unshadowed, uint8_t* __restrict valid,
                float* __restrict ratio) {
  for (int x = 0; x < width; ++x) {
    const float s = 0.2126f * shadowed[3 * x] + 0.7152f * shadowed[3 * x + 1] + 0.0722f * shadowed[3 * x + 2];
    const float u = 0.2126f * estimate[3 * x] + 0.7152f * estimate[3 * x + 1] + 0.0722f * estimate[3 * x + 2];
    const float a = 0.2126f * unshadowed[3 * x] + 0.7152f * unshadowed[3 * x + 1] + 0.0722f * unshadowed[3 * x + 2];
    const float r = s / u;  // (selected away where u is dark)
    valid[x] = hit[x] != 0;
    ratio[x] = SelectBits(LaneMask((hit[x] != 0) & (u > RatioGuard * a) & (r - r == 0)), r, 1.0f);
  }
}

// One tile row of the composite: S_den, U_den (the filtered tile, or the inputs where the
// tile did not filter), U · S_den/U_den, and the requested AOVs, all RGB interleaved.
struct CompositeRow {
  int n = 0;
  const uint8_t* valid = nullptr;
  const float* den[6] = {};  // planar filtered rows; null: the tile passed through
  bool allValid = false;     // every pixel a surface: the inputs are not needed
  const float* rawS = nullptr;
  const float* rawU = nullptr;
  const float* analytic = nullptr;
  float* composite = nullptr;
  float* shadowed = nullptr;  // null: not wanted
  float* estimate = nullptr;
  float* ratio = nullptr;
};

// Branch-free, so that it vectorises: the background keeps its inputs; surfaces take the
// filtered values, or their inputs with non-finite values as 0 (what the filter would give).
[[gnu::always_inline]] inline void CompositeBody(const CompositeRow& row, bool withEstimate) {
  constexpr int MaxRow = TileSize;
  float s[3][MaxRow], u[3][MaxRow], r[3][MaxRow];
  const int n = row.n;
  const uint8_t* __restrict valid = row.valid;
  for (int c = 0; c < (withEstimate ? 2 : 1); ++c) {
    const float* __restrict raw = (c == 0 ? row.rawS : row.rawU);
    for (int k = 0; k < 3; ++k) {
      float* __restrict out = c == 0 ? s[k] : u[k];
      const float* __restrict den = row.den[3 * c + k];
      if (den && row.allValid) std::copy_n(den, n, out);
      else if (den)
        for (int x = 0; x < n; ++x) out[x] = SelectBits(LaneMask(valid[x] != 0), den[x], raw[3 * x + k]);
      else
        for (int x = 0; x < n; ++x) {
          const float v = raw[3 * x + k];
          out[x] = KeepBits(~(LaneMask(valid[x] != 0) & LaneMask(v - v != 0)), v);
        }
    }
  }
  float* __restrict composite = row.composite;
  const float* __restrict analytic = row.analytic;
  if (!withEstimate) {
    for (int k = 0; k < 3; ++k)
      for (int x = 0; x < n; ++x) composite[3 * x + k] = s[k][x];
  } else {
    for (int k = 0; k < 3; ++k) {
      const float* __restrict sk = s[k];
      const float* __restrict uk = u[k];
      float* __restrict rk = r[k];
      for (int x = 0; x < n; ++x)
        rk[x] = SelectBits(LaneMask(uk[x] > RatioGuard * analytic[3 * x + k]), sk[x] / uk[x], 1.0f);
      for (int x = 0; x < n; ++x) composite[3 * x + k] = analytic[3 * x + k] * rk[x];
    }
  }
  const auto interleave = [n](float(*planes)[MaxRow], float* __restrict out) {
    for (int k = 0; k < 3; ++k)
      for (int x = 0; x < n; ++x) out[3 * x + k] = planes[k][x];
  };
  if (row.shadowed) interleave(s, row.shadowed);
  if (row.estimate) interleave(u, row.estimate);
  if (row.ratio) interleave(r, row.ratio);
}

PENUMBRA_COMPOSITE_CLONES void Composite(const CompositeRow& row, bool withEstimate) {
  CompositeBody(row, withEstimate);
}

}  // namespace

std::vector<PassTiming> DenoiseTimings::Passes(const std::string& prefix) const {
  return {{prefix + "prepare", prepare},  {prefix + "noise", noise},      {prefix + "box", box},
          {prefix + "filter_h", filterH}, {prefix + "filter_v", filterV}, {prefix + "composite", composite}};
}

ShadowDenoiser::ShadowDenoiser(const DenoiseOptions& options) : options_(options) { options_.Validate(); }

void ShadowDenoiser::Denoise(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed,
                             const Image& estimate, uint64_t seed, DenoisedShadows& out, const DenoiseOutputs& wanted,
                             const float* filterScale) {
  Run(g, unshadowed, shadowed, estimate, seed, true, out, wanted, filterScale);
}

void ShadowDenoiser::DenoiseShadowedOnly(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed,
                                         const Image& estimate, uint64_t seed, DenoisedShadows& out,
                                         const DenoiseOutputs& wanted, const float* filterScale) {
  Run(g, unshadowed, shadowed, estimate, seed, false, out, wanted, filterScale);
}

// The passes in order, each timed; filter_h, filter_v and composite time themselves.
void ShadowDenoiser::Run(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed, const Image& estimate,
                         uint64_t seed, bool withEstimate, DenoisedShadows& out, const DenoiseOutputs& wanted,
                         const float* filterScale) {
  if (g.width < 1 || g.height < 1 || !g.valid || !g.position || !g.geometricNormal || !g.depth)
    throw std::invalid_argument("ShadowDenoiser: the G-buffer is empty or its arrays do not match its size");
  CheckSize(unshadowed, g.width, g.height, "unshadowed (U)");
  CheckSize(shadowed, g.width, g.height, "shadowed (S_N)");
  CheckSize(estimate, g.width, g.height, "estimate (U_N)");
  DenoiseTimings& timings = out.timings;

  auto start = Clock::now();
  Prepare(g, unshadowed, shadowed, estimate);
  timings.prepare = MillisecondsSince(start);

  start = Clock::now();
  EstimateNoise(seed);
  timings.noise = MillisecondsSince(start);

  start = Clock::now();
  BoxBlurAndSigma(g.width, g.height, filterScale, wanted, out);
  timings.box = MillisecondsSince(start);

  FilterAndComposite(g, unshadowed, shadowed, estimate, withEstimate, wanted, out);
}

// Prepare: the ratio S_N/U_N on luminance (padded for the noise lines), and the surfaces.
void ShadowDenoiser::Prepare(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed,
                             const Image& estimate) {
  const int width = g.width, height = g.height;
  const size_t n = size_t(width) * height;
  ratio_.Resize(width, height, options_.noiseRadius + 2);
  valid_.resize(n);
  rawNoise_.resize(n);
  noise_.resize(n);
  sigma_.resize(n);
  ParallelRows(height, [&](int y) {
    const size_t row = size_t(y) * width;
    PrepareRow(width, g.valid + row, shadowed.Data() + 3 * row, estimate.Data() + 3 * row, unshadowed.Data() + 3 * row,
               valid_.data() + row, ratio_.Row(y));
  });
}

// Pass 1: the noise of the ratio, by total variation along lines.
void ShadowDenoiser::EstimateNoise(uint64_t seed) {
  noiseEstimator_.Estimate(ratio_, options_.noiseRadius, options_.lineCount, seed, rawNoise_);
}

// Pass 2: 3×3 box blur of the estimate, then each pixel's σ = saturate(s·noise)·R (s =
// noiseScale; with the caller's per-pixel filter scale, s = accumulatedNoiseScale and σ
// times the scale), 0 where it passes through (σ <= 0.5: no shadow noise there).
void ShadowDenoiser::BoxBlurAndSigma(int width, int height, const float* filterScale, const DenoiseOutputs& wanted,
                                     DenoisedShadows& out) {
  BoxBlur3x3(rawNoise_, valid_, width, height, noise_);
  const float R = float(options_.radius);
  const float noiseScale = filterScale ? options_.accumulatedNoiseScale : options_.noiseScale;
  ParallelRows(height, [&](int y) {
    const float* __restrict noise = noise_.data() + size_t(y) * width;
    const uint8_t* __restrict valid = valid_.data() + size_t(y) * width;
    float* __restrict sigma = sigma_.data() + size_t(y) * width;
    const float* __restrict history = filterScale ? filterScale + size_t(y) * width : nullptr;
    for (int x = 0; x < width; ++x) {
      const float scaled = noiseScale * noise[x];
      float s = SelectBits(LaneMask(scaled < 1.0f), scaled, 1.0f) * R;
      if (history) s *= history[x];
      sigma[x] = KeepBits(LaneMask((valid[x] != 0) & (s > 0.5f)), s);
    }
  });
  if (wanted.noise) {
    EnsureImage(out.noise, width, height, 1);
    std::copy(noise_.begin(), noise_.end(), out.noise.Data());
  } else {
    out.noise = Image();
  }
  if (wanted.radius) {
    EnsureImage(out.radius, width, height, 1);
    std::copy(sigma_.begin(), sigma_.end(), out.radius.Data());
  } else {
    out.radius = Image();
  }
}

// Pass 3 and 4, tile by tile: the cross-bilateral Gaussian (horizontal, vertical; the same
// weights for every plane), then the composite U · S_den/U_den. The background keeps its
// input. Depth and analytic distances are log2 in the guides: their weights × ln 2.
void ShadowDenoiser::FilterAndComposite(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed,
                                        const Image& estimate, bool withEstimate, const DenoiseOutputs& wanted,
                                        DenoisedShadows& out) {
  const int width = g.width, height = g.height;
  const auto start = Clock::now();
  const bool wantShadowed = wanted.shadowed, wantEstimate = wanted.estimate && withEstimate,
             wantRatio = wanted.ratio && withEstimate;
  EnsureImage(out.composite, width, height, 3);
  if (wantShadowed) EnsureImage(out.shadowed, width, height, 3);
  else out.shadowed = Image();
  if (wantEstimate) EnsureImage(out.estimate, width, height, 3);
  else out.estimate = Image();
  if (wantRatio) EnsureImage(out.ratio, width, height, 3);
  else out.ratio = Image();
  FilterSources sources;
  sources.guides = g;
  sources.unshadowed = &unshadowed;
  sources.shadowed = &shadowed;
  sources.estimate = withEstimate ? &estimate : nullptr;
  sources.valid = valid_.data();
  sources.sigma = sigma_.data();
  sources.radius = options_.radius;
  sources.stops = {options_.depthWeight * std::numbers::ln2_v<float>, options_.normalWeight, options_.planeWeight,
                   options_.analyticWeight * std::numbers::ln2_v<float>};
  for (TileWorker& w : workers_) w.times = {}, w.compositeMs = 0;
  const float* rawS = shadowed.Data();
  const float* rawU = estimate.Data();
  const float* analytic = unshadowed.Data();
  float* outComposite = out.composite.Data();
  float* outShadowed = out.shadowed.Data();
  float* outEstimate = out.estimate.Data();
  float* outRatio = out.ratio.Data();
  const uint8_t* validPixel = valid_.data();
  ParallelForTiles(width, height, TileSize, [&](const Tile& tile) {
    TileWorker& worker = workers_.local();
    // A tile where no pixel filters needs no filter at all.
    bool filters = false;
    for (int y = tile.y0; y < tile.y1 && !filters; ++y)
      for (int x = tile.x0; x < tile.x1; ++x) filters |= sigma_[size_t(y) * width + x] > 0;
    if (filters) worker.filter.Filter(sources, tile, &worker.times);
    const auto compositeStart = Clock::now();
    const FlushToZeroScope ftz;
    const int tileWidth = tile.x1 - tile.x0;
    for (int y = tile.y0; y < tile.y1; ++y) {
      const size_t first = size_t(y) * width + tile.x0, local = size_t(y - tile.y0) * tileWidth;
      CompositeRow row;
      row.n = tileWidth;
      row.valid = validPixel + first;
      row.allValid = std::memchr(row.valid, 0, tileWidth) == nullptr;
      for (int c = 0; c < (withEstimate ? 6 : 3); ++c) row.den[c] = filters ? worker.filter.Result(c) + local : nullptr;
      row.rawS = rawS + 3 * first;
      row.rawU = rawU + 3 * first;
      row.analytic = analytic + 3 * first;
      row.composite = outComposite + 3 * first;
      row.shadowed = wantShadowed ? outShadowed + 3 * first : nullptr;
      row.estimate = wantEstimate ? outEstimate + 3 * first : nullptr;
      row.ratio = wantRatio ? outRatio + 3 * first : nullptr;
      Composite(row, withEstimate);
    }
    worker.compositeMs += MillisecondsSince(compositeStart);
  });
  // Share the fused pass's wall time by the threads' time in each stage.
  const double wall = MillisecondsSince(start);
  double h = 0, v = 0, c = 0;
  for (const TileWorker& w : workers_) {
    h += w.times.gather + w.times.horizontal;
    v += w.times.vertical;
    c += w.compositeMs;
  }
  const double threadTotal = std::max(h + v + c, 1e-9);
  out.timings.filterH = wall * h / threadTotal;
  out.timings.filterV = wall * v / threadTotal;
  out.timings.composite = wall * c / threadTotal;
}

Image ShadowRatio(const Image& unshadowed, const Image& shadowedDen, const Image& estimateDen) {
  for (const Image* image : {&shadowedDen, &estimateDen})
    if (image->Width() != unshadowed.Width() || image->Height() != unshadowed.Height() || image->Channels() != 3 ||
        unshadowed.Channels() != 3)
      throw std::invalid_argument("ShadowRatio: the images are not RGB of one size");
  Image ratio(shadowedDen.Width(), shadowedDen.Height(), 3);
  const float* s = shadowedDen.Data();
  const float* e = estimateDen.Data();
  const float* u = unshadowed.Data();
  float* r = ratio.Data();
  for (size_t i = 0; i < 3 * ratio.PixelCount(); ++i) r[i] = RatioChannel(s[i], e[i], u[i]);
  return ratio;
}

Image CompositeRatio(const Image& unshadowed, const Image& shadowedDen, const Image& estimateDen) {
  Image composite = ShadowRatio(unshadowed, shadowedDen, estimateDen);
  const float* u = unshadowed.Data();
  float* c = composite.Data();
  for (size_t i = 0; i < 3 * composite.PixelCount(); ++i) c[i] *= u[i];
  return composite;
}

}  // namespace penumbra
