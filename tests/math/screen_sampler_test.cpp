// The screen-space sampler: values in [0, 1), uniform over pixels and over seeds, nets within a
// pixel, blue-noise error across pixels, and decorrelated streams and dimensions.

#include "penumbra/math/screen_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "penumbra/math/power_spectrum.h"
#include "penumbra/math/rng.h"

namespace penumbra {
namespace {

constexpr SamplerKind AllKinds[] = {SamplerKind::BlueNoise, SamplerKind::Sobol, SamplerKind::White};

// Chi-square statistic of counts against a uniform expectation.
double Chi2Uniform(const std::vector<int>& count, double total) {
  const double expected = total / double(count.size());
  double chi2 = 0;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  return chi2;
}
// The 0.999 quantile of chi-square with 255 degrees of freedom is about 330.
constexpr double Chi2Bound255 = 330;

int Cell16x16(Vec2f u) { return int(u.y * 16) * 16 + int(u.x * 16); }

TEST(ScreenSampler, ParsesAndFormatsKinds) {
  for (SamplerKind kind : AllKinds) EXPECT_EQ(ParseSamplerKind(SamplerKindName(kind)), kind);
  EXPECT_STREQ(SamplerKindName(SamplerKind::BlueNoise), "blue-noise");
  EXPECT_EQ(ParseSamplerKind("sobol"), SamplerKind::Sobol);
  EXPECT_EQ(ParseSamplerKind("white"), SamplerKind::White);
  for (const char* bad : {"", "blue", "Sobol", "blue_noise"})
    EXPECT_THROW(ParseSamplerKind(bad), std::invalid_argument);
}

TEST(ScreenSampler, ValuesLieInTheUnitSquareAndGet1DIsTheFirstCoordinate) {
  Rng rng(4);
  for (SamplerKind kind : AllKinds) {
    const ScreenSampler sampler(kind, 77);
    for (int i = 0; i < 20000; ++i) {
      const int x = int(rng.NextU32() % 5000) - 1000, y = int(rng.NextU32() % 5000) - 1000;
      const uint32_t stream = rng.NextU32() % 64, sample = rng.NextU32(), dimension = rng.NextU32() % 16;
      const Vec2f u = sampler.Get2D(x, y, stream, sample, dimension);
      ASSERT_GE(u.x, 0.0f);
      ASSERT_LT(u.x, 1.0f);
      ASSERT_GE(u.y, 0.0f);
      ASSERT_LT(u.y, 1.0f);
      ASSERT_EQ(sampler.Get1D(x, y, stream, sample, dimension), u.x);
    }
  }
}

// The batch calls give the per-pixel calls' values, bit for bit, for every kind.
TEST(ScreenSampler, BatchCallsMatchPerPixelCalls) {
  std::vector<int> xs, ys;
  for (int y = -3; y < 40; y += 3)
    for (int x = 5; x < 70; x += 7) {
      xs.push_back(x);
      ys.push_back(y * 11);
    }
  for (SamplerKind kind : {SamplerKind::BlueNoise, SamplerKind::Sobol, SamplerKind::White}) {
    const ScreenSampler sampler(kind, 17);
    for (uint32_t sample : {0u, 1u, 6u, 1000u})
      for (uint32_t dimension : {0u, 1u, 3u}) {
        std::vector<float> a(xs.size()), b(xs.size()), c(xs.size());
        sampler.Get2D(xs.data(), ys.data(), xs.size(), 5, sample, dimension, a.data(), b.data());
        sampler.Get1D(xs.data(), ys.data(), xs.size(), 5, sample, dimension, c.data());
        for (size_t i = 0; i < xs.size(); ++i) {
          const Vec2f u = sampler.Get2D(xs[i], ys[i], 5, sample, dimension);
          ASSERT_EQ(a[i], u.x) << SamplerKindName(kind) << " pixel " << i;
          ASSERT_EQ(b[i], u.y) << SamplerKindName(kind) << " pixel " << i;
          ASSERT_EQ(c[i], sampler.Get1D(xs[i], ys[i], 5, sample, dimension)) << SamplerKindName(kind) << " pixel " << i;
        }
      }
  }
}

TEST(ScreenSampler, IsDeterministicAndSeeded) {
  for (SamplerKind kind : AllKinds) {
    const ScreenSampler a(kind, 5), b(kind, 5), c(kind, 6);
    int same = 0;
    for (int i = 0; i < 100; ++i) {
      const Vec2f u = a.Get2D(i, 2 * i, 1, 3, 2), v = b.Get2D(i, 2 * i, 1, 3, 2), w = c.Get2D(i, 2 * i, 1, 3, 2);
      EXPECT_EQ(u.x, v.x);
      EXPECT_EQ(u.y, v.y);
      same += u.x == w.x;
    }
    EXPECT_LT(same, 5) << SamplerKindName(kind);
  }
}

// Over the pixels of a 128 x 128 window (one period of the blue-noise texture: a larger one
// would count repeated values), one sample of a dimension pair is uniform: a 16 x 16
// chi-square test, for several samples, streams and dimensions.
TEST(ScreenSampler, UniformOverPixels) {
  for (SamplerKind kind : AllKinds) {
    const ScreenSampler sampler(kind, 3);
    for (uint32_t sample : {0u, 5u})
      for (uint32_t stream : {0u, 9u})
        for (uint32_t dimension : {0u, 3u}) {
          std::vector<int> count(256, 0);
          for (int y = -40; y < 88; ++y)
            for (int x = 3; x < 131; ++x) ++count[Cell16x16(sampler.Get2D(x, y, stream, sample, dimension))];
          EXPECT_LT(Chi2Uniform(count, 128 * 128), Chi2Bound255)
              << SamplerKindName(kind) << " sample " << sample << " stream " << stream << " dimension " << dimension;
        }
  }
}

// At one pixel, over seeds, every sample is uniform (what keeps estimators unbiased).
TEST(ScreenSampler, UniformOverSeedsAtOnePixel) {
  for (SamplerKind kind : AllKinds)
    for (uint32_t sample : {0u, 3u}) {
      std::vector<int> count(256, 0);
      for (uint64_t seed = 0; seed < 65536; ++seed)
        ++count[Cell16x16(ScreenSampler(kind, seed).Get2D(17, 5, 1, sample, 2))];
      EXPECT_LT(Chi2Uniform(count, 65536), Chi2Bound255) << SamplerKindName(kind) << " sample " << sample;
    }
}

// The first 2^k samples of a pixel put one point in every elementary interval of area 2^-k:
// a (0,k,2)-net, in every dimension pair (Sobol and BlueNoise).
TEST(ScreenSampler, FirstPowerOfTwoSamplesOfAPixelFormNets) {
  for (SamplerKind kind : {SamplerKind::BlueNoise, SamplerKind::Sobol}) {
    const ScreenSampler sampler(kind, 12);
    for (int pixel = 0; pixel < 6; ++pixel)
      for (uint32_t stream : {0u, 4u})
        for (uint32_t dimension : {0u, 1u, 5u})
          for (int k : {2, 4, 6}) {
            const int n = 1 << k;
            for (int xBits = 0; xBits <= k; ++xBits) {
              const int nx = 1 << xBits, ny = n / nx;
              std::vector<int> count(n, 0);
              for (int i = 0; i < n; ++i) {
                const Vec2f u = sampler.Get2D(31 * pixel, 7 * pixel + 2, stream, uint32_t(i), dimension);
                ++count[int(u.y * ny) * nx + int(u.x * nx)];
              }
              for (int c : count)
                ASSERT_EQ(c, 1) << SamplerKindName(kind) << " pixel " << pixel << " k " << k << " x bits " << xBits;
            }
          }
  }
}

// Across pixels, values of different streams, dimensions and seeds are uncorrelated
// (Pearson correlation over 128 x 128 pixels, one period of the blue-noise texture; standard
// deviation 1/128 for independent values).
TEST(ScreenSampler, StreamsDimensionsAndSeedsAreDecorrelated) {
  constexpr int size = 128;
  auto image = [&](const ScreenSampler& sampler, uint32_t stream, uint32_t dimension, bool second) {
    std::vector<double> v(size * size);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const Vec2f u = sampler.Get2D(x, y, stream, 0, dimension);
        v[y * size + x] = second ? u.y : u.x;
      }
    return v;
  };
  auto correlation = [](const std::vector<double>& a, const std::vector<double>& b) {
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      sab += (a[i] - 0.5) * (b[i] - 0.5);
      saa += (a[i] - 0.5) * (a[i] - 0.5);
      sbb += (b[i] - 0.5) * (b[i] - 0.5);
    }
    return sab / std::sqrt(saa * sbb);
  };
  for (SamplerKind kind : AllKinds) {
    const ScreenSampler sampler(kind, 1), other(kind, 2);
    const std::vector<double> base = image(sampler, 0, 0, false);
    const double bound = 4.0 / size;
    EXPECT_LT(std::abs(correlation(base, image(sampler, 0, 0, true))), bound) << SamplerKindName(kind) << " x, y";
    for (uint32_t stream : {1u, 2u, 7u})
      EXPECT_LT(std::abs(correlation(base, image(sampler, stream, 0, false))), bound)
          << SamplerKindName(kind) << " stream " << stream;
    for (uint32_t dimension : {1u, 2u})
      EXPECT_LT(std::abs(correlation(base, image(sampler, 0, dimension, false))), bound)
          << SamplerKindName(kind) << " dimension " << dimension;
    EXPECT_LT(std::abs(correlation(base, image(other, 0, 0, false))), bound) << SamplerKindName(kind) << " seed";
  }
}

