#pragma once
// The lighting pass of the ratio estimator (Heitz, Hill & McGuire 2018; docs/design.md section 1):
// over the G-buffer, tile by tile, for every pixel and light l,
//   U_l            analytic unshadowed shading (LTC, AnalyticShader),
//   U_N,l, S_N,l   from the SAME N shadow-ray directions (ShadowRayMis): the estimate of
//                  U_l ignoring occluders and the estimate with visibility,
// and from those, summed over lights, every image the comparison methods need. All of
// them come from one pass and one set of rays, so comparisons are like for like.
//
// Random numbers are keyed by (seed, pixel, light, sample), not by tile or thread, so a
// light's samples are the same whichever subset of lights a pass renders, and the images
// are the same on any thread count.

#include <cstdint>
#include <string>
#include <vector>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/image/image.h"
#include "penumbra/math/ray.h"
#include "penumbra/math/screen_sampler.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/scene/scene.h"
#include "penumbra/util/render_stats.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {

// How the lobe strategies of the shadow-ray MIS sample (ShadowRayMis): the paper's BSDF lobes,
// or the LTC lobes conditioned on the light (penumbra's variant: no lobe sample misses).
enum class ShadowSampling { Paper, Conditioned };
ShadowSampling ParseShadowSampling(const std::string& name);  // "paper", "conditioned"

struct LightingOptions {
  int spp = 1;  // shadow rays per light per pixel (N)
  // The index of the first of the N samples in each pixel's sequence: frame f of a temporal
  // sequence takes samples f N .. f N + N - 1, so that K frames draw one K N-sample sequence.
  uint32_t firstSample = 0;
  uint64_t seed = 0;
  SamplerKind sampler = SamplerKind::BlueNoise;
  ShadowSampling shadowSampling = ShadowSampling::Paper;
  bool hardShadows = false;  // also trace one ray per light towards its centroid
  bool tileCulling = true;   // skip lights that light no pixel of a tile
  // The ray budget (0: off, the paper's N = spp rays per light per pixel): K shadow rays per
  // pixel in all, whatever the light count, each choosing its light l with probability
  // p_l = Lum(U_l) / sum Lum(U_l') and then sampled by the paper's mixture within it (its value
  // divided by p_l). spp must be 1. Only U, U_N, S_N and the probabilities are written.
  int rayBudget = 0;
  // false: only U, U_N and S_N (what the denoised ratio and stochastic frames read); the other
  // LightingBuffers are left empty (0 x 0), which saves their memory traffic.
  bool allOutputs = true;
  SimdIsa isa = DefaultSimdIsa();  // U by the SIMD kernels on this ISA, or by the scalar reference
  std::vector<uint32_t> lights;    // the lights to render; empty: all of them
  bool progressBar = false;
  // For `penumbra bench`: when set, receives every shadow ray the pass traced, per tile
  // (indexed by Tile::index, in tracing order), so that they can be cast again bare.
  std::vector<std::vector<Ray>>* rayLog = nullptr;
};

// Per pixel, summed over the rendered lights (RGB; no emission: the methods add it).
struct LightingBuffers {
  Image unshadowed;          // U   = sum_l U_l
  Image unshadowedEstimate;  // U_N = sum_l U_N,l
  Image shadowedEstimate;    // S_N = sum_l S_N,l   (the "fully stochastic" estimate)
  Image perLightRatio;       // sum_l U_l S_N,l / U_N,l  (ratio 1 where U_N,l = 0)
  Image averageVisibility;   // sum_l U_l V_l, V_l the solid-angle average visibility of light l,
                             //   estimated from the same rays: sum [hit] V / q over sum [hit] / q
  Image hardShadow;          // sum_l U_l V(light centroid)  (black unless options.hardShadows)
  // AOV: P_brdf (U-weighted mean over lights), P_diff, and the fraction of shadow rays
  // that hit their light.
  Image probabilities;
};

LightingBuffers RenderLighting(const Scene& scene, const EmbreeScene& accel, const GBuffer& gbuffer,
                               const LightingOptions& options, RenderStats& stats);
// The same into existing buffers, reusing their memory when the size is unchanged.
void RenderLighting(const Scene& scene, const EmbreeScene& accel, const GBuffer& gbuffer,
                    const LightingOptions& options, LightingBuffers& out, RenderStats& stats);

// The tile size of the lighting pass (and of LightingOptions::rayLog).
inline constexpr int LightingTileSize = 16;

// Whether a light can send anything to a surface point: the point faces the light and some
// vertex lies above its geometric horizon (the test of tile light culling).
bool LightCanReach(const AreaLight& light, Vec3f position, Vec3f geometricNormal);

}  // namespace penumbra
