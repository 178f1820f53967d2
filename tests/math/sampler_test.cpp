// The per-pixel Owen-scrambled Sobol sampler: stratification and uniformity.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "penumbra/math/sampler.h"

namespace penumbra {
namespace {

TEST(PixelSampler, SobolTableMatchesBitByBitDefinition) {
  Rng rng(5);
  for (int i = 0; i < 10000; ++i) {
    const uint32_t index = rng.NextU32();
    ASSERT_EQ(SobolSecondDimension(index), SobolSecondDimensionSlow(index)) << index;
  }
  EXPECT_EQ(SobolSecondDimension(0), 0u);
  EXPECT_EQ(SobolSecondDimension(1), 1u << 31);
}

TEST(PixelSampler, ScramblesArePermutationsOfTheLowBits) {
  // An Owen scramble maps the 2^k points with the same top bits onto 2^k distinct values.
  for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
    std::vector<bool> seen(256, false);
    for (uint32_t i = 0; i < 256; ++i) {
      const uint32_t v = NestedUniformScramble(i << 24, seed) >> 24;
      EXPECT_FALSE(seen[v]);
      seen[v] = true;
    }
  }
}

// The first 2^k samples of a pixel, in every dimension pair, put exactly one point in
// each elementary interval of area 2^-k: a (0,k,2)-net.
TEST(PixelSampler, FirstPowerOfTwoSamplesFormNets) {
  for (uint64_t pixel = 0; pixel < 20; ++pixel) {
    for (int k : {2, 4, 6}) {
      const int n = 1 << k;
      std::vector<Vec2f> pts[3];
      for (int i = 0; i < n; ++i) {
        PixelSampler s(HashKey(9, pixel, 0), uint32_t(i));
        for (auto& p : pts) p.push_back(s.Get2D());
      }
      for (const auto& p : pts)
        for (int xBits = 0; xBits <= k; ++xBits) {
          const int nx = 1 << xBits, ny = n / nx;
          std::vector<int> count(n, 0);
          for (const Vec2f& q : p) ++count[int(q.y * ny) * nx + int(q.x * nx)];
          for (int c : count) ASSERT_EQ(c, 1) << "pixel " << pixel << " k " << k << " x bits " << xBits;
        }
    }
  }
}

// Across pixels, one sample is uniform in each pair and independent between pairs:
// a chi-square test on a 16x16 grid of (pair 0 x, pair 1 x) and the moments of both.
TEST(PixelSampler, SamplesAreUniformAndIndependentAcrossDimensions) {
  constexpr int grid = 16, pixels = 256 * 200;
  std::vector<int> count(grid * grid, 0);
  double sum = 0, sumProduct = 0;
  for (int p = 0; p < pixels; ++p) {
    PixelSampler s(HashKey(3, uint64_t(p), 0), 5);
    const Vec2f a = s.Get2D(), b = s.Get2D();
    ++count[int(a.x * grid) * grid + int(b.x * grid)];
    sum += a.y;
    sumProduct += a.x * b.y;
  }
  double chi2 = 0;
  const double expected = double(pixels) / (grid * grid);
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  // 255 degrees of freedom: the 0.999 quantile is about 330.
  EXPECT_LT(chi2, 330);
  EXPECT_NEAR(sum / pixels, 0.5, 4 * std::sqrt(1.0 / 12 / pixels));
  EXPECT_NEAR(sumProduct / pixels, 0.25, 4 * std::sqrt(7.0 / 144 / pixels));
}

}  // namespace
}  // namespace penumbra
