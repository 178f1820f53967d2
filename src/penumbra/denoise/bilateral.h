#pragma once
// The denoiser's third pass: one separable (horizontal, then vertical) cross-bilateral
// Gaussian whose weights depend only on the G-buffer, the analytic U and the per-pixel σ —
// never on the images filtered — so that S_N and U_N, filtered together, get identical
// weights (Heitz, Hill & McGuire 2018: "the same per-pixel filters").
//
// It runs tile by tile, both directions in cache: a tile gathers its guides and inputs with
// a border of R pixels, filters the rows of tile and border horizontally, then the tile
// vertically. Edge-stop weights are symmetric, so each pair of pixels is weighed once and
// serves both. Results do not depend on the tiling or on the thread count.

#include <cstdint>
#include <vector>

#include "penumbra/denoise/denoise_guides.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/pixel_memory.h"

namespace penumbra {

class Image;

// Edge-stop weights per unit of each distance between the centre p and a tap q
// (DenoiseOptions documents them; depth and analytic here are per unit of log2, i.e.
// DenoiseOptions' weights times ln 2).
struct EdgeStops {
  float depth = 0, normal = 0, plane = 0, analytic = 0;
};

// What the filter reads. The weight of tap q, |t| pixels from p along the pass's axis, is
//   exp(−t²/σ_p²) · exp(−Σ stop·distance(p, q))   for 0 < |t| <= min(R, ceil(2.5σ_p)),
// 0 where p or q is background; p itself has weight 1 and out_p = Σ w·in_q / Σ w.
// Pixels with σ <= 0.5 have no taps: they pass through with their bits unchanged.
struct FilterSources {
  DenoiseGuides guides;               // position, geometric normal and depth
  const Image* unshadowed = nullptr;  // U (RGB): its luminance is an edge stop
  const Image* shadowed = nullptr;    // S_N (RGB)
  const Image* estimate = nullptr;    // U_N (RGB), or null to filter S_N alone
  const uint8_t* valid = nullptr;     // per pixel: 1 for a usable surface, 0 for background
  const float* sigma = nullptr;       // per pixel σ in pixels (0 on the background)
  int radius = 8;                     // R
  EdgeStops stops;
};

// Milliseconds of one thread inside Filter, by stage.
struct FilterStageTimes {
  double gather = 0, horizontal = 0, vertical = 0;
};

// Per-thread scratch for one tile at a time; sized once, then reused.
class TileFilter {
 public:
  static constexpr int MaxTile = 128;

  // Filters the tile's pixels (a tile at most MaxTile a side); adds its stage times.
  void Filter(const FilterSources& sources, const Tile& tile, FilterStageTimes* times = nullptr);
  // Plane c of the filtered tile — S_N's R, G, B, then U_N's — row-major, the tile's width.
  const float* Result(int c) const { return result_.data() + size_t(c) * resultPlane_; }

 private:
  PixelVector<float> guides_, signal_, footprint_, horizontal_, result_;
  size_t resultPlane_ = 0;
};

}  // namespace penumbra
