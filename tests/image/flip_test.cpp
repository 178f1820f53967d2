// FLIP (Andersson et al. 2020) and HDR-FLIP (Andersson et al. 2021). No published
// reference values on image pairs that can be shipped here were found, so the tests check
// the paper's definitions where they give a closed form (uniform fields: only the colour
// pipeline acts, the CSF filters keep a constant and the feature detectors see nothing),
// and the properties the definitions imply.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/test_support.h"
#include "penumbra/image/flip.h"

namespace penumbra {
namespace {

using test::Constant;

Image RandomImage(int w, int h, uint32_t seed, float scale = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, scale);
  Image img(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.SetRgb(x, y, {u(rng), u(rng), u(rng)});
  return img;
}

double MapMean(const Image& map) { return PoolFlip(map, {}).mean; }
double MapMax(const Image& map) { return PoolFlip(map, {}).max; }

// FLIP of two uniform fields of linear RGB a and b, written out from the paper (Sec. 4.1,
// Eqs. 4-5) independently of the library: CIELAB (D65), Hunt-adjusted chroma, HyAB,
// exponent 0.7, compression with cmax = the green-blue distance, pc = 0.4, pt = 0.95.
double UniformFieldFlip(Vec3f a, Vec3f b) {
  struct Lab {
    double L, A, B;
  };
  auto hunt = [](Vec3f rgb) {
    const double X = 0.4124564 * rgb.x + 0.3575761 * rgb.y + 0.1804375 * rgb.z;
    const double Y = 0.2126729 * rgb.x + 0.7151522 * rgb.y + 0.0721750 * rgb.z;
    const double Z = 0.0193339 * rgb.x + 0.1191920 * rgb.y + 0.9503041 * rgb.z;
    auto f = [](double t) { return t > 216.0 / 24389 ? std::cbrt(t) : (24389.0 / 27 * t + 16) / 116; };
    const double fx = f(X / 0.95047), fy = f(Y), fz = f(Z / 1.08883);
    const double L = 116 * fy - 16;
    return Lab{L, 0.01 * L * 500 * (fx - fy), 0.01 * L * 200 * (fy - fz)};
  };
  auto hyab = [](Lab p, Lab q) { return std::abs(p.L - q.L) + std::hypot(p.A - q.A, p.B - q.B); };
  const double cmax = std::pow(hyab(hunt({0, 1, 0}), hunt({0, 0, 1})), 0.7), pccmax = 0.4 * cmax;
  const double e = std::pow(hyab(hunt(a), hunt(b)), 0.7);
  return e < pccmax ? e * 0.95 / pccmax : 0.95 + (e - pccmax) / (cmax - pccmax) * 0.05;
}

TEST(Flip, PixelsPerDegreeOfThePapersMonitor) {
  EXPECT_NEAR(PixelsPerDegree(0.7f, 3840, 0.7f), 67.0206f, 1e-3f);
  EXPECT_NEAR(DefaultPixelsPerDegree, 67.0206f, 1e-3f);
}

TEST(Flip, IdenticalImagesGiveZero) {
  const Image a = RandomImage(40, 30, 1);
  const Image map = LdrFlip(a, a);
  ASSERT_EQ(map.Width(), 40);
  ASSERT_EQ(map.Height(), 30);
  EXPECT_EQ(MapMax(map), 0.0);
  const Image hdr = RandomImage(40, 30, 2, 50.0f);
  EXPECT_EQ(MapMax(HdrFlip(hdr, hdr).map), 0.0);
}

TEST(Flip, UniformFieldsMatchThePapersColourPipeline) {
  const Vec3f pairs[][2] = {
      {{0, 0, 0}, {1, 1, 1}},                       // black vs white: near the top of the scale
      {{0.2f, 0.2f, 0.2f}, {0.25f, 0.25f, 0.25f}},  // a small grey step: the linear part
      {{0.5f, 0.1f, 0.1f}, {0.1f, 0.5f, 0.1f}},     // red vs green
      {{0, 1, 0}, {0, 0, 1}},                       // green vs blue: cmax itself, FLIP = 1
  };
  for (const auto& p : pairs) {
    const double expected = UniformFieldFlip(p[0], p[1]);
    const Image map = LdrFlip(Constant(24, 20, p[0]), Constant(24, 20, p[1]));
    EXPECT_NEAR(map.At(0, 0, 0), expected, 2e-3) << "corner";
    EXPECT_NEAR(map.At(12, 10, 0), expected, 2e-3) << "centre";
    EXPECT_NEAR(MapMax(map) - PoolFlip(map, {}).mean, 0.0, 1e-5) << "uniform map";
  }
  EXPECT_NEAR(UniformFieldFlip({0, 0, 0}, {1, 1, 1}), 0.9674, 1e-3);  // worked by hand
  EXPECT_NEAR(UniformFieldFlip({0, 1, 0}, {0, 0, 1}), 1.0, 1e-9);
}

TEST(Flip, BlackVersusWhiteIsNearOne) {
  // A checkerboard of 32-pixel squares against its inverse. (Near the edges both images
  // blur to grey and have edges of the same magnitude there, so FLIP is low in a band
  // about the CSF's width: the finer the checkerboard, the lower the mean.)
  Image a(128, 128, 3), b(128, 128, 3);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const bool white = ((x / 32) + (y / 32)) % 2 == 0;
      a.SetRgb(x, y, Vec3f(white ? 1.0f : 0.0f));
      b.SetRgb(x, y, Vec3f(white ? 0.0f : 1.0f));
    }
  EXPECT_GT(MapMean(LdrFlip(a, b)), 0.9);
  EXPECT_GT(MapMean(LdrFlip(Constant(16, 16, Vec3f(0)), Constant(16, 16, Vec3f(1)))), 0.95);
}

TEST(Flip, ValuesLieInZeroOne) {
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const Image map = LdrFlip(RandomImage(33, 21, seed), RandomImage(33, 21, seed + 10));
    for (size_t i = 0; i < map.PixelCount(); ++i) {
      EXPECT_GE(map.Data()[i], 0.0f);
      EXPECT_LE(map.Data()[i], 1.0f);
    }
    const Image hdr = HdrFlip(RandomImage(33, 21, seed, 20), RandomImage(33, 21, seed + 10, 20)).map;
    for (size_t i = 0; i < hdr.PixelCount(); ++i) {
      EXPECT_GE(hdr.Data()[i], 0.0f);
      EXPECT_LE(hdr.Data()[i], 1.0f);
    }
  }
}

