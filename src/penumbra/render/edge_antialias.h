#pragma once
// Anti-aliasing of a G-buffer frame at geometric edges.
//
// A G-buffer method shades one point per pixel. Where a pixel straddles two surfaces (a
// silhouette, a crease, a change of material) that point's value stands for the whole
// pixel, while a camera — and the box-filtered ground truth — sees the pixel's mean: on the
// Cornell box this alone is most of a single frame's error against Cycles (docs/antialias.md).
// Those pixels are resolved with K sub-pixel camera rays: the first K points of Sobol's
// (0,2)-sequence, Owen-scrambled per pixel by a hash (math/sampler.h; Burley 2020), an
// unbiased estimate of the box filter whose first 2^m points stratify the pixel in every
// 2^a x 2^b grid (a + b = m): an edge's coverage error fell 1.8x against rotated R2 points.
// A light's silhouette (an edge pixel whose 3x3 pixels' centres see an emitter and something
// else) gets 16K sub-samples, the same sequence continued: an emitter is far brighter than what
// it lights, so its coverage error dominates the frame's (tests/render/round_lights_test.cpp).
// The choice rests on the G-buffer alone; choosing by what the first K samples saw would bias
// the mean (the pixels left alone keep their error).
// Only the noise-free part is supersampled: each sub-sample gets its own analytic U (LTC, the
// SIMD kernels) and emission, and borrows the frame's shading factor
//   F_q = (I_q - emitted_q) / U_q   (per channel; 1 where U_q = 0)
// from the pixel q of the 3x3 neighbourhood whose surface it hits (the same object and
// material, normals within 25 degrees, the nearest point; else the nearest point of any
// surface), so that visibility stays at the frame's shadow rays:
//   I_p = 1/K sum_k (emitted_k + U_k F_q(k)).
// For the ratio estimator F is the denoised S/U; for the analytic image, 1.

#include <cstdint>
#include <vector>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/image/image.h"
#include "penumbra/math/ray.h"
#include "penumbra/render/edge_pixels.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/scene/scene.h"
#include "penumbra/util/render_stats.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {

struct EdgeAntialiasOptions {
  int samples = 8;  // sub-pixel rays per edge pixel; 0: off
  uint64_t seed = 0;
  SimdIsa isa = DefaultSimdIsa();
};

// Replaces the edge pixels of 'image' (g's frame, emission included) by their sub-sampled
// mean. 'unshadowed' is the frame's U (no emission; null: F = 1, the analytic image). Adds
// the pass "edge_aa" and its camera rays to stats.
void AntialiasEdges(const Scene& scene, const EmbreeScene& accel, const GBuffer& g, const Image* unshadowed,
                    const EdgeAntialiasOptions& options, Image& image, RenderStats& stats);

}  // namespace penumbra