// ---- Screen-space error ----

constexpr int ScreenSize = 128;

// The per-pixel estimate of an integrand over [0, 1)^2 (it may draw a 1-D value from another
// dimension pair through the sampler) with spp samples, over a 128 x 128 screen.
using Integrand = std::function<double(const ScreenSampler&, int x, int y, uint32_t sample)>;
std::vector<double> EstimateImage(const ScreenSampler& sampler, const Integrand& f, int spp) {
  std::vector<double> image(ScreenSize * ScreenSize);
  for (int y = 0; y < ScreenSize; ++y)
    for (int x = 0; x < ScreenSize; ++x) {
      double sum = 0;
      for (int s = 0; s < spp; ++s) sum += f(sampler, x, y, uint32_t(s));
      image[y * ScreenSize + x] = sum / spp;
    }
  return image;
}

struct ErrorPower {
  double low = 0;    // mean power of the error image at radii below 16 (ScreenSize / 8)
  double total = 0;  // its variance: the per-pixel MSE around the screen's mean
};
// Summed over seeds (the integrand's parameters change with the seed too).
ErrorPower MeasureErrorPower(SamplerKind kind, const std::function<Integrand(uint64_t seed)>& integrand, int spp,
                             int seeds = 16) {
  ErrorPower sum;
  for (int seed = 0; seed < seeds; ++seed) {
    const ScreenSampler sampler(kind, uint64_t(seed) + 100);
    const std::vector<double> power =
        PowerSpectrum(EstimateImage(sampler, integrand(uint64_t(seed)), spp), ScreenSize, ScreenSize);
    sum.low += LowFrequencyPower(power, ScreenSize, ScreenSize / 8.0);
    sum.total += LowFrequencyPower(power, ScreenSize, 1e9);
  }
  return sum;
}

