// The blue-noise texture: void-and-cluster arrays are permutations, tile, have blue spectra,
// are independent across channels, and the committed data is what the generator makes.

#include "penumbra/math/blue_noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "penumbra/math/power_spectrum.h"
#include "penumbra/math/rng.h"

namespace penumbra {
namespace {

std::vector<double> ChannelImage(const BlueNoiseTexture& texture, int channel, int x0 = 0, int y0 = 0) {
  const int s = texture.Size();
  std::vector<double> image(size_t(s) * s);
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x) image[size_t(y) * s + x] = texture.Value(x0 + x, y0 + y, channel);
  return image;
}

// A white-noise image of the same values: a seeded random permutation of the ranks.
std::vector<double> WhitePermutation(int size, uint64_t seed) {
  std::vector<double> image(size_t(size) * size);
  for (size_t i = 0; i < image.size(); ++i) image[i] = (double(i) + 0.5) / double(image.size());
  Rng rng(seed);
  for (size_t i = image.size() - 1; i > 0; --i) std::swap(image[i], image[rng.NextU32() % uint32_t(i + 1)]);
  return image;
}

bool IsPermutation(const std::vector<uint32_t>& ranks) {
  std::vector<bool> seen(ranks.size(), false);
  for (uint32_t r : ranks) {
    if (r >= ranks.size() || seen[r]) return false;
    seen[r] = true;
  }
  return true;
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= double(a.size());
  mb /= double(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(BlueNoisePowerSpectrum, ParsevalAndWhiteNoiseLevel) {
  // Mean power over all frequencies = variance; white noise has about that level everywhere.
  const std::vector<double> white = WhitePermutation(64, 3);
  const std::vector<double> power = PowerSpectrum(white, 64, 64);
  double mean = 0;
  for (double p : power) mean += p;
  EXPECT_NEAR(mean / double(power.size()), (1.0 - 1.0 / (64.0 * 64 * 64 * 64)) / 12, 1e-9);
  EXPECT_EQ(power[0], 0.0);
  EXPECT_NEAR(RelativeLowFrequencyPower(power, 64, 8), 1.0, 0.25);
  // A pure cosine of 5 cycles along x puts all its power at (+-5, 0).
  std::vector<double> wave(64 * 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) wave[y * 64 + x] = std::cos(2 * 3.14159265358979 * 5 * x / 64);
  const std::vector<double> wavePower = PowerSpectrum(wave, 64, 64);
  EXPECT_NEAR(wavePower[5], 64 * 64 / 4.0, 1e-6);
  EXPECT_NEAR(wavePower[64 - 5], 64 * 64 / 4.0, 1e-6);
  const std::vector<double> radial = RadialAverage(wavePower, 64);
  EXPECT_NEAR(radial[4], 0.0, 1e-9);
  EXPECT_GT(radial[5], 0.0);
}

// The FFT (power-of-two sizes) and the direct sums (other sizes) against a plain 2-D DFT.
TEST(BlueNoisePowerSpectrum, MatchesTheDefinition) {
  constexpr int w = 8, h = 12;
  Rng rng(8);
  std::vector<double> image(w * h);
  double mean = 0;
  for (double& v : image) mean += (v = rng.Uniform()) / (w * h);
  const std::vector<double> power = PowerSpectrum(image, w, h);
  for (int fy = 0; fy < h; ++fy)
    for (int fx = 0; fx < w; ++fx) {
      double re = 0, im = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const double phase = -2 * 3.14159265358979323846 * (double(fx * x) / w + double(fy * y) / h);
          re += (image[y * w + x] - mean) * std::cos(phase);
          im += (image[y * w + x] - mean) * std::sin(phase);
        }
      EXPECT_NEAR(power[fy * w + fx], (re * re + im * im) / (w * h), 1e-12) << fx << " " << fy;
    }
}

TEST(BlueNoiseTexture, BuiltinChannelsArePermutations) {
  const BlueNoiseTexture& texture = BlueNoiseTexture::Builtin();
  EXPECT_EQ(texture.Size(), 128);
  EXPECT_EQ(texture.Channels(), 4);
  for (int c = 0; c < texture.Channels(); ++c) EXPECT_TRUE(IsPermutation(texture.ChannelRanks(c))) << c;
  // A texture that is not a permutation is refused.
  std::vector<uint16_t> ranks(16 * 16);
  for (size_t i = 0; i < ranks.size(); ++i) ranks[i] = uint16_t(i);
  ranks[7] = 8;
  EXPECT_THROW(BlueNoiseTexture(16, 1, ranks), std::invalid_argument);
}

TEST(BlueNoiseTexture, ValuesAreCentredInTheirStrataAndWrap) {
  const BlueNoiseTexture& texture = BlueNoiseTexture::Builtin();
  const int s = texture.Size();
  for (int c = 0; c < texture.Channels(); ++c)
    for (int y = 0; y < s; y += 7)
      for (int x = 0; x < s; x += 5) {
        const float v = texture.Value(x, y, c);
        ASSERT_EQ(v, (float(texture.Rank(x, y, c)) + 0.5f) / float(s * s));
        ASSERT_EQ(double(texture.FixedPointValue(x, y, c)) * 0x1p-32, double(v));
        ASSERT_EQ(texture.Value(x + s, y - s, c), v);
        ASSERT_EQ(texture.Value(x - 3 * s, y + 5 * s, c), v);
      }
}

// The builtin channels at low frequencies (radius < S/8) hold a tiny fraction of white noise's
// power (measured: 0.0003 to 0.0004; white noise: 1), and are flat at high frequencies
// (measured: the radial average over the band [3S/8, S/2] is 1.4 to 1.6 times white's level).
TEST(BlueNoiseTexture, BuiltinSpectraAreBlue) {
  const BlueNoiseTexture& texture = BlueNoiseTexture::Builtin();
  const int s = texture.Size();
  const double whiteLow = RelativeLowFrequencyPower(PowerSpectrum(WhitePermutation(s, 11), s, s), s, s / 8.0);
  EXPECT_GT(whiteLow, 0.8);
  EXPECT_LT(whiteLow, 1.2);
  for (int c = 0; c < texture.Channels(); ++c) {
    const std::vector<double> power = PowerSpectrum(ChannelImage(texture, c), s, s);
    const double low = RelativeLowFrequencyPower(power, s, s / 8.0);
    RecordProperty("low_" + std::to_string(c), std::to_string(low));
    EXPECT_LT(low, 0.003) << "channel " << c;
    EXPECT_LT(low, whiteLow / 300) << "channel " << c;
    // Flat at high frequencies: bands of 4 radii between 3S/8 and S/2 agree within 30 %.
    const std::vector<double> radial = RadialAverage(power, s);
    const double whiteLevel = LowFrequencyPower(power, s, 1e9);
    std::vector<double> bands;
    for (int k = 3 * s / 8; k + 4 <= s / 2 + 1; k += 4) {
      double band = 0;
      for (int j = k; j < k + 4; ++j) band += radial[j] / whiteLevel / 4;
      bands.push_back(band);
    }
    const auto [lo, hi] = std::minmax_element(bands.begin(), bands.end());
    EXPECT_GT(*lo, 1.0) << "channel " << c;
    EXPECT_LT(*hi / *lo, 1.3) << "channel " << c;
  }
}

// Every threshold of a dither array is a blue-noise dot pattern, not only the full ranking:
// the dots of rank < t have little power below a radius that grows with their density
// (measured, relative to white dots' level 1: 0.047 for 1/16 of the texels below radius S/16,
// 0.025 for 1/4 and 0.020 for 1/2 below S/8).
TEST(BlueNoiseTexture, ThresholdPatternsAreBlue) {
  const BlueNoiseTexture& texture = BlueNoiseTexture::Builtin();
  const int s = texture.Size();
  for (int level : {16, 4, 2}) {
    std::vector<double> dots(size_t(s) * s);
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) dots[size_t(y) * s + x] = texture.Rank(x, y, 0) < uint32_t(s * s / level) ? 1 : 0;
    const double maxRadius = level == 16 ? s / 16.0 : s / 8.0;
    const double low = RelativeLowFrequencyPower(PowerSpectrum(dots, s, s), s, maxRadius);
    RecordProperty("threshold_1_" + std::to_string(level), std::to_string(low));
    EXPECT_LT(low, level == 16 ? 0.08 : 0.04) << "1/" << level;
  }
}

// Tileable: across the seams (x = S-1 to x = 0, and y) neighbours differ as much as inside,
// and the sparse dots of rank < S^2/16 keep their spacing across the seams.
TEST(BlueNoiseTexture, TilesWithoutSeams) {
  const BlueNoiseTexture& texture = BlueNoiseTexture::Builtin();
  const int s = texture.Size();
  for (int c = 0; c < texture.Channels(); ++c) {
    double inside = 0, seam = 0;
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) {
        const double d = std::abs(texture.Value(x + 1, y, c) - texture.Value(x, y, c)) +
                         std::abs(texture.Value(y, x + 1, c) - texture.Value(y, x, c));
        (x == s - 1 ? seam : inside) += d / 2;
      }
    inside /= double(s) * (s - 1);
    seam /= s;
    EXPECT_GT(inside, 0.4) << "channel " << c;  // white noise: 1/3
    EXPECT_NEAR(seam, inside, 0.05) << "channel " << c;
    // The smallest distance between sparse dots, inside and across the seams.
    std::vector<std::pair<int, int>> dots;
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x)
        if (texture.Rank(x, y, c) < uint32_t(s * s / 16)) dots.push_back({x, y});
    int minInside = 1 << 30, minAcross = 1 << 30;
    for (size_t i = 0; i < dots.size(); ++i)
      for (size_t j = i + 1; j < dots.size(); ++j) {
        const int dx = std::abs(dots[i].first - dots[j].first), dy = std::abs(dots[i].second - dots[j].second);
        const int tx = std::min(dx, s - dx), ty = std::min(dy, s - dy);
        int& best = (tx != dx || ty != dy) ? minAcross : minInside;
        best = std::min(best, tx * tx + ty * ty);
      }
    RecordProperty("min_distance_squared", std::to_string(minInside) + " " + std::to_string(minAcross));
    EXPECT_GE(minInside, 5) << "channel " << c;  // white dots at this density: 1 (touching)
    EXPECT_GE(minAcross, minInside - 1) << "channel " << c;
  }
}

