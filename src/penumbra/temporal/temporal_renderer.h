#pragma once
// Temporal accumulation of a G-buffer method (docs/temporal.md): frames from a moving or
// still camera whose estimates are carried from frame to frame, so that a still converges
// to the box-filtered truth and a moving camera gets stable, anti-aliased shadows.
//
// Per frame f, for camera C_f:
//   1. the G-buffer through the sub-pixel position SubpixelJitter(f) (jitter.h);
//   2. the lighting pass with samples f N .. f N + N - 1 of each pixel's sequence;
//   3. every pixel finds its history: with the same camera (and scene), its own; otherwise
//      its centre moved by the motion of its surface point (reprojection.h) and the history
//      is the bilinear mix of the previous frame's pixels there whose surface agrees (same
//      coverage, material, normal within normalTolerance, on the tangent plane within
//      planeTolerance of the depth), rejected when none agrees (a disocclusion) or when its
//      analytic U leaves the current 3x3 neighbourhood's range by more than
//      shadingTolerance (the shading changed); the resolved images (U, emission, and the
//      non-ratio methods' images, all noise-free) are clamped to that neighbourhood;
//   4. running means, with n the history length (+1 per frame, at most historyLimit):
//        h <- h + (x - h) / n
//      of U_N and S_N (the ratio's inputs) and of the resolved images: with a still camera
//      and no limit, after K frames every history is the mean of K frames, i.e. of K N
//      samples per pixel spread over the pixel (exact accumulation);
//   5. the denoiser on the accumulated S_N and U_N, its radius scaled per pixel by the history
//      length and the accumulated ratio's standard error (filter_scale.h), so that converged
//      pixels are not filtered;
//   6. the image: resolved U x S_den / U_den (ratio), denoise(S_N) or S_N (stochastic), or
//      the method's resolved image, plus the resolved emission.
//
// Step 6 resolves U (noise-free, so the neighbourhood clamp of step 3 is safe) and
// multiplies it by the ratio of the current histories, instead of resolving the composite
// of every frame: a resolve of composites would keep each early frame's denoiser error in
// the still with weight 1/K, the resolved U does not.

#include <string>
#include <utility>
#include <vector>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/denoise/denoiser.h"
#include "penumbra/image/image.h"
#include "penumbra/math/ray.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/lighting.h"
#include "penumbra/temporal/reprojection.h"
#include "penumbra/util/render_stats.h"

namespace penumbra {

struct TemporalOptions {
  // The method (ratio, stochastic, average-visibility or hard-shadow; summed light ratio),
  // its lighting pass (spp = N per frame, seed, sampler, ...) and the denoiser.
  FrameOptions frame;
  bool jitter = true;              // false: every frame through the pixel centres
  int historyLimit = 0;            // the longest history in frames; 0: unlimited (a still converges)
  float planeTolerance = 0.02f;    // tangent-plane distance, relative to depth
  float normalTolerance = 0.9f;    // least cosine between geometric normals
  float shadingTolerance = 0.25f;  // relative slack of the U neighbourhood test
  // Throws std::invalid_argument for impossible values or an unsupported method.
  void Validate() const;
};

class TemporalRenderer {
 public:
  explicit TemporalRenderer(const TemporalOptions& options);
  const TemporalOptions& Options() const { return options_; }

  // Renders the next frame from 'camera' and returns it (emission included). A change of
  // size starts the histories anew. Adds the frame's passes to stats (summed by name).
  const Image& Render(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                      RenderStats& stats);
  // Forget every history (a cut); the next frame is frame 0 of a new sequence.
  void Reset();
  // The scene changed (lights moved): the next frame tests every history against the
  // shading even if the camera did not move.
  void InvalidateShading() { shadingChanged_ = true; }

  int FramesRendered() const { return frame_; }
  const GBuffer& CurrentGBuffer() const { return gbuffer_[current_]; }
  const LightingBuffers& CurrentLighting() const { return lighting_; }
  // After Render: per pixel the history length n, and the accumulated images.
  const PixelVector<float>& HistoryLength() const { return length_; }
  const Image& AccumulatedUnshadowed() const { return history_.unshadowed; }
  const Image& AccumulatedEmission() const { return history_.emitted; }
  const Image& AccumulatedShadowedEstimate() const { return history_.shadowedEstimate; }
  const Image& AccumulatedUnshadowedEstimate() const { return history_.unshadowedEstimate; }
  // After Render: AOV images (accumulated U, U_N, S_N, the denoised ratio, the history length).
  std::vector<std::pair<std::string, Image>> Aovs() const;

 private:
  struct Histories {
    Image unshadowed, emitted, shadowedEstimate, unshadowedEstimate, method;
    Image moments;  // running means of s^2, u^2, s u (s, u: a frame's luminances of S_N, U_N)
  };
  bool Denoised() const;
  const Image* MethodImage() const;  // the lighting buffer a non-ratio method resolves, or null
  void Reproject(const GBuffer& previous, const CameraProjection& projection, const CameraRays& rays, Vec2f subpixel);
  void Accumulate();
  void ComputeFilterScale();
  void Compose(uint64_t seed, RenderStats& stats);

  TemporalOptions options_;
  ShadowDenoiser denoiser_;
  GBuffer gbuffer_[2];
  int current_ = 0;
  LightingBuffers lighting_;
  Image emitted_;  // this frame's emission (0 on the background)
  Histories history_, reprojected_;
  PixelVector<float> length_, reprojectedLength_;
  PixelVector<float> filterScale_;  // the denoiser's per-pixel radius multiplier
  DenoisedShadows denoised_;
  Image image_;
  Camera camera_;
  int frame_ = 0;
  bool shadingChanged_ = false;
};

}  // namespace penumbra
