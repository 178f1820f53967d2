#pragma once
// The shadow denoiser of the ratio estimator (Heitz, Hill & McGuire 2018; docs/design.md
// "Denoiser"; docs/denoiser.md):
//   S ≈ U · denoise(S_N) / denoise(U_N),
// where denoise is one cross-bilateral filter whose per-pixel size follows the noise of
// the ratio S_N/U_N, applied to S_N and U_N with identical weights. Shading noise is the
// same in S_N and U_N and cancels in the ratio; where only shading is noisy the ratio is
// smooth and the pixel passes through unfiltered, so the analytic U stays sharp.
//
// Passes, each timed: prepare (the ratio and which pixels are surfaces), noise (total
// variation along lines), box (3×3 blur of the noise, per-pixel σ), then one tile pass —
// filter_h (gathering a tile's guides and inputs, horizontal filter), filter_v, composite —
// that keeps each tile in cache from its inputs to its outputs.

#include <cstdint>
#include <string>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "penumbra/denoise/bilateral.h"
#include "penumbra/denoise/denoise_guides.h"
#include "penumbra/denoise/denoise_options.h"
#include "penumbra/denoise/noise_estimate.h"
#include "penumbra/image/image.h"
#include "penumbra/math/ratio.h"
#include "penumbra/util/render_stats.h"

namespace penumbra {

// Milliseconds of each pass of one Denoise call. filter_h, filter_v and composite run
// fused, tile by tile: they share that pass's wall time in proportion to the threads' time
// in each.
struct DenoiseTimings {
  double prepare = 0, noise = 0, box = 0, filterH = 0, filterV = 0, composite = 0;
  double Total() const { return prepare + noise + box + filterH + filterV + composite; }
  // {prefix + "prepare", ...} with the names "prepare", "noise", "box", "filter_h",
  // "filter_v", "composite", for RenderStats::passes.
  std::vector<PassTiming> Passes(const std::string& prefix = "") const;
};

// Which images Denoise fills besides the composite (each costs a full-image write);
// the others are left empty.
struct DenoiseOutputs {
  bool shadowed = false, estimate = false, ratio = false, noise = false, radius = false;
  static DenoiseOutputs All() { return {true, true, true, true, true}; }
};

struct DenoisedShadows {
  Image composite;  // always: the shadowed direct light to show, emission not included:
                    // U · ratio from Denoise, denoise(S_N) from DenoiseShadowedOnly
  Image shadowed;   // denoise(S_N), RGB
  Image estimate;   // denoise(U_N), RGB; never from DenoiseShadowedOnly
  Image ratio;      // S_den/U_den per channel, 1 where U_den <= 1e-4 U (the "correct soft shadow"
                    // image of the talk); never from DenoiseShadowedOnly
  Image noise;      // 1 channel: the box-blurred noise estimate of the ratio, in [0, 1]
  Image radius;     // 1 channel: the filter's σ in pixels; 0 where the pixel passed through
  DenoiseTimings timings;
};

// Holds the scratch planes, sized on first use: a denoiser reused for frames of one size
// allocates nothing (and neither do the DenoisedShadows images it refills).
class ShadowDenoiser {
 public:
  // Throws std::invalid_argument if the options are impossible (DenoiseOptions::Validate).
  explicit ShadowDenoiser(const DenoiseOptions& options);
  const DenoiseOptions& Options() const { return options_; }

  // The ratio estimator: filters shadowed (S_N) and estimate (U_N) with the same weights,
  // from the noise of S_N/U_N and edge stops on the G-buffer and unshadowed (the analytic
  // U); composite = U · S_den/U_den. All images RGB at the guides' pixels (a G-buffer's
  // centres: g = gbuffer.Guides()).
  // Background (invalid) pixels pass through. seed keys the noise lines' random angles:
  // the same inputs and seed give the same bits on any thread count.
  //
  // filterScale (optional, one value per pixel in [0, 1]): multiplies each pixel's σ, so
  // that a caller whose inputs have converged (the temporal renderer's accumulated
  // histories, temporal/filter_scale.h) can step the filter back: σ = saturate(s·noise)·R·scale (s:
  // DenoiseOptions::accumulatedNoiseScale; without filterScale, σ = saturate(s·noise)·R with s =
  // DenoiseOptions::noiseScale).
  void Denoise(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed, const Image& estimate,
               uint64_t seed, DenoisedShadows& out, const DenoiseOutputs& wanted = {},
               const float* filterScale = nullptr);

  // "Go fully stochastic + denoise" (the talk's second straw man): the very weights of
  // Denoise (noise still from S_N/U_N) applied to S_N alone; composite = denoise(S_N).
  void DenoiseShadowedOnly(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed,
                           const Image& estimate, uint64_t seed, DenoisedShadows& out,
                           const DenoiseOutputs& wanted = {}, const float* filterScale = nullptr);

 private:
  void Run(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed, const Image& estimate, uint64_t seed,
           bool withEstimate, DenoisedShadows& out, const DenoiseOutputs& wanted, const float* filterScale);
  // The passes of Run, in its order:
  // prepare: which pixels are surfaces, and the luminance ratio S_N/U_N (valid_, ratio_).
  void Prepare(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed, const Image& estimate);
  // noise: the ratio's noise by total variation along lines (rawNoise_).
  void EstimateNoise(uint64_t seed);
  // box: the 3×3 blur of the noise (noise_) and each pixel's σ (sigma_); the noise and radius AOVs.
  void BoxBlurAndSigma(int width, int height, const float* filterScale, const DenoiseOutputs& wanted,
                       DenoisedShadows& out);
  // filter_h, filter_v, composite, tile by tile: the cross-bilateral filter and U · S_den/U_den.
  void FilterAndComposite(const DenoiseGuides& g, const Image& unshadowed, const Image& shadowed, const Image& estimate,
                          bool withEstimate, const DenoiseOutputs& wanted, DenoisedShadows& out);

  // One per thread: the tile filter's scratch and the thread's time in each stage.
  struct TileWorker {
    TileFilter filter;
    FilterStageTimes times;
    double compositeMs = 0;
  };

  DenoiseOptions options_;
  NoiseEstimator noiseEstimator_;
  PaddedPlane ratio_;
  PixelVector<uint8_t> valid_;
  PixelVector<float> rawNoise_, noise_, sigma_;
  tbb::enumerable_thread_specific<TileWorker> workers_;
};

// S_den/U_den per channel, 1 where U_den <= RatioGuard · U (math/ratio.h).
Image ShadowRatio(const Image& unshadowed, const Image& shadowedDen, const Image& estimateDen);
// U · S_den/U_den per channel with the same guard (emission not included).
Image CompositeRatio(const Image& unshadowed, const Image& shadowedDen, const Image& estimateDen);

}  // namespace penumbra