TEST(BlueNoiseTexture, ChannelsAreDecorrelated) {
  const BlueNoiseTexture& texture = BlueNoiseTexture::Builtin();
  const int s = texture.Size();
  // Pearson correlation of n independent uniform pairs: standard deviation 1 / sqrt(n).
  const double bound = 4 / double(s);
  for (int a = 0; a < texture.Channels(); ++a)
    for (int b = a + 1; b < texture.Channels(); ++b) {
      EXPECT_LT(std::abs(Correlation(ChannelImage(texture, a), ChannelImage(texture, b))), bound) << a << " " << b;
      // And with the other channel shifted, as the screen sampler reads it.
      EXPECT_LT(std::abs(Correlation(ChannelImage(texture, a), ChannelImage(texture, b, 37, 91))), bound);
    }
  // A channel and itself shifted by more than the filter's reach.
  EXPECT_LT(std::abs(Correlation(ChannelImage(texture, 0), ChannelImage(texture, 0, 21, 70))), bound);
}

TEST(BlueNoiseGeneration, IsDeterministicAndSeeded) {
  VoidAndClusterOptions options;
  options.size = 32;
  const std::vector<uint32_t> a = GenerateVoidAndCluster(options), b = GenerateVoidAndCluster(options);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(IsPermutation(a));
  options.seed = 2;
  EXPECT_NE(GenerateVoidAndCluster(options), a);
  for (int size : {0, 3, 24, 512}) {
    options.size = size;
    EXPECT_THROW(GenerateVoidAndCluster(options), std::invalid_argument) << size;
  }
}