TEST(Flip, GrowsWithTheColourDifference) {
  Image reference(32, 32, 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) reference.SetRgb(x, y, {0.3f + 0.01f * x, 0.4f, 0.2f + 0.01f * y});
  double previous = 0;
  for (float d : {0.01f, 0.03f, 0.1f, 0.2f, 0.4f}) {
    Image test = reference;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) test.SetRgb(x, y, reference.Rgb(x, y) + Vec3f(d, 0, 0));
    const double mean = MapMean(LdrFlip(test, reference));
    EXPECT_GT(mean, previous) << "offset " << d;
    previous = mean;
  }
}

TEST(Flip, AnEdgeShiftCostsMoreThanASmallUniformOffset) {
  // A vertical grey edge; the candidate either moves it by 2 pixels or brightens all by 2%.
  auto edge = [](int at, float offset) {
    Image img(64, 32, 3);
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 64; ++x) img.SetRgb(x, y, Vec3f((x < at ? 0.1f : 0.6f) + offset));
    return img;
  };
  const Image reference = edge(32, 0);
  const double shifted = MapMax(LdrFlip(edge(34, 0), reference));
  const double brighter = MapMax(LdrFlip(edge(32, 0.02f * 0.6f), reference));
  EXPECT_GT(shifted, 0.5);
  EXPECT_LT(brighter, 0.2);
  EXPECT_GT(shifted, 3 * brighter);
}

TEST(Flip, FireflyIsSeen) {
  // One white pixel on grey: the point detector's difference raises the error above the
  // colour term, which the CSF filters blur away.
  const Image reference = Constant(31, 31, Vec3f(0.18f));
  Image test = reference;
  test.SetRgb(15, 15, Vec3f(1));
  const Image map = LdrFlip(test, reference);
  EXPECT_GT(map.At(15, 15, 0), 0.3f);
  EXPECT_LT(map.At(0, 0, 0), 1e-3f);  // far away nothing is seen
}

TEST(Flip, LdrFlipIsSymmetric) {
  // Both images pass through the same pipeline; the differences are absolute values.
  const Image a = RandomImage(29, 19, 4), b = RandomImage(29, 19, 5);
  const Image ab = LdrFlip(a, b), ba = LdrFlip(b, a);
  for (size_t i = 0; i < ab.PixelCount(); ++i) EXPECT_NEAR(ab.Data()[i], ba.Data()[i], 1e-6f);
}

TEST(Flip, HdrAtOneExposureWithoutToneCurveIsLdr) {
  const Image a = RandomImage(30, 20, 6), b = RandomImage(30, 20, 7);
  HdrFlipOptions options;
  options.toneMapper = ToneMapper::Clamp;
  options.startExposure = 0;
  options.stopExposure = 0;
  options.exposures = 1;
  const HdrFlipResult hdr = HdrFlip(a, b, options);
  const Image ldr = LdrFlip(a, b);
  EXPECT_EQ(hdr.exposures, 1);
  for (size_t i = 0; i < ldr.PixelCount(); ++i) EXPECT_FLOAT_EQ(hdr.map.Data()[i], ldr.Data()[i]);
}

