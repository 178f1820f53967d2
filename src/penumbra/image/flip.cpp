#include "penumbra/image/flip.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "penumbra/image/convolution.h"
#include "penumbra/math/constants.h"

namespace penumbra {

namespace {

Image Plane(const Image& like) { return Image(like.Width(), like.Height(), 1); }

// ------------------------------------------------------------------------------ colour spaces

// Linear Rec. 709 / sRGB primaries with D65 white (IEC 61966-2-1) to CIE XYZ, and back.
constexpr float XyzFromRgb[3][3] = {{0.4123908f, 0.3575843f, 0.1804808f},
                                    {0.2126390f, 0.7151687f, 0.0721923f},
                                    {0.0193308f, 0.1191948f, 0.9505322f}};
constexpr float RgbFromXyz[3][3] = {{3.2409699f, -1.5373832f, -0.4986108f},
                                    {-0.9692436f, 1.8759675f, 0.0415551f},
                                    {0.0556301f, -0.2039770f, 1.0569715f}};

constexpr Vec3f Multiply(const float m[3][3], Vec3f v) {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

// The reference white (Xn, Yn, Zn): RGB (1, 1, 1), so that grey has a = b = 0 exactly.
constexpr Vec3f WhiteXyz = Multiply(XyzFromRgb, Vec3f(1));

// YyCxCz, the linearised CIELAB opponent space in which FLIP filters (FLIP Sec. 4.1):
// CIELAB with the cube root left out, so that spatial filtering is linear in XYZ.
Vec3f YccFromXyz(Vec3f xyz) {
  const Vec3f n = xyz / WhiteXyz;
  return {116 * n.y - 16, 500 * (n.x - n.y), 200 * (n.y - n.z)};
}
Vec3f XyzFromYcc(Vec3f ycc) {
  const float y = (ycc.x + 16) / 116;
  return Vec3f{y + ycc.y / 500, y, y - ycc.z / 200} * WhiteXyz;
}

// CIELAB (CIE 15:2004) with the Hunt adjustment of FLIP Sec. 4.1: chroma scaled by
// 0.01 L*, so that dark colours differ less in chroma.
float LabF(float t) {
  constexpr float delta = 6.0f / 29.0f;
  return t > delta * delta * delta ? std::cbrt(t) : t / (3 * delta * delta) + 4.0f / 29.0f;
}
Vec3f HuntLabFromRgb(Vec3f rgb) {
  const Vec3f n = Multiply(XyzFromRgb, rgb) / WhiteXyz;
  const float fx = LabF(n.x), fy = LabF(n.y), fz = LabF(n.z);
  const float L = 116 * fy - 16;
  return {L, 0.01f * L * 500 * (fx - fy), 0.01f * L * 200 * (fy - fz)};
}

// HyAB (Abasi et al. 2020): city-block in lightness, Euclidean in chroma.
float HyAB(Vec3f a, Vec3f b) { return std::abs(a.x - b.x) + std::sqrt(Sqr(a.y - b.y) + Sqr(a.z - b.z)); }

// The largest colour error, cmax: between pure green and pure blue (FLIP Sec. 4.1).
float MaxColorDistance() {
  return std::pow(HyAB(HuntLabFromRgb({0, 1, 0}), HuntLabFromRgb({0, 0, 1})), FlipConstants::qc);
}

Vec3f Clamp01(Vec3f v) { return {Clamp(v.x, 0, 1), Clamp(v.y, 0, 1), Clamp(v.z, 0, 1)}; }

// ------------------------------------------------------------------------------ filters

// The contrast sensitivity functions of the three opponent channels as spatial filters
// (FLIP Sec. 4.1, Eq. 2 and Table 1): sums of Gaussians
//   S(x) = sum_i a_i sqrt(pi / b_i) exp(-pi^2 |x|^2 / b_i),   x in degrees,
// each normalised to unit sum, on a square of radius ceil(3 sqrt(b_max / (2 pi^2)) ppd).
// Separable: the achromatic and red-green filters are one Gaussian each, the blue-yellow
// one the sum of two separable Gaussians g_i(x) g_i(y), g_i = sqrt(a_i sqrt(pi / b_i)) exp(...).
struct CsfKernels {
  std::vector<float> y, cx, cz1, cz2;
};

CsfKernels MakeCsfKernels(float ppd) {
  struct Gaussian {
    float a, b;
  };
  constexpr Gaussian achromatic{1, 0.0047f}, redGreen{1, 0.0053f}, blueYellow1{34.1f, 0.04f},
      blueYellow2{13.5f, 0.025f};
  constexpr float bMax = 0.04f;
  const int radius = int(std::ceil(3 * std::sqrt(bMax / (2 * Pi * Pi)) * ppd));
  auto sampled = [&](Gaussian g, bool sqrtAmplitude) {
    std::vector<float> k(2 * radius + 1);
    const float amplitude = g.a * std::sqrt(Pi / g.b);
    for (int i = -radius; i <= radius; ++i) {
      const float x = i / ppd;
      k[i + radius] = (sqrtAmplitude ? std::sqrt(amplitude) : amplitude) * std::exp(-Pi * Pi * x * x / g.b);
    }
    return k;
  };
  auto scaled = [](std::vector<float> k, double by) {
    for (float& v : k) v = float(v * by);
    return k;
  };
  auto sum = [](const std::vector<float>& k) {
    double s = 0;
    for (float v : k) s += v;
    return s;
  };
  CsfKernels kernels;
  kernels.y = sampled(achromatic, false);
  kernels.y = scaled(kernels.y, 1 / sum(kernels.y));
  kernels.cx = sampled(redGreen, false);
  kernels.cx = scaled(kernels.cx, 1 / sum(kernels.cx));
  // The 2-D blue-yellow kernel g1 g1 + g2 g2 sums to s1^2 + s2^2.
  kernels.cz1 = sampled(blueYellow1, true);
  kernels.cz2 = sampled(blueYellow2, true);
  const double s1 = sum(kernels.cz1), s2 = sum(kernels.cz2), norm = 1 / std::sqrt(s1 * s1 + s2 * s2);
  kernels.cz1 = scaled(kernels.cz1, norm);
  kernels.cz2 = scaled(kernels.cz2, norm);
  return kernels;
}

// The edge and point detectors (FLIP Sec. 4.2): first and second derivatives of a
// Gaussian of sigma = w/2 degrees, radius ceil(3 sigma) pixels. The Gaussian is
// normalised to unit sum; each derivative so that its positive weights sum to 1 and its
// negative ones to -1 (so on [0, 1] images each response lies in [-1, 1]).
struct FeatureKernels {
  std::vector<float> gaussian, first, second;
};

FeatureKernels MakeFeatureKernels(float ppd) {
  const float sigma = 0.5f * FlipConstants::w * ppd;
  const int radius = int(std::ceil(3 * sigma));
  FeatureKernels k;
  k.gaussian.resize(2 * radius + 1);
  k.first.resize(2 * radius + 1);
  k.second.resize(2 * radius + 1);
  double gSum = 0, firstPositive = 0, firstNegative = 0, secondPositive = 0, secondNegative = 0;
  for (int i = -radius; i <= radius; ++i) {
    const float g = std::exp(-0.5f * i * i / (sigma * sigma));
    const float first = -float(i) * g, second = (i * i / (sigma * sigma) - 1) * g;
    k.gaussian[i + radius] = g;
    k.first[i + radius] = first;
    k.second[i + radius] = second;
    gSum += g;
    (first > 0 ? firstPositive : firstNegative) += std::abs(first);
    (second > 0 ? secondPositive : secondNegative) += std::abs(second);
  }
  for (size_t i = 0; i < k.gaussian.size(); ++i) {
    k.gaussian[i] = float(k.gaussian[i] / gSum);
    k.first[i] = float(k.first[i] / (k.first[i] > 0 ? firstPositive : firstNegative));
    k.second[i] = float(k.second[i] / (k.second[i] > 0 ? secondPositive : secondNegative));
  }
  return k;
}

// ------------------------------------------------------------------------------ the pipeline

struct FlipKernels {
  CsfKernels csf;
  FeatureKernels features;
};

FlipKernels MakeKernels(float ppd) {
  if (!(ppd > 0) || ppd > 1000) throw std::invalid_argument("FLIP: pixels per degree must be in (0, 1000]");
  return {MakeCsfKernels(ppd), MakeFeatureKernels(ppd)};
}

// The filter bank of both images. Per image i: inputs 4i + (Yy, Cx, Cz, Y / Yn); row stages
// 7i + (CSF on Yy, Cx, Cz twice; feature Gaussian, first and second derivative on Y / Yn);
// column stages 8i + (the four CSF ones; d/dx, d/dy, d2/dx2, d2/dy2).
constexpr int InputsPerImage = 4, RowStagesPerImage = 7, ColumnStagesPerImage = 8;

void MakeFilterBank(const FlipKernels& k, std::vector<RowStage>& rows, std::vector<ColumnStage>& columns) {
  const FeatureKernels& f = k.features;
  for (int image = 0; image < 2; ++image) {
    const int in = InputsPerImage * image, row = RowStagesPerImage * image;
    rows.insert(rows.end(), {{in + 0, k.csf.y},
                             {in + 1, k.csf.cx},
                             {in + 2, k.csf.cz1},
                             {in + 2, k.csf.cz2},
                             {in + 3, f.gaussian},
                             {in + 3, f.first},
                             {in + 3, f.second}});
    columns.insert(columns.end(), {{row + 0, k.csf.y},
                                   {row + 1, k.csf.cx},
                                   {row + 2, k.csf.cz1},
                                   {row + 3, k.csf.cz2},
                                   {row + 5, f.gaussian},
                                   {row + 4, f.first},
                                   {row + 6, f.gaussian},
                                   {row + 4, f.second}});
  }
}

// LDR-FLIP of ToneMap(scale * test) against ToneMap(scale * reference) into 'map', or
// (maxInto) its per-pixel maximum with what 'map' holds. Clamp with scale 1 is LDR-FLIP.
void ComputeFlip(const Image& test, const Image& reference, const FlipKernels& kernels, float scale,
                 ToneMapper toneMapper, Image& map, bool maxInto) {
  const int w = test.Width();
  std::vector<RowStage> rows;
  std::vector<ColumnStage> columns;
  MakeFilterBank(kernels, rows, columns);
  const float cmax = MaxColorDistance(), pccmax = FlipConstants::pc * cmax;
  const Image* images[2] = {&test, &reference};
  FilterSeparably(
      w, test.Height(), 2 * InputsPerImage, rows, columns, Border::Clamp,
      // Exposure and tone map, then linear RGB -> XYZ -> YyCxCz, and the luminance Y / Yn in
      // [0, 1] for the feature detectors.
      [&](int y, float* const* in) {
        for (int image = 0; image < 2; ++image) {
          float* const* out = in + InputsPerImage * image;
          for (int x = 0; x < w; ++x) {
            const Vec3f v = images[image]->Rgb(x, y) * scale;
            const Vec3f rgb{ToneMap(v.x, toneMapper), ToneMap(v.y, toneMapper), ToneMap(v.z, toneMapper)};
            const Vec3f xyz = Multiply(XyzFromRgb, rgb), ycc = YccFromXyz(xyz);
            out[0][x] = ycc.x;
            out[1][x] = ycc.y;
            out[2][x] = ycc.z;
            out[3][x] = xyz.y / WhiteXyz.y;
          }
        }
      },
      [&](int y, const float* const* filtered) {
        float* mapRow = map.Data() + size_t(y) * w;
        for (int x = 0; x < w; ++x) {
          // Per image: the filtered colour back to linear RGB clamped to [0, 1], then
          // Hunt-adjusted CIELAB; the edge and point feature magnitudes.
          Vec3f lab[2];
          float edges[2], points[2];
          for (int image = 0; image < 2; ++image) {
            const float* const* f = filtered + ColumnStagesPerImage * image;
            const Vec3f ycc{f[0][x], f[1][x], f[2][x] + f[3][x]};
            lab[image] = HuntLabFromRgb(Clamp01(Multiply(RgbFromXyz, XyzFromYcc(ycc))));
            edges[image] = std::sqrt(f[4][x] * f[4][x] + f[5][x] * f[5][x]);
            points[image] = std::sqrt(f[6][x] * f[6][x] + f[7][x] * f[7][x]);
          }
          // Colour difference (Eq. 4-5): HyAB^qc, compressed so that pc * cmax maps to pt.
          float colour = std::pow(HyAB(lab[1], lab[0]), FlipConstants::qc);
          colour = colour < pccmax ? colour * FlipConstants::pt / pccmax
                                   : FlipConstants::pt + (colour - pccmax) / (cmax - pccmax) * (1 - FlipConstants::pt);
          // Feature difference (Eq. 7) and the combination (Eq. 8): features raise the error.
          const float edge = std::abs(edges[1] - edges[0]), point = std::abs(points[1] - points[0]);
          static_assert(FlipConstants::qf == 0.5f, "the feature exponent is taken as a square root");
          const float feature = std::sqrt(std::max(edge, point) / std::sqrt(2.0f));
          const float flip = std::pow(colour, 1 - feature);
          mapRow[x] = maxInto ? std::max(mapRow[x], flip) : flip;
        }
      });
}

void CheckSameSize(const Image& a, const Image& b) {
  if (a.Width() != b.Width() || a.Height() != b.Height())
    throw std::invalid_argument("FLIP: images differ in size: " + std::to_string(a.Width()) + "x" +
                                std::to_string(a.Height()) + " vs " + std::to_string(b.Width()) + "x" +
                                std::to_string(b.Height()));
}

// Andersson et al.'s inverse of the tone curve at 'target' (the larger root of the
// quadratic t(x) = target for the rational ACES fit).
float InverseToneMap(float target, ToneMapper toneMapper) {
  if (toneMapper == ToneMapper::Clamp) return target;
  // t(x) = (A x^2 + B x) / (C x^2 + D x + E)  =>  (A - t C) x^2 + (B - t D) x - t E = 0.
  constexpr float A = 0.36f * 2.51f, B = 0.6f * 0.03f, C = 0.36f * 2.43f, D = 0.6f * 0.59f, E = 0.14f;
  const double a = A - target * C, b = B - target * D, c = -target * E;
  return float((-b + std::sqrt(b * b - 4 * a * c)) / (2 * a));
}

}  // namespace

float PixelsPerDegree(float distance, float resolutionX, float monitorWidth) {
  return distance * (resolutionX / monitorWidth) * (Pi / 180);
}

Image LdrFlip(const Image& test, const Image& reference, float pixelsPerDegree) {
  CheckSameSize(test, reference);
  Image map = Plane(test);
  ComputeFlip(test, reference, MakeKernels(pixelsPerDegree), 1.0f, ToneMapper::Clamp, map, false);
  return map;
}

float ToneMap(float value, ToneMapper toneMapper) {
  if (toneMapper == ToneMapper::Clamp) return Clamp(value, 0, 1);
  // Narkowicz 2015's fit of the ACES filmic curve, applied to 0.6 x (FLIP's convention).
  const float x = std::max(value, 0.0f) * 0.6f;
  return Clamp(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f), 0, 1);
}

ExposureRange HdrFlipExposureRange(const Image& reference, ToneMapper toneMapper) {
  std::vector<float> luminances(reference.PixelCount());
  for (int y = 0; y < reference.Height(); ++y)
    for (int x = 0; x < reference.Width(); ++x)
      luminances[size_t(y) * reference.Width() + x] = std::max(Luminance(reference.Rgb(x, y)), 0.0f);
  auto median = [](std::vector<float>& v) {
    const size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + mid, v.end());
    const float upper = v[mid];
    if (v.size() % 2) return upper;
    return 0.5f * (upper + *std::max_element(v.begin(), v.begin() + mid));
  };
  const float maxLuminance = luminances.empty() ? 0 : *std::max_element(luminances.begin(), luminances.end());
  if (!(maxLuminance > 0)) return {};
  float medianLuminance = median(luminances);
  if (!(medianLuminance > 0)) {
    std::erase_if(luminances, [](float l) { return !(l > 0); });
    medianLuminance = median(luminances);
  }
  const float x85 = InverseToneMap(0.85f, toneMapper);
  return {std::log2(x85 / maxLuminance), std::log2(x85 / medianLuminance)};
}

