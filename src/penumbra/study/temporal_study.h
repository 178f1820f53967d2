#pragma once
// The study's temporal measurements (docs/study.md): the progressive still of a
// static camera accumulated over K frames, and the flicker of a moving camera.

#include <vector>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/image/image.h"
#include "penumbra/math/ray.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/scene/scene.h"
#include "penumbra/temporal/temporal_renderer.h"

namespace penumbra {

// K frames of 'options' from one still camera through a fresh TemporalRenderer, as
// `penumbra render --frames K` renders them: the last frame (the progressive still) and
// its time, the sum of the K frames' passes (the --stats total without load and write),
// the median of three runs when the first takes under a second.
struct AccumulatedStill {
  Image image;
  double milliseconds = 0;
};
AccumulatedStill RenderAccumulatedStill(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width,
                                        int height, const TemporalOptions& options, int frames);

// 'frames' cameras of a sideways dolly: 'camera' translated along its right axis by
// 0, step, 2 step, ..., its orientation and field of view kept (built with LookAt).
std::vector<Camera> SidewaysDolly(const Camera& camera, float step, int frames);

// The dolly step that moves a surface at depth 'depth' by 'pixels' pixels per frame in a
// 'height'-pixel-high image (pinhole: pixels = step * focal / depth, focal = height / 2 /
// tan(yfov / 2)).
float DollyStep(const Camera& camera, int height, float depth, float pixels);

// The per-pixel temporal standard deviation of luminance over a sequence of images, in
// screen space: pixel (x, y) of every frame as rendered, whatever surface it sees (so a
// moving camera's own motion adds to it). Welford's running mean and variance per pixel.
// Pixels that see an emitter in any frame are left out: an emitter is 100x brighter than
// what it lights, so the flicker of its edges would be all the figure shows.
class TemporalDeviation {
 public:
  // Every frame the same size as the first; 'emitter' (may be empty): 1 where it sees one.
  void Add(const Image& frame, const std::vector<uint8_t>& emitter = {});
  int Frames() const { return frames_; }
  // The mean over the pixels kept of the standard deviation (population, over the frames
  // added; 0 before two frames), and their mean luminance over all frames.
  double MeanStd() const;
  double MeanLuminance() const;

 private:
  int frames_ = 0;
  std::vector<double> mean_, m2_;
  std::vector<uint8_t> emitter_;  // per pixel: saw an emitter in some frame
};

// Per pixel of 'g': 1 where it sees an emitter.
std::vector<uint8_t> EmitterMask(const GBuffer& g);

// What MeasureTemporalStability measures: the mean per-pixel temporal std after 'skip'
// frames, and the mean luminance (to read it relative to the image's level).
struct TemporalStability {
  double meanStd = 0, meanLuminance = 0;
};

// Renders 'path' through a fresh TemporalRenderer of 'options', one camera per frame, and
// measures TemporalDeviation on the frames from 'skip' on, emitters left out.
TemporalStability MeasureTemporalStability(const Scene& scene, const EmbreeScene& accel,
                                           const std::vector<Camera>& path, int width, int height,
                                           const TemporalOptions& options, int skip);
// The same for the analytic U through the pixel centres: noise-free, so its deviation is
// that of the camera's motion alone (the unshadowed image's edges and highlights moving).
TemporalStability MeasureAnalyticStability(const Scene& scene, const EmbreeScene& accel,
                                           const std::vector<Camera>& path, int width, int height, int skip);

}  // namespace penumbra
