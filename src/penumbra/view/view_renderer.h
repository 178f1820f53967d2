#pragma once
// The viewer's frames, without a window or threads (docs/viewer.md, "How it renders"): for
// each ViewState handed to it, the next frame of its method, through the temporal
// renderer (temporal/temporal_renderer.h) for the lighting-pass methods, so that a still
// view accumulates exactly as `penumbra render --method M --frames K` does (frame k of an
// untouched view is that command's frame k). Analytic U is rendered once per view; the
// reference progressively, one sample per pixel per frame with a new seed, averaged.
//
// What a change of the state costs (ClassifyChange): a display change re-encodes the last
// frame; a camera move restarts the accumulation; a light edit rebuilds the edited scene
// and its Embree BVH and restarts; a change of method, samples, denoiser, accumulation or
// size builds a new renderer.

#include <cstdint>
#include <memory>
#include <optional>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/image.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/temporal/temporal_renderer.h"
#include "penumbra/util/render_stats.h"
#include "penumbra/view/display_image.h"
#include "penumbra/view/view_state.h"

namespace penumbra {

struct ViewFrame {
  DisplayImage display;        // what the window shows
  Image linear;                // the shown buffer, linear (`E` writes it)
  Image colour;                // the method's image, linear (`P`, --screenshot: as displayed)
  uint64_t index = 0;          // frames rendered by this renderer, 0-based
  int accumulated = 0;         // frames in the current accumulation (1 after a restart)
  bool rendered = false;       // false: only re-encoded (a display change)
  bool lightsChanged = false;  // the first frame after a light edit
  double latencyMs = 0;        // from the hand-over of its state (RenderThread) to its post
  RenderStats stats;           // this frame's passes
  double milliseconds = 0;     // wall time of the frame, encoding included
};

// The temporal options of a view's settings: those of `penumbra render --method M --frames K`
// with the CLI's defaults (seed 0, paper shadow sampling, tile culling), and a history of
// one frame when accumulation is off.
TemporalOptions ViewTemporalOptions(const ViewSettings& settings);

class ViewRenderer {
 public:
  // 'loaded' (and 'device') must outlive the renderer; edits apply to copies of 'loaded'.
  ViewRenderer(const Scene& loaded, const EmbreeDevice& device);
  ~ViewRenderer();

  // The next frame of 'state' into 'frame'. Returns false, leaving 'frame' alone, when
  // nothing changed and the accumulation is done (maxFrames, or analytic's one frame),
  // unless 'reshow': then the last frame is encoded again (rendered = false).
  bool Render(const ViewState& state, ViewFrame& frame, bool reshow = false);
  // The scene as edited by the last state's light edits.
  const Scene& EditedScene() const { return scene_; }

 private:
  void Restart(const ViewState& state, ViewChange change);
  void RenderImage(const ViewState& state, int width, int height, RenderStats& stats);
  Image Buffer(ViewAov aov) const;

  const Scene& loaded_;
  const EmbreeDevice& device_;
  Scene scene_;
  std::unique_ptr<EmbreeScene> accel_;
  std::unique_ptr<TemporalRenderer> temporal_;
  std::optional<ViewState> last_;
  GBuffer gbuffer_;   // analytic and reference: the view's G-buffer at pixel centres
  Image image_;       // the method's latest image (the reference's running mean)
  Image unshadowed_;  // analytic: U before edges
  int accumulated_ = 0;
  uint64_t index_ = 0;
};

}  // namespace penumbra