// Test integrands, from dimension pair 1 of stream 3 (as for a light's sample): the indicator
// of a half-plane through a random point at a random angle, of a disk, and a 1-D step.
Integrand HalfPlane(uint64_t seed) {
  Rng rng(seed, 21);
  const float angle = rng.Uniform() * TwoPi, cx = rng.Uniform(), cy = rng.Uniform();
  const float nx = std::cos(angle), ny = std::sin(angle);
  return [=](const ScreenSampler& s, int x, int y, uint32_t i) {
    const Vec2f u = s.Get2D(x, y, 3, i, 1);
    return nx * (u.x - cx) + ny * (u.y - cy) > 0 ? 1.0 : 0.0;
  };
}
Integrand Disk(uint64_t seed) {
  Rng rng(seed, 22);
  const float cx = 0.2f + 0.6f * rng.Uniform(), cy = 0.2f + 0.6f * rng.Uniform();
  return [=](const ScreenSampler& s, int x, int y, uint32_t i) {
    const Vec2f u = s.Get2D(x, y, 3, i, 1);
    return Sqr(u.x - cx) + Sqr(u.y - cy) < 0.09f ? 1.0 : 0.0;
  };
}
Integrand Step1D(uint64_t seed) {
  Rng rng(seed, 23);
  const float t = 0.1f + 0.8f * rng.Uniform();
  return [=](const ScreenSampler& s, int x, int y, uint32_t i) { return s.Get1D(x, y, 3, i, 0) < t ? 1.0 : 0.0; };
}

