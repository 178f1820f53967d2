#pragma once
// A candidate image measured against a reference with every metric penumbra knows:
// what `penumbra compare` prints, writes as JSON and tests against a threshold
// (docs/compare.md).

#include <optional>
#include <string>

#include "penumbra/image/flip.h"
#include "penumbra/image/image.h"
#include "penumbra/image/metrics.h"

namespace penumbra {

enum class FlipVariant { Ldr, Hdr };
// HDR-FLIP for an EXR reference (its exposures come from the reference), LDR-FLIP for a PNG.
FlipVariant DefaultFlipVariant(const std::string& referencePath);

struct CompareOptions {
  FlipVariant flip = FlipVariant::Hdr;
  float pixelsPerDegree = DefaultPixelsPerDegree;
};

struct ComparisonReport {
  int width = 0, height = 0;
  size_t pixels = 0;  // compared (the mask's)
  Vec3f meanCandidate, meanReference;
  PixelErrors errors;  // RMSE, MSE, relMSE, MRAE
  ChannelMetric ssim;
  FlipVariant flipVariant = FlipVariant::Hdr;
  float pixelsPerDegree = DefaultPixelsPerDegree;
  FlipStatistics flip;
  float startExposure = 0, stopExposure = 0;  // HDR-FLIP only
  int exposures = 0;
  Image flipMap;
};

// Throws InputError naming the file when the two differ in size or either holds a pixel
// that is NaN or infinite (the first one found is named).
void CheckComparable(const Image& candidate, const std::string& candidatePath, const Image& reference,
                     const std::string& referencePath);

ComparisonReport CompareImages(const Image& candidate, const Image& reference, const PixelMask& mask,
                               const CompareOptions& options = {});

// The metrics a threshold can test, by their overall value: rmse, mse, relmse, mrae and
// flip (the mean) pass when value <= threshold; ssim, a similarity, when value >= threshold.
enum class Metric { Rmse, Mse, RelMse, Mrae, Ssim, Flip };
Metric ParseMetric(const std::string& name);  // throws std::invalid_argument listing the names
const char* MetricName(Metric metric);
// Throws std::invalid_argument for a threshold no value of the metric can meaningfully
// meet or fail: NaN, negative, or for flip above 1, for ssim outside [-1, 1].
void CheckThreshold(Metric metric, double threshold);
double MetricValue(const ComparisonReport& report, Metric metric);
bool PassesThreshold(Metric metric, double value, double threshold);

struct ThresholdTest {
  Metric metric = Metric::Flip;
  double threshold = 0, value = 0;
  bool pass = true;
};
ThresholdTest TestThreshold(const ComparisonReport& report, Metric metric, double threshold);

// The report as a table for people, and as JSON for scripts (schema in docs/compare.md);
// with a threshold test, its outcome too.
std::string ComparisonTable(const ComparisonReport& report, const std::string& candidatePath,
                            const std::string& referencePath, const std::optional<ThresholdTest>& threshold = {});
std::string ComparisonJson(const ComparisonReport& report, const std::string& candidatePath,
                           const std::string& referencePath, const std::optional<ThresholdTest>& threshold = {});

// The FLIP map as a false-colour picture with its legend (ErrorImage), captioned with
// the variant and the mean.
Image ComparisonErrorImage(const ComparisonReport& report, const PixelMask& mask);

}  // namespace penumbra
