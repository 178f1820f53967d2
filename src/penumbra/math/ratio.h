#pragma once
// The ratio of the ratio estimator (Heitz, Hill & McGuire 2018, Eq. 4): the shadowed shading is
// estimated as U · S_N / U_N per channel, U the analytic unshadowed shading and S_N, U_N the
// shadowed and unshadowed estimates from the same rays (raw, accumulated or denoised). One
// guard for every use, relative to the pixel's own U, so that an image scales with its
// scene's radiance (a scene 1e-6 as bright renders the same image 1e-6 as bright; tested).

namespace penumbra {

// Where U_N is at most this fraction of U the ratio is taken as 1: no sample (or a negligible
// share of one) reached the light, so nothing is known of its visibility.
inline constexpr float RatioGuard = 1e-4f;

// S_N / U_N of one channel, 1 where U_N <= RatioGuard · U.
inline float RatioChannel(float shadowed, float estimate, float unshadowed) {
  return estimate > RatioGuard * unshadowed ? shadowed / estimate : 1.0f;
}

}  // namespace penumbra
