#pragma once
// A rough forecast of a render's time from its size, so that a scene whose light count makes
// a frame explode gets a warning before the wait (`penumbra render`). Per core, measured on
// this project's 2-core AVX-512 machine (docs/methods.md, "Cost"):
//   lighting-pass methods: (40 + 240 N) ns per pixel, light and frame (U in SIMD with its
//     per-pixel set-up, then N shadow-ray samples with their MIS, scalar; tile light culling
//     can only save some of it);
//   analytic: 40 ns per pixel and light;
//   reference: 50 ns per sample and light (each sample chooses among all lights).

#include <cstddef>

#include "penumbra/render/methods.h"

namespace penumbra {

double EstimatedRenderSeconds(Method method, int width, int height, int spp, size_t lights, int frames, int threads);

}  // namespace penumbra
