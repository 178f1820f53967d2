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
//   reference: per sample, 26 ns for each of the K exact lights of its tile's list (the LTC terms,
//     the floor's reach test) and 5 ns for each other light (its point-light estimate; all
//     measured on the 64- and 256-light halls, docs/methods.md, "Tile light lists").

#include <cstddef>

#include "penumbra/render/light_selection.h"
#include "penumbra/render/methods.h"

namespace penumbra {

double EstimatedRenderSeconds(Method method, int width, int height, int spp, size_t lights, int frames, int threads,
                              int rayBudget = 0, int exactLights = DefaultExactLights);

}  // namespace penumbra
