#pragma once
// Blue-noise dither arrays made by void-and-cluster (Ulichney 1993, "The void-and-cluster
// method for dither array generation", Proc. SPIE 1913), and the multi-channel texture the
// screen-space sampler (screen_sampler.h) reads its per-pixel shifts from.
//
// A dither array of size S x S holds every rank 0..S^2-1 exactly once, arranged so that for
// every threshold t the pixels of rank < t are spread as evenly as possible: each such binary
// pattern is blue noise (its power spectrum is low at low frequencies). The array is
// toroidal: all distances are measured on the torus, so the array tiles without seams.
//
// The method (Ulichney 1993, Sec. 3), with the energy of a pixel p over a binary pattern
//   E(p) = sum over the ones q of exp(-|p - q|^2 / (2 sigma^2))      (|.|: toroidal distance)
// (Ulichney's "void-and-cluster filter", sigma = 1.5):
//   0. initial pattern: a random binary pattern with a fraction of ones (10 %);
//      relax it: repeatedly move the tightest cluster (the one of highest energy) into the
//      largest void (the zero of lowest energy) until the two coincide;
//   1. ranks below the initial count: from the relaxed pattern, repeatedly remove the tightest
//      cluster, ranking it one below the previous;
//   2. ranks up to S^2 / 2: from the relaxed pattern, repeatedly fill the largest void;
//   3. ranks above S^2 / 2: Ulichney swaps the roles of zeros and ones and fills the tightest
//      cluster of zeros. The energy over the zeros is the constant sum of the filter minus E,
//      so that cluster is the zero of lowest E, the largest void: phase 3 is phase 2 continued.
// The filter's samples are rounded to integers (of 2^32 for the centre), so energies are exact
// 64-bit sums: incremental updates equal a recomputation, and the result depends on nothing
// but the options (ties, which are rare, go to the pixel of smallest seeded random key). The
// filter is cut where its rounded samples vanish (10 pixels for sigma = 1.5), and the best
// pixel of every row is kept up to date, so each step costs a few thousand operations: a
// 128 x 128 array takes a fraction of a second.

#include <cstdint>
#include <vector>

#include "penumbra/math/vec.h"

namespace penumbra {

struct VoidAndClusterOptions {
  int size = 128;               // S: the array is S x S; a power of two in [4, 256]
  double sigma = 1.5;           // width of the Gaussian energy filter, in pixels
  double initialDensity = 0.1;  // fraction of ones in the random initial pattern
  uint64_t seed = 1;
};

// The ranked dither array, rank[y * S + x]: a permutation of 0..S^2-1. Throws
// std::invalid_argument for a size that is not a power of two in [4, 256].
std::vector<uint32_t> GenerateVoidAndCluster(const VoidAndClusterOptions& options);

// Several independent dither arrays of one size, read as values in [0, 1).
class BlueNoiseTexture {
 public:
  // ranks[(y * size + x) * channels + c] (channel-interleaved, so that one texel's channels
  // share a cache line); each channel must be a permutation of 0..size^2-1 (checked).
  BlueNoiseTexture(int size, int channels, std::vector<uint16_t> ranks);
  // Channel c is GenerateVoidAndCluster of the options with the seed replaced by
  // BlueNoiseChannelSeed(options.seed, c): independent arrays. Channels are generated in parallel.
  static BlueNoiseTexture Generate(const VoidAndClusterOptions& options, int channels);
  // The project's texture, compiled from blue_noise_data.inc (written by the blue-noise
  // tool, apps/blue_noise.cpp; the header of that file names the command that produced it).
  static const BlueNoiseTexture& Builtin();
  // The options it was generated with (Generate(BuiltinOptions(), Builtin().Channels()) is it).
  static VoidAndClusterOptions BuiltinOptions();

  int Size() const { return size_; }
  int Channels() const { return channels_; }
  // One channel as a row-major array of ranks.
  std::vector<uint32_t> ChannelRanks(int channel) const;
  // The rank at (x, y); coordinates wrap (the texture tiles the plane).
  uint32_t Rank(int x, int y, int channel) const {
    return ranks_[((size_t(y & mask_) << log2Size_) + size_t(x & mask_)) * channels_ + channel];
  }
  // (rank + 1/2) / S^2, in [0, 1): the texture as values, evenly spaced, each once.
  float Value(int x, int y, int channel) const { return (float(Rank(x, y, channel)) + 0.5f) * valueScale_; }
  // The same value as a 32-bit binary fraction (value * 2^32, exact).
  uint32_t FixedPointValue(int x, int y, int channel) const {
    return (Rank(x, y, channel) << fixedPointShift_) | (1u << (fixedPointShift_ - 1));
  }

 private:
  int size_ = 0, channels_ = 0, log2Size_ = 0, mask_ = 0, fixedPointShift_ = 0;
  float valueScale_ = 0;
  std::vector<uint16_t> storage_;  // empty for the builtin texture, which points at the .inc
  const uint16_t* ranks_ = nullptr;
  struct BuiltinTag {};
  BlueNoiseTexture(BuiltinTag, int size, int channels, const uint16_t* ranks);
  void Init(int size, int channels);
};

uint64_t BlueNoiseChannelSeed(uint64_t seed, int channel);

}  // namespace penumbra
