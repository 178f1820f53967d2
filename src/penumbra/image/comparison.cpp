#include "penumbra/image/comparison.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "penumbra/image/error_image.h"
#include "penumbra/image/ssim.h"
#include "penumbra/util/error.h"
#include "penumbra/util/path.h"

namespace penumbra {

namespace {

std::string Size(const Image& image) { return std::to_string(image.Width()) + "x" + std::to_string(image.Height()); }

void CheckFinite(const Image& image, const std::string& path) {
  for (int y = 0; y < image.Height(); ++y)
    for (int x = 0; x < image.Width(); ++x)
      for (int c = 0; c < image.Channels(); ++c) {
        const float v = image.At(x, y, c);
        if (!std::isfinite(v))
          throw InputError(path, "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is " +
                                     (std::isnan(v) ? "NaN" : "infinite") + ": cannot compare");
      }
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

nlohmann::json ToJson(const ChannelMetric& m) {
  return {{"R", m.channel[0]}, {"G", m.channel[1]}, {"B", m.channel[2]}, {"overall", m.overall}};
}

const char* FlipName(FlipVariant v) { return v == FlipVariant::Hdr ? "HDR-FLIP" : "LDR-FLIP"; }

}  // namespace

FlipVariant DefaultFlipVariant(const std::string& referencePath) {
  return LowercaseExtension(referencePath) == ".png" ? FlipVariant::Ldr : FlipVariant::Hdr;
}

void CheckComparable(const Image& candidate, const std::string& candidatePath, const Image& reference,
                     const std::string& referencePath) {
  if (candidate.Width() != reference.Width() || candidate.Height() != reference.Height())
    throw InputError(candidatePath, "is " + Size(candidate) + " but the reference " + referencePath + " is " +
                                        Size(reference) + ": images of different sizes cannot be compared");
  if (candidate.PixelCount() == 0) throw InputError(candidatePath, "has no pixels");
  CheckFinite(candidate, candidatePath);
  CheckFinite(reference, referencePath);
}

ComparisonReport CompareImages(const Image& candidate, const Image& reference, const PixelMask& mask,
                               const CompareOptions& options) {
  ComparisonReport r;
  r.width = candidate.Width();
  r.height = candidate.Height();
  r.meanCandidate = MaskedMean(candidate, mask);
  r.meanReference = MaskedMean(reference, mask);
  r.errors = ComputePixelErrors(candidate, reference, mask);
  r.pixels = r.errors.pixels;
  r.ssim = Ssim(candidate, reference, mask).ssim;
  r.flipVariant = options.flip;
  r.pixelsPerDegree = options.pixelsPerDegree;
  if (options.flip == FlipVariant::Hdr) {
    HdrFlipOptions hdr;
    hdr.pixelsPerDegree = options.pixelsPerDegree;
    HdrFlipResult flip = HdrFlip(candidate, reference, hdr);
    r.flipMap = std::move(flip.map);
    r.startExposure = flip.startExposure;
    r.stopExposure = flip.stopExposure;
    r.exposures = flip.exposures;
  } else {
    r.flipMap = LdrFlip(candidate, reference, options.pixelsPerDegree);
  }
  r.flip = PoolFlip(r.flipMap, mask);
  return r;
}

std::string ComparisonTable(const ComparisonReport& r, const std::string& candidatePath,
                            const std::string& referencePath, const std::optional<ThresholdTest>& threshold) {
  const size_t total = size_t(r.width) * r.height;
  std::string out = "candidate  " + candidatePath + "\nreference  " + referencePath + "\n";
  out += "pixels     " + std::to_string(r.width) + "x" + std::to_string(r.height);
  if (r.pixels != total)
    out += ", " + std::to_string(r.pixels) + " compared (" + std::to_string(total - r.pixels) + " masked out)";
  out += "\n\n";
  char line[256];
  auto row = [&](const char* name, double a, double b, double c, const std::string& overall) {
    std::snprintf(line, sizeof line, "%-20s %12.6g %12.6g %12.6g %12s\n", name, a, b, c, overall.c_str());
    out += line;
  };
  auto metric = [&](const char* name, const ChannelMetric& m) {
    row(name, m.channel[0], m.channel[1], m.channel[2], Format("%.6g", m.overall));
  };
  std::snprintf(line, sizeof line, "%-20s %12s %12s %12s %12s\n", "", "R", "G", "B", "overall");
  out += line;
  const Vec3f mc = r.meanCandidate, mr = r.meanReference;
  row("mean candidate", mc.x, mc.y, mc.z, Format("%.6g", (mc.x + mc.y + mc.z) / 3));
  row("mean reference", mr.x, mr.y, mr.z, Format("%.6g", (mr.x + mr.y + mr.z) / 3));
  row("ratio of means", mc.x / mr.x, mc.y / mr.y, mc.z / mr.z,
      Format("%.6g", double(mc.x + mc.y + mc.z) / (mr.x + mr.y + mr.z)));
  metric("RMSE", r.errors.rmse);
  metric("MSE", r.errors.mse);
  metric("relMSE (eps 0.01)", r.errors.relMse);
  metric("MRAE (eps 0.01)", r.errors.mrae);
  metric("SSIM (sRGB, 11x11)", r.ssim);
  const std::string flipLabel =
      std::string(FlipName(r.flipVariant)) + " (" + Format("%.4g", r.pixelsPerDegree) + " ppd)";
  std::snprintf(line, sizeof line, "%-20s %12s %12s %12s %12.6g\n", flipLabel.c_str(), "", "", "", r.flip.mean);
  out += line;
  std::snprintf(line, sizeof line,
                "  FLIP pooling       mean %.4f, weighted median %.4f, weighted quartiles %.4f / %.4f, max %.4f\n",
                r.flip.mean, r.flip.weightedMedian, r.flip.weightedQuartile1, r.flip.weightedQuartile3, r.flip.max);
  out += line;
  if (r.flipVariant == FlipVariant::Hdr) {
    std::snprintf(line, sizeof line, "  HDR-FLIP exposures %d from %+.3f to %+.3f stops (ACES tone map)\n", r.exposures,
                  r.startExposure, r.stopExposure);
    out += line;
  }
  if (threshold) {
    std::snprintf(line, sizeof line, "\nthreshold  %s = %.6g %s %.6g: %s\n", MetricName(threshold->metric),
                  threshold->value, threshold->metric == Metric::Ssim ? ">=" : "<=", threshold->threshold,
                  threshold->pass ? "pass" : "FAIL");
    out += line;
  }
  return out;
}

std::string ComparisonJson(const ComparisonReport& r, const std::string& candidatePath,
                           const std::string& referencePath, const std::optional<ThresholdTest>& threshold) {
  nlohmann::json j;
  j["candidate"] = candidatePath;
  j["reference"] = referencePath;
  j["width"] = r.width;
  j["height"] = r.height;
  j["pixels"] = r.pixels;
  j["mean_candidate"] = {{"R", r.meanCandidate.x}, {"G", r.meanCandidate.y}, {"B", r.meanCandidate.z}};
  j["mean_reference"] = {{"R", r.meanReference.x}, {"G", r.meanReference.y}, {"B", r.meanReference.z}};
  j["rmse"] = ToJson(r.errors.rmse);
  j["mse"] = ToJson(r.errors.mse);
  j["relmse"] = ToJson(r.errors.relMse);
  j["mrae"] = ToJson(r.errors.mrae);
  j["ssim"] = ToJson(r.ssim);
  nlohmann::json flip = {{"variant", r.flipVariant == FlipVariant::Hdr ? "hdr" : "ldr"},
                         {"pixels_per_degree", r.pixelsPerDegree},
                         {"mean", r.flip.mean},
                         {"weighted_median", r.flip.weightedMedian},
                         {"weighted_quartile_1", r.flip.weightedQuartile1},
                         {"weighted_quartile_3", r.flip.weightedQuartile3},
                         {"max", r.flip.max}};
  if (r.flipVariant == FlipVariant::Hdr) {
    flip["start_exposure"] = r.startExposure;
    flip["stop_exposure"] = r.stopExposure;
    flip["exposures"] = r.exposures;
    flip["tone_mapper"] = "aces";
  }
  j["flip"] = flip;
  if (threshold)
    j["threshold"] = {{"metric", MetricName(threshold->metric)},
                      {"threshold", threshold->threshold},
                      {"value", threshold->value},
                      {"pass", threshold->pass}};
  return j.dump(2) + "\n";
}

Metric ParseMetric(const std::string& name) {
  for (Metric m : {Metric::Rmse, Metric::Mse, Metric::RelMse, Metric::Mrae, Metric::Ssim, Metric::Flip})
    if (name == MetricName(m)) return m;
  throw std::invalid_argument("--metric: unknown metric '" + name +
                              "' (expected rmse, mse, relmse, mrae, ssim or flip)");
}

const char* MetricName(Metric metric) {
  switch (metric) {
    case Metric::Rmse: return "rmse";
    case Metric::Mse: return "mse";
    case Metric::RelMse: return "relmse";
    case Metric::Mrae: return "mrae";
    case Metric::Ssim: return "ssim";
    case Metric::Flip: return "flip";
  }
  return "?";
}

void CheckThreshold(Metric metric, double threshold) {
  const std::string value = Format("%g", threshold), name = MetricName(metric);
  if (std::isnan(threshold)) throw std::invalid_argument("--threshold must be a number, not NaN");
  if (metric == Metric::Ssim && !(threshold >= -1 && threshold <= 1))
    throw std::invalid_argument("--threshold " + value + " is impossible for ssim, which lies in [-1, 1]");
  if (metric == Metric::Flip && !(threshold >= 0 && threshold <= 1))
    throw std::invalid_argument("--threshold " + value + " is impossible for flip, which lies in [0, 1]");
  if (metric != Metric::Ssim && !(threshold >= 0))
    throw std::invalid_argument("--threshold " + value + " is impossible for " + name + ", which is never negative");
  if (metric != Metric::Ssim && std::isinf(threshold))
    throw std::invalid_argument("--threshold " + value + " would pass every image");
}

double MetricValue(const ComparisonReport& r, Metric metric) {
  switch (metric) {
    case Metric::Rmse: return r.errors.rmse.overall;
    case Metric::Mse: return r.errors.mse.overall;
    case Metric::RelMse: return r.errors.relMse.overall;
    case Metric::Mrae: return r.errors.mrae.overall;
    case Metric::Ssim: return r.ssim.overall;
    case Metric::Flip: return r.flip.mean;
  }
  return 0;
}

bool PassesThreshold(Metric metric, double value, double threshold) {
  return metric == Metric::Ssim ? value >= threshold : value <= threshold;
}

ThresholdTest TestThreshold(const ComparisonReport& report, Metric metric, double threshold) {
  ThresholdTest t;
  t.metric = metric;
  t.threshold = threshold;
  t.value = MetricValue(report, metric);
  t.pass = PassesThreshold(metric, t.value, threshold);
  return t;
}

Image ComparisonErrorImage(const ComparisonReport& report, const PixelMask& mask) {
  const std::string caption =
      std::string(FlipName(report.flipVariant)) + " MEAN " + Format("%.4f", report.flip.mean) + " (0 = SAME)";
  return ErrorImage(report.flipMap, caption, mask);
}

}  // namespace penumbra