TEST(BlueNoiseGeneration, SmallArraysArePermutationsAndBlue) {
  for (int size : {4, 16, 64}) {
    VoidAndClusterOptions options;
    options.size = size;
    const std::vector<uint32_t> ranks = GenerateVoidAndCluster(options);
    ASSERT_TRUE(IsPermutation(ranks)) << size;
    if (size < 16) continue;
    std::vector<double> image(ranks.begin(), ranks.end());
    EXPECT_LT(RelativeLowFrequencyPower(PowerSpectrum(image, size, size), size, size / 8.0), 0.01) << size;
  }
}

// The committed data is what the generator makes from the options recorded with it (two of
// the channels, to keep the test short; each takes about 0.2 s).
TEST(BlueNoiseGeneration, CommittedDataMatchesAFreshGeneration) {
  const BlueNoiseTexture& texture = BlueNoiseTexture::Builtin();
  const VoidAndClusterOptions options = BlueNoiseTexture::BuiltinOptions();
  EXPECT_EQ(options.size, texture.Size());
  for (int c : {0, texture.Channels() - 1}) {
    VoidAndClusterOptions channel = options;
    channel.seed = BlueNoiseChannelSeed(options.seed, c);
    EXPECT_EQ(GenerateVoidAndCluster(channel), texture.ChannelRanks(c))
        << "channel " << c << ": regenerate blue_noise_data.inc with the command in its header";
  }
}

}  // namespace
}  // namespace penumbra
