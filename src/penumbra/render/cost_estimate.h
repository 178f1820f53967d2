#pragma once
// A rough forecast of a render's time from its size, so that a scene whose light count makes
// a frame explode gets a warning before the wait (`penumbra render`). Per core, measured on
// this project's 2-core AVX-512 machine with 64 quad lights (docs/methods.md, "Cost"):
//   lighting-pass methods: 15 ns per pixel, light and frame for U (SIMD), plus 55 ns per
//     pixel, light, frame and shadow-ray sample N (the SIMD sampling, the ray, the sums), or
//     under a ray budget of K rays 100 ns per pixel, frame and ray instead (tile light culling
//     can only save some of it; non-rectangular lights sample in scalar code, several times
//     slower);
//   analytic: 15 ns per pixel and light;
//   reference: 45 ns per sample and light (each sample weighs every light to choose one).

#include <cstddef>

#include "penumbra/render/methods.h"

namespace penumbra {

double EstimatedRenderSeconds(Method method, int width, int height, int spp, size_t lights, int frames, int threads,
                              int rayBudget = 0);

}  // namespace penumbra
