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

// The direct accessor returns what the sequence of Get2D calls returns, and both still give the
// values they gave before the accessor existed (the reference renderer's images must not change).
TEST(PixelSampler, DirectAccessMatchesTheSequenceAndPinnedValues) {
  for (uint64_t pixel = 0; pixel < 50; ++pixel)
    for (uint32_t index : {0u, 1u, 7u, 1000u, 0xfffffffeu}) {
      PixelSampler s(HashKey(2, pixel, 0), index);
      for (uint64_t d = 0; d < 6; ++d) {
        const Vec2f u = s.Get2D(), v = PixelSampler::Sample2D(HashKey(2, pixel, 0), index, d);
        ASSERT_EQ(u.x, v.x);
        ASSERT_EQ(u.y, v.y);
        ASSERT_EQ(PixelSampler::Sample1D(HashKey(2, pixel, 0), index, d), u.x);
      }
    }
  struct Pinned {
    uint64_t pixel;
    uint32_t index;
    int dimension;
    float x, y;
  };
  // PixelSampler(HashKey(3, pixel, 0), index): the (dimension + 1)-th Get2D().
  const Pinned pinned[] = {
      {0ull, 0u, 0, 0x1.1397cp-5f, 0x1.912bb8p-3f},       {0ull, 1u, 1, 0x1.53ba4p-1f, 0x1.08316p-4f},
      {0ull, 5u, 2, 0x1.74f76p-1f, 0x1.08ef8p-4f},        {7ull, 0u, 0, 0x1.cd62bp-1f, 0x1.5ab6d8p-2f},
      {7ull, 1u, 1, 0x1.d8bbfcp-2f, 0x1.8bb292p-1f},      {7ull, 5u, 2, 0x1.209fdp-1f, 0x1.d6ab92p-1f},
      {123456ull, 0u, 0, 0x1.12cefcp-2f, 0x1.faa4a6p-1f}, {123456ull, 1u, 1, 0x1.bc4dccp-1f, 0x1.6ef97ap-1f},
      {123456ull, 5u, 2, 0x1.876p-11f, 0x1.cc70e6p-1f},
  };
  for (const Pinned& p : pinned) {
    PixelSampler s(HashKey(3, p.pixel, 0), p.index);
    Vec2f u;
    for (int d = 0; d <= p.dimension; ++d) u = s.Get2D();
    EXPECT_EQ(u.x, p.x) << p.pixel << " " << p.index << " " << p.dimension;
    EXPECT_EQ(u.y, p.y) << p.pixel << " " << p.index << " " << p.dimension;
  }
}

}  // namespace
}  // namespace penumbra
