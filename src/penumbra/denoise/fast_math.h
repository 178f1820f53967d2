#pragma once
// Branch-free exp and log2 for the denoiser's inner loops: plain float arithmetic and bit
// casts, so that the compiler vectorises them, and the same bits on every thread and in
// vector and scalar code alike (no libm call; no FMA: the denoiser's files are compiled with
// -ffp-contract=off).

#include <bit>
#include <cstdint>

#include "penumbra/math/lane_select.h"

namespace penumbra::denoise_detail {

// The bit selects (math/lane_select.h), under the names the denoiser's files use.
using ::penumbra::KeepBits;
using ::penumbra::KeepIf;
using ::penumbra::LaneMask;
using ::penumbra::SelectBits;

// e^x for x <= 0, relative error below 6e-5 (measured over [-87, 0]: a degree-4
// polynomial after reducing to |y| <= ln(2)/2) — plenty for filter weights; exactly 0 for
// x < -87 (and for x = -inf), so never a denormal.
inline float FastExp(float x) {
  const float z = x * 1.44269504f;        // log2(e^x)
  const float shifted = z + 12582912.0f;  // 1.5·2^23: rounds z to the nearest integer n
  const float n = shifted - 12582912.0f;
  const float y = (z - n) * 0.693147181f;  // e^y = 2^(z - n), |y| <= ln(2)/2
  // Estrin's scheme: shorter dependency chains than Horner's.
  const float y2 = y * y;
  const float p = (1.0f + y) + y2 * ((0.5f + y * (1.0f / 6)) + y2 * (1.0f / 24));
  const int32_t exponent = std::bit_cast<int32_t>(shifted) - 0x4B400000 + 127;  // n + bias
  return KeepIf(x >= -87.0f, p * std::bit_cast<float>(exponent << 23));
}

// log2(x) for normal x > 0, absolute error below 2e-5 (measured over 1e-30..1e30; plenty
// for an edge stop): the exponent plus a polynomial in m − 1 for the mantissa m in
// [sqrt(1/2), sqrt(2)); no division, so that it costs little in a vector loop.
inline float FastLog2(float x) {
  const int32_t bits = std::bit_cast<int32_t>(x);
  const int32_t e = (bits - 0x3F3504F3) >> 23;  // 0x3F3504F3 = sqrt(1/2): m in [sqrt(1/2), sqrt(2))
  const float m = std::bit_cast<float>(bits - (e << 23));
  const float u = m - 1.0f, u2 = u * u;  // |u| <= 0.415
  // ln(1 + u) by its series to u^9.
  const float tail = 1.0f / 6 - u * (1.0f / 7 - u * (0.125f - u * (1.0f / 9)));
  const float ln = u - u2 * (0.5f - u * (1.0f / 3 - u * (0.25f - u * (0.2f - u * tail))));
  return float(e) + ln * 1.44269504f;
}

}  // namespace penumbra::denoise_detail