TEST(Flip, HdrIsTheMaximumOverExposures) {
  const Image a = RandomImage(24, 16, 8, 4), b = RandomImage(24, 16, 9, 4);
  HdrFlipOptions options;
  options.startExposure = -2;
  options.stopExposure = 1;
  options.exposures = 4;
  const HdrFlipResult hdr = HdrFlip(a, b, options);
  Image expected(24, 16, 1);
  for (int e = -2; e <= 1; ++e) {
    Image ea = a, eb = b;
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 24; ++x)
        for (int c = 0; c < 3; ++c) {
          ea.At(x, y, c) = ToneMap(a.At(x, y, c) * std::exp2(float(e)), ToneMapper::Aces);
          eb.At(x, y, c) = ToneMap(b.At(x, y, c) * std::exp2(float(e)), ToneMapper::Aces);
        }
    const Image map = LdrFlip(ea, eb);
    for (size_t i = 0; i < map.PixelCount(); ++i) expected.Data()[i] = std::max(expected.Data()[i], map.Data()[i]);
  }
  for (size_t i = 0; i < expected.PixelCount(); ++i) EXPECT_NEAR(hdr.map.Data()[i], expected.Data()[i], 1e-6f);
}

TEST(Flip, AcesToneCurve) {
  EXPECT_EQ(ToneMap(0, ToneMapper::Aces), 0.0f);
  EXPECT_EQ(ToneMap(-1, ToneMapper::Aces), 0.0f);
  float previous = 0;
  for (float x = 0.01f; x < 1000; x *= 1.5f) {
    const float t = ToneMap(x, ToneMapper::Aces);
    EXPECT_GE(t, previous);
    EXPECT_LE(t, 1.0f);
    previous = t;
  }
  EXPECT_GT(previous, 0.99f);
  // Narkowicz's fit at 0.6 x: t(1) = (0.36*2.51 + 0.018) / (0.36*2.43 + 0.354 + 0.14).
  EXPECT_NEAR(ToneMap(1, ToneMapper::Aces), (0.36 * 2.51 + 0.018) / (0.36 * 2.43 + 0.354 + 0.14), 1e-6);
}

TEST(Flip, ExposureRangeFromTheReference) {
  // Luminance 1 everywhere but one pixel of 16: start = log2(x85 / 16), stop = log2(x85 / 1).
  Image reference = Constant(9, 9, Vec3f(1));
  reference.SetRgb(4, 4, Vec3f(16));
  const ExposureRange range = HdrFlipExposureRange(reference);
  const float x85 = std::exp2(range.stop);
  EXPECT_NEAR(ToneMap(x85, ToneMapper::Aces), 0.85f, 1e-5f);
  EXPECT_NEAR(range.stop - range.start, 4.0f, 1e-5f);
  const HdrFlipResult hdr = HdrFlip(reference, reference);
  EXPECT_EQ(hdr.exposures, 4);  // max(2, ceil(4))
  EXPECT_FLOAT_EQ(hdr.startExposure, range.start);
  // A mostly black reference: the median of the lit pixels.
  Image dark = Constant(9, 9, Vec3f(0));
  dark.SetRgb(0, 0, Vec3f(2));
  dark.SetRgb(1, 0, Vec3f(4));
  dark.SetRgb(2, 0, Vec3f(8));
  const ExposureRange darkRange = HdrFlipExposureRange(dark);
  EXPECT_NEAR(darkRange.stop - darkRange.start, 1.0f, 1e-5f);  // log2(8 / 4)
  const ExposureRange black = HdrFlipExposureRange(Constant(4, 4, Vec3f(0)));
  EXPECT_EQ(black.start, 0.0f);
  EXPECT_EQ(black.stop, 0.0f);
  EXPECT_EQ(HdrFlip(Constant(4, 4, Vec3f(0)), Constant(4, 4, Vec3f(0))).exposures, 1);
}

TEST(Flip, PoolingMeanAndWeightedPercentiles) {
  Image map(4, 1, 1);
  const float values[] = {0.4f, 0.1f, 0.3f, 0.2f};
  for (int i = 0; i < 4; ++i) map.Data()[i] = values[i];
  const FlipStatistics s = PoolFlip(map, {});
  EXPECT_NEAR(s.mean, 0.25, 1e-7);
  EXPECT_FLOAT_EQ(s.max, 0.4f);
  // Sorted 0.1 0.2 0.3 0.4, total 1: cumulative 0.1 0.3 0.6 1.0.
  EXPECT_FLOAT_EQ(s.weightedQuartile1, 0.2f);
  EXPECT_FLOAT_EQ(s.weightedMedian, 0.3f);
  EXPECT_FLOAT_EQ(s.weightedQuartile3, 0.4f);
  const FlipStatistics masked = PoolFlip(map, {1, 0, 0, 1});
  EXPECT_NEAR(masked.mean, 0.3, 1e-7);
}

TEST(Flip, DifferentSizesThrow) { EXPECT_THROW(LdrFlip(Image(4, 4, 3), Image(4, 5, 3)), std::invalid_argument); }

}  // namespace
}  // namespace penumbra
