#pragma once
// FLIP, the perceptual difference between two images as seen when flipping between them
// (Andersson, Nilsson, Akenine-Moller, Oskarsson, Astrom & Fairchild 2020, "FLIP: A
// Difference Evaluator for Alternating Images", HPG; HDR-FLIP: Andersson, Nilsson,
// Shirley & Akenine-Moller 2021, "Visualizing Errors in Rendered High Dynamic Range
// Images", Eurographics short paper). One value per pixel in [0, 1]: 0 where no
// difference is seen, 1 for the largest; docs/compare.md has the pipeline.

#include <optional>
#include <vector>

#include "penumbra/image/image.h"
#include "penumbra/image/metrics.h"

namespace penumbra {

// Pixels per degree of visual angle for a monitor 'monitorWidth' metres wide showing
// 'resolutionX' pixels, watched from 'distance' metres.
float PixelsPerDegree(float distance, float resolutionX, float monitorWidth);
// The paper's default viewer: 0.7 m from a 0.7 m wide 3840-pixel monitor (67.02 ppd).
inline const float DefaultPixelsPerDegree = PixelsPerDegree(0.7f, 3840.0f, 0.7f);

// The parameters of the paper (Sec. 4-5), fixed.
struct FlipConstants {
  static constexpr float qc = 0.7f;   // exponent of the HyAB colour distance
  static constexpr float pc = 0.4f;   // colour errors below pc * cmax ...
  static constexpr float pt = 0.95f;  // ... map linearly to [0, pt]; the rest to (pt, 1]
  static constexpr float w = 0.082f;  // feature width in degrees (sigma = w/2 of the detectors)
  static constexpr float qf = 0.5f;   // exponent of the feature difference
};

// LDR-FLIP of two linear-RGB images (the sRGB-decoded pixels of LDR images), values
// clamped to [0, 1]. Returns the FLIP map (one channel, the images' size).
Image LdrFlip(const Image& test, const Image& reference, float pixelsPerDegree = DefaultPixelsPerDegree);

// HDR-FLIP's tone mappers. Aces: the ACES filmic fit of Narkowicz 2015 with its 0.6
// pre-exposure cancelled (the paper's choice); Clamp: no tone curve at all (values are
// only clamped), so that HDR-FLIP at one exposure 0 is LDR-FLIP.
enum class ToneMapper { Aces, Clamp };
float ToneMap(float value, ToneMapper toneMapper);

struct HdrFlipOptions {
  float pixelsPerDegree = DefaultPixelsPerDegree;
  ToneMapper toneMapper = ToneMapper::Aces;
  // Exposures in stops; unset: from the reference (HdrFlipExposureRange).
  std::optional<float> startExposure, stopExposure;
  int exposures = 0;  // 0: max(2, ceil(stop - start)), as the paper (1 if start == stop)
};

// The paper's exposure range (HDR-FLIP Sec. 3): with x85 the value the tone mapper maps
// to 0.85, start = log2(x85 / max luminance) and stop = log2(x85 / median luminance) of
// the reference (Rec. 709 luminance of linear RGB). A reference whose median luminance is
// 0 uses the median of its non-zero luminances; an all-black one gives [0, 0].
struct ExposureRange {
  float start = 0, stop = 0;
};
ExposureRange HdrFlipExposureRange(const Image& reference, ToneMapper toneMapper = ToneMapper::Aces);

// HDR-FLIP: LDR-FLIP of both images scaled by 2^exposure, tone-mapped and clamped, at
// 'exposures' evenly spaced exposures from start to stop; per pixel the maximum.
struct HdrFlipResult {
  Image map;
  float startExposure = 0, stopExposure = 0;
  int exposures = 0;
};
HdrFlipResult HdrFlip(const Image& test, const Image& reference, const HdrFlipOptions& options = {});

// One number from a FLIP map, over the masked pixels: the mean (what the FLIP authors
// recommend since 2021), and the weighted median and quartiles of the paper's pooling
// (percentiles of the distribution in which each pixel weighs its own FLIP value).
struct FlipStatistics {
  double mean = 0, weightedMedian = 0, weightedQuartile1 = 0, weightedQuartile3 = 0, max = 0;
};
FlipStatistics PoolFlip(const Image& map, const PixelMask& mask);

}  // namespace penumbra