HdrFlipResult HdrFlip(const Image& test, const Image& reference, const HdrFlipOptions& options) {
  CheckSameSize(test, reference);
  HdrFlipResult result;
  const ExposureRange automatic = options.startExposure && options.stopExposure
                                      ? ExposureRange{}
                                      : HdrFlipExposureRange(reference, options.toneMapper);
  result.startExposure = options.startExposure.value_or(automatic.start);
  result.stopExposure = options.stopExposure.value_or(automatic.stop);
  if (!(result.startExposure <= result.stopExposure))
    throw std::invalid_argument("HDR-FLIP: the start exposure must not exceed the stop exposure");
  // The paper's count, less a little for float noise in stop - start; one for an empty range.
  result.exposures = options.exposures > 0 ? options.exposures
                     : result.stopExposure == result.startExposure
                         ? 1
                         : std::max(2, int(std::ceil(result.stopExposure - result.startExposure - 1e-4f)));
  const FlipKernels kernels = MakeKernels(options.pixelsPerDegree);
  result.map = Plane(test);
  const float step =
      result.exposures > 1 ? (result.stopExposure - result.startExposure) / float(result.exposures - 1) : 0.0f;
  for (int e = 0; e < result.exposures; ++e) {
    const float scale = std::exp2(result.startExposure + e * step);
    ComputeFlip(test, reference, kernels, scale, options.toneMapper, result.map, e > 0);
    if (step == 0) break;  // one exposure repeated: nothing more to learn
  }
  return result;
}

FlipStatistics PoolFlip(const Image& map, const PixelMask& mask) {
  if (!mask.empty() && mask.size() != map.PixelCount())
    throw std::invalid_argument("mask size differs from image size");
  std::vector<float> values;
  values.reserve(map.PixelCount());
  for (size_t i = 0; i < map.PixelCount(); ++i)
    if (mask.empty() || mask[i]) values.push_back(map.Data()[i]);
  FlipStatistics s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double total = 0;
  for (float v : values) total += v;
  s.mean = total / values.size();
  s.max = values.back();
  // Weighted percentile p: the smallest value below which (with it) lies more than
  // p of the total FLIP mass.
  auto weighted = [&](double p) {
    double running = 0;
    for (float v : values)
      if ((running += v) > p * total) return double(v);
    return double(values.back());
  };
  if (total > 0) {
    s.weightedQuartile1 = weighted(0.25);
    s.weightedMedian = weighted(0.5);
    s.weightedQuartile3 = weighted(0.75);
  }
  return s;
}

}  // namespace penumbra
