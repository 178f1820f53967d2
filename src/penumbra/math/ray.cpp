#include "penumbra/math/ray.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace penumbra {

namespace {
// Adds 'ulps' units in the last place to v's integer representation, mirrored for
// negative v so that a positive count always moves towards +infinity.
float OffsetUlps(float v, int32_t ulps) {
  int32_t i;
  std::memcpy(&i, &v, 4);
  i += v < 0 ? -ulps : ulps;
  float out;
  std::memcpy(&out, &i, 4);
  return out;
}
}  // namespace

Vec3f OffsetRayOrigin(Vec3f p, Vec3f ng, Vec3f w) {
  constexpr float origin = 1.0f / 32.0f, floatScale = 1.0f / 65536.0f, intScale = 256.0f;
  const Vec3f n = Dot(ng, w) < 0 ? -ng : ng;
  Vec3f out;
  for (int i = 0; i < 3; ++i) {
    out[i] = std::abs(p[i]) < origin ? p[i] + floatScale * n[i] : OffsetUlps(p[i], int32_t(intScale * n[i]));
  }
  return out;
}

}  // namespace penumbra
