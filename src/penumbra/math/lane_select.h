#pragma once
// Branch-free selects for loops that must vectorise. GCC 12, under its default
// -ftrapping-math, will not if-convert a ?: whose arms compute float arithmetic (that could
// raise an exception the branch would not have), and then does not vectorise the loop;
// integer masking of the bits has no such side effect. The results are exactly those of ?:.

#include <bit>
#include <cstdint>

namespace penumbra {

// All ones where keep, else 0: a lane mask for the bit selects below.
inline uint32_t LaneMask(bool keep) { return 0u - uint32_t(keep); }
// v where mask is all ones, else +0.
inline float KeepBits(uint32_t mask, float v) { return std::bit_cast<float>(std::bit_cast<uint32_t>(v) & mask); }
// v where keep is true, else +0.
inline float KeepIf(bool keep, float v) { return KeepBits(LaneMask(keep), v); }
// a where mask is all ones, else b.
inline float SelectBits(uint32_t mask, float a, float b) {
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & mask) | (std::bit_cast<uint32_t>(b) & ~mask));
}

}  // namespace penumbra