// At 1 spp the blue-noise sampler's error has far less low-frequency power than white noise's
// (measured over 16 seeds, low-frequency power relative to White: half-plane 0.38, disk 0.47,
// 1-D step 0.09), at the same per-pixel error; the per-pixel Sobol sampler is white across
// pixels.
TEST(ScreenSampler, BlueNoiseErrorHasLittleLowFrequencyPowerAtOneSample) {
  struct Case {
    const char* name;
    Integrand (*integrand)(uint64_t);
    double maxLowRatio;
  };
  for (const Case& c : {Case{"half-plane", HalfPlane, 0.5}, Case{"disk", Disk, 0.6}, Case{"1-D step", Step1D, 0.15}}) {
    const ErrorPower white = MeasureErrorPower(SamplerKind::White, c.integrand, 1);
    const ErrorPower blue = MeasureErrorPower(SamplerKind::BlueNoise, c.integrand, 1);
    const ErrorPower sobol = MeasureErrorPower(SamplerKind::Sobol, c.integrand, 1);
    RecordProperty(std::string(c.name) + "_low_blue_over_white", std::to_string(blue.low / white.low));
    EXPECT_LT(blue.low / white.low, c.maxLowRatio) << c.name;
    EXPECT_NEAR(blue.total / white.total, 1.0, 0.1) << c.name;
    EXPECT_NEAR(sobol.low / white.low, 1.0, 0.2) << c.name;
  }
}

// At 4 spp both stratified samplers have far less error than White, BlueNoise as little per
// pixel as Sobol (its digital shift keeps the nets) and less at low frequencies (measured,
// BlueNoise over Sobol: per-pixel 0.97 and 1.02, low frequencies 0.90 and 0.84 for the
// half-plane and the disk).
TEST(ScreenSampler, BlueNoiseKeepsSobolsStratificationAtFourSamples) {
  for (auto integrand : {HalfPlane, Disk}) {
    const std::string name = integrand == HalfPlane ? "half-plane" : "disk";
    const ErrorPower white = MeasureErrorPower(SamplerKind::White, integrand, 4);
    const ErrorPower blue = MeasureErrorPower(SamplerKind::BlueNoise, integrand, 4);
    const ErrorPower sobol = MeasureErrorPower(SamplerKind::Sobol, integrand, 4);
    RecordProperty(name + "_blue_over_sobol",
                   std::to_string(blue.total / sobol.total) + " " + std::to_string(blue.low / sobol.low));
    EXPECT_LT(sobol.total / white.total, 0.6) << name;
    EXPECT_LT(blue.total / sobol.total, 1.1) << name;
    EXPECT_LT(blue.low / sobol.low, 1.0) << name;
  }
}

}  // namespace
}  // namespace penumbra
