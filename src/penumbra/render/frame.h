#pragma once
// One frame of a G-buffer method: the lighting pass, the shadow denoiser where the method
// asks for it, and the composite (docs/design.md section 2: G-buffer -> lighting -> denoise ->
// composite). It owns every buffer, so a renderer reused for frames of one size allocates
// nothing after the first (`penumbra bench`, `penumbra study`).
//
// Per-light denoising (--light-ratio per-light with the denoiser) runs the lighting pass
// and the denoiser once per light (their samples are keyed by light, so they are the same
// as in one pass over all lights) and sums U_l S_den,l / U_den,l.
//
// Last, the pixels on geometric edges are resolved with sub-pixel rays (edge_antialias.h),
// so that the frame is box-filtered like a camera's image.

#include <string>
#include <utility>
#include <vector>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/denoise/denoiser.h"
#include "penumbra/image/image.h"
#include "penumbra/math/ray.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/lighting.h"
#include "penumbra/render/methods.h"
#include "penumbra/util/render_stats.h"

namespace penumbra {

struct FrameOptions {
  Method method = Method::Ratio;  // a lighting-pass method (not reference or analytic)
  LightRatio lightRatio = LightRatio::Summed;
  bool denoise = true;  // ratio: denoised (the default) or raw; stochastic: "+ denoise"
  LightingOptions lighting;
  DenoiseOptions denoiser;
  bool aovs = false;    // keep the denoiser's AOVs too
  int edgeSamples = 8;  // sub-pixel rays per geometric-edge pixel (edge_antialias.h); 0: off
};

class FrameRenderer {
 public:
  explicit FrameRenderer(const FrameOptions& options);
  const FrameOptions& Options() const { return options_; }

  // The method's image of the G-buffer, emission added. Adds its passes to stats.
  const Image& Render(const Scene& scene, const EmbreeScene& accel, const GBuffer& gbuffer, RenderStats& stats);

  // After Render: the lighting pass's buffers (for per-light denoising, those of all lights in
  // one pass are not kept: U, U_N and S_N summed over the per-light passes).
  const LightingBuffers& Lighting() const { return lighting_; }
  // After Render, with options.aovs: named AOV images (the lighting pass's and, when denoised,
  // "shadow_ratio_denoised" = composite / U per channel, and for one denoiser run (not per
  // light) "noise" and "filter_radius").
  std::vector<std::pair<std::string, Image>> Aovs() const;

 private:
  bool Denoised() const;
  void AntialiasFrameEdges(const Scene& scene, const EmbreeScene& accel, const GBuffer& g, RenderStats& stats);
  FrameOptions options_;
  ShadowDenoiser denoiser_;
  LightingBuffers lighting_, lightBuffers_;
  DenoisedShadows denoised_;
  Image light_;  // per light: the lights' composites summed, before emission
  // The denoised frame before emission: light_ per light, else the denoiser's composite.
  const Image& Lit() const;
  Image image_;
};

}  // namespace penumbra
