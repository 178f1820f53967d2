#include "penumbra/view/view_renderer.h"

#include <chrono>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/edge_antialias.h"
#include "penumbra/render/reference.h"
#include "penumbra/util/timer.h"

namespace penumbra {

namespace {

Method TemporalMethod(ViewMethod method) {
  switch (method) {
    case ViewMethod::Stochastic: return Method::Stochastic;
    case ViewMethod::AverageVisibility: return Method::AverageVisibility;
    case ViewMethod::HardShadow: return Method::HardShadow;
    default: return Method::Ratio;
  }
}

bool IsTemporal(ViewMethod method) { return method != ViewMethod::Analytic && method != ViewMethod::Reference; }

// The AOV named 'name' of the temporal renderer's list, or an empty image.
Image NamedAov(const std::vector<std::pair<std::string, Image>>& aovs, const std::string& name) {
  for (const auto& [n, image] : aovs)
    if (n == name) return image;
  return {};
}

}  // namespace

TemporalOptions ViewTemporalOptions(const ViewSettings& settings) {
  TemporalOptions options;
  FrameOptions& frame = options.frame;
  frame.method = TemporalMethod(settings.method);
  frame.denoise = settings.denoise;
  frame.denoiser = settings.denoiser;
  frame.aovs = NeedsRendererAovs(settings.aov);
  frame.lighting.spp = settings.spp;
  frame.lighting.sampler = settings.sampler;
  frame.lighting.hardShadows = frame.method == Method::HardShadow;
  options.historyLimit = settings.accumulate ? 0 : 1;
  return options;
}

ViewRenderer::ViewRenderer(const Scene& loaded, const EmbreeDevice& device)
    : loaded_(loaded), device_(device), scene_(loaded), accel_(std::make_unique<EmbreeScene>(device, scene_)) {}

ViewRenderer::~ViewRenderer() = default;

void ViewRenderer::Restart(const ViewState& state, ViewChange change) {
  if (!last_ || LightsChanged(*last_, state)) {
    // The BVH points at the scene: release it before the scene changes.
    accel_.reset();
    scene_ = ApplyLightEdits(loaded_, state.lights);
    accel_ = std::make_unique<EmbreeScene>(device_, scene_);
  }
  if (change == ViewChange::Rebuild || !temporal_ || !last_) {
    temporal_.reset();
    if (IsTemporal(state.settings.method))
      temporal_ = std::make_unique<TemporalRenderer>(ViewTemporalOptions(state.settings));
  } else if (temporal_) {
    temporal_->Reset();
  }
  accumulated_ = 0;
}

void ViewRenderer::RenderImage(const ViewState& state, int width, int height, RenderStats& stats) {
  const Camera camera = state.camera.Get();
  if (temporal_) {
    image_ = temporal_->Render(scene_, *accel_, camera, width, height, stats);
    return;
  }
  if (state.settings.method == ViewMethod::Analytic) {
    // As `penumbra render --method analytic`: pixel centres, edges sub-sampled.
    RenderGBuffer(scene_, *accel_, camera, width, height, gbuffer_, stats);
    image_ = RenderAnalytic(scene_, gbuffer_, stats);
    AntialiasEdges(scene_, *accel_, gbuffer_, nullptr, EdgeAntialiasOptions{}, image_, stats);
    return;
  }
  // The progressive reference: frame k is one box-filtered sample per pixel of seed k.
  if (accumulated_ == 0) RenderGBuffer(scene_, *accel_, camera, width, height, gbuffer_, stats);
  ReferenceOptions options;
  options.spp = 1;
  options.seed = uint64_t(accumulated_);
  options.progressBar = false;
  const Image sample = RenderReference(scene_, *accel_, camera, width, height, options, stats);
  if (accumulated_ == 0) image_ = sample;
  else
    for (size_t k = 0; k < sample.PixelCount() * 3; ++k)
      image_.Data()[k] += (sample.Data()[k] - image_.Data()[k]) / float(accumulated_ + 1);
}

Image ViewRenderer::Buffer(ViewAov aov) const {
  const GBuffer& g = temporal_ ? temporal_->CurrentGBuffer() : gbuffer_;
  switch (aov) {
    case ViewAov::Colour: return image_;
    case ViewAov::Albedo: return AlbedoImage(g);
    case ViewAov::Normal: return NormalImage(g);
    case ViewAov::Depth: return DepthImage(g);
    default: break;
  }
  if (!temporal_) return aov == ViewAov::Unshadowed ? image_ : Image{};  // analytic: its image is U
  switch (aov) {
    case ViewAov::Unshadowed: return temporal_->AccumulatedUnshadowed();
    case ViewAov::Probabilities: return temporal_->CurrentLighting().probabilities;
    default: break;
  }
  const auto aovs = temporal_->Aovs();
  switch (aov) {
    case ViewAov::RatioRaw: return NamedAov(aovs, "shadow_ratio");
    case ViewAov::RatioDenoised: return NamedAov(aovs, "shadow_ratio_denoised");
    case ViewAov::Noise: return NamedAov(aovs, "noise");
    case ViewAov::FilterRadius: return NamedAov(aovs, "filter_radius");
    case ViewAov::HistoryLength: return NamedAov(aovs, "history_length");
    default: return {};
  }
}

bool ViewRenderer::Render(const ViewState& state, ViewFrame& frame, bool reshow) {
  const auto start = std::chrono::steady_clock::now();
  const ViewChange change = last_ ? ClassifyChange(*last_, state) : ViewChange::Rebuild;
  const int limit = state.settings.method == ViewMethod::Analytic ? 1 : state.settings.maxFrames;
  const bool render = change >= ViewChange::Restart || accumulated_ < limit;
  if (!render && change == ViewChange::None && !(reshow && last_)) return false;
  frame.stats = RenderStats{};
  frame.lightsChanged = last_ && LightsChanged(*last_, state);
  if (render) {
    if (change >= ViewChange::Restart) Restart(state, change);
    const auto [width, height] = ScaledSize(state.width, state.height, state.settings.resolutionScale);
    frame.stats.method = ViewMethodName(state.settings.method);
    frame.stats.width = width;
    frame.stats.height = height;
    RenderImage(state, width, height, frame.stats);
    ++accumulated_;
    ++index_;
  }
  frame.index = index_ - 1;
  last_ = state;
  // The shown buffer (the colour where the method has no such AOV). The frame's images are
  // assigned into its own storage: a recycled frame (FrameMailbox::Spare) allocates nothing.
  const auto encodeStart = std::chrono::steady_clock::now();
  Image aovImage;
  const ViewAov wanted = state.settings.aov;
  if (wanted != ViewAov::Colour && HasAov(state.settings.method, wanted)) aovImage = Buffer(wanted);
  const bool showAov = aovImage.PixelCount() > 0;
  const Image& shown = showAov ? aovImage : image_;
  ToDisplay(shown, DisplayKindOf(showAov ? wanted : ViewAov::Colour), state.settings.exposure, frame.display);
  frame.linear = shown;
  frame.colour = image_;
  frame.stats.AddPass("view_encode", MillisecondsSince(encodeStart));
  frame.accumulated = accumulated_;
  frame.rendered = render;
  frame.milliseconds = MillisecondsSince(start);
  return true;
}

}  // namespace penumbra
