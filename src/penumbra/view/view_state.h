#pragma once
// What the viewer shows (docs/viewer.md): the camera, the lights' edits and the panel's
// settings, and which change of it costs what. The UI thread owns one ViewState and hands
// copies to the render thread; the render thread compares each with the state of its last
// frame (ClassifyChange) to decide whether to keep accumulating, restart the accumulation,
// rebuild its renderer or only redraw the last frame.

#include <utility>
#include <vector>

#include "penumbra/denoise/denoise_options.h"
#include "penumbra/math/screen_sampler.h"
#include "penumbra/view/light_edit.h"
#include "penumbra/view/view_camera.h"

namespace penumbra {

// The viewer's methods: the temporal renderer's four, and analytic U and the progressive
// Monte Carlo reference (one sample per pixel per frame, averaged).
enum class ViewMethod { Ratio, Stochastic, AverageVisibility, HardShadow, Analytic, Reference };
inline constexpr ViewMethod ViewMethods[] = {
    ViewMethod::Ratio,      ViewMethod::Stochastic, ViewMethod::AverageVisibility,
    ViewMethod::HardShadow, ViewMethod::Analytic,   ViewMethod::Reference};
const char* ViewMethodName(ViewMethod method);  // "ratio", ..., "analytic", "reference"

// What the window shows: the method's image or one of its buffers (docs/viewer.md, "AOVs").
enum class ViewAov {
  Colour,         // the method's image (radiance, with exposure)
  Unshadowed,     // U, the analytic unshadowed light (radiance)
  RatioRaw,       // S_N / U_N of the accumulated estimates (false colour, [0, 1])
  RatioDenoised,  // the denoised ratio, composite / U (false colour, [0, 1])
  Noise,          // the denoiser's noise estimate (false colour, auto range)
  FilterRadius,   // the denoiser's per-pixel radius (false colour, auto range)
  Probabilities,  // P_brdf, P_diff, hit fraction as R, G, B
  HistoryLength,  // accumulated frames per pixel (false colour, auto range)
  Albedo,         // diffuse albedo (a colour, no exposure)
  Normal,         // shading normal, n / 2 + 1/2 as RGB
  Depth,          // distance along the ray (false colour, auto range)
};
inline constexpr int ViewAovCount = 11;
const char* ViewAovName(ViewAov aov);
// Whether the AOV is one the renderer keeps only when asked to (FrameOptions::aovs): the
// denoiser's noise estimate and radius, and the lighting pass's sampling probabilities.
bool NeedsRendererAovs(ViewAov aov);
// Whether 'method' has the AOV (analytic and reference have the G-buffer's and U only).
bool HasAov(ViewMethod method, ViewAov aov);

struct ViewSettings {
  ViewMethod method = ViewMethod::Ratio;
  int spp = 1;             // shadow rays per light per pixel and frame (N)
  bool denoise = true;     // ratio: denoised; stochastic: + denoise
  bool accumulate = true;  // frames accumulate (a still converges); off: every frame alone
  SamplerKind sampler = SamplerKind::BlueNoise;
  DenoiseOptions denoiser;
  float resolutionScale = 1;  // the rendered image's size relative to the view's
  ViewAov aov = ViewAov::Colour;
  float exposure = 0;    // stops, for radiance views
  int maxFrames = 4096;  // the accumulation stops (the render thread idles) after this many frames

  bool operator==(const ViewSettings&) const = default;
};

struct ViewState {
  ViewCamera camera;
  std::vector<LightEdit> lights;  // one per scene light
  ViewSettings settings;
  int width = 0, height = 0;  // the view (window) size in pixels; the image is this x resolutionScale
};

// The image size for a view of width x height at 'scale' (at least 1 x 1).
std::pair<int, int> ScaledSize(int width, int height, float scale);

enum class ViewChange {
  None,     // keep accumulating
  Display,  // only how the last frame is shown (exposure, AOV): redraw it
  Restart,  // the camera or a light moved: the accumulation starts again (frame 0)
  Rebuild,  // the renderer's options or the image size changed: a new renderer
};
// The costliest change from 'before' to 'after' (Rebuild > Restart > Display > None).
ViewChange ClassifyChange(const ViewState& before, const ViewState& after);
// Whether the lights differ (the scene and its Embree BVH are rebuilt).
bool LightsChanged(const ViewState& before, const ViewState& after);

}  // namespace penumbra
