#pragma once
// Random numbers. Every sample of every pixel draws from its own stream, keyed by
// (seed, pixel, sample index), so images do not depend on thread count or tile order.

#include <cstdint>

#include "penumbra/math/constants.h"

namespace penumbra {

// 64-bit finaliser of MurmurHash3 / SplitMix64: a good avalanche for stream keys.
constexpr uint64_t MixBits(uint64_t v) {
  v ^= v >> 31;
  v *= 0x7fb5d329728ea185ull;
  v ^= v >> 27;
  v *= 0x81dadef4bc2dd44dull;
  v ^= v >> 33;
  return v;
}
constexpr uint64_t HashKey(uint64_t a, uint64_t b, uint64_t c) {
  return MixBits(a * 0x9e3779b97f4a7c15ull ^ MixBits(b + 0x632be59bd9b4e019ull) ^
                 MixBits(c * 0xd1b54a32d192ed03ull + 1));
}

// PCG32 (O'Neill 2014), XSH-RR output.
class Rng {
 public:
  explicit Rng(uint64_t key, uint64_t stream = 0x5851f42d4c957f2dull) {
    inc_ = (stream << 1u) | 1u;
    state_ = 0;
    NextU32();
    state_ += key;
    NextU32();
  }
  uint32_t NextU32() {
    const uint64_t old = state_;
    state_ = old * 0x5851f42d4c957f2dull + inc_;
    const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
  }
  // Uniform in [0, 1).
  float Uniform() {
    const float v = float(NextU32() >> 8) * 0x1p-24f;
    return v < OneMinusEpsilon ? v : OneMinusEpsilon;
  }

 private:
  uint64_t state_, inc_;
};

}  // namespace penumbra
