#include "penumbra/view/view_state.h"

#include <algorithm>
#include <cmath>

namespace penumbra {

const char* ViewMethodName(ViewMethod method) {
  switch (method) {
    case ViewMethod::Ratio: return "ratio";
    case ViewMethod::Stochastic: return "stochastic";
    case ViewMethod::AverageVisibility: return "average-visibility";
    case ViewMethod::HardShadow: return "hard-shadow";
    case ViewMethod::Analytic: return "analytic";
    case ViewMethod::Reference: return "reference";
  }
  return "?";
}

const char* ViewAovName(ViewAov aov) {
  switch (aov) {
    case ViewAov::Colour: return "colour";
    case ViewAov::Unshadowed: return "U (unshadowed)";
    case ViewAov::RatioRaw: return "S_N/U_N raw";
    case ViewAov::RatioDenoised: return "S_N/U_N denoised";
    case ViewAov::Noise: return "noise estimate";
    case ViewAov::FilterRadius: return "filter radius";
    case ViewAov::Probabilities: return "probabilities (P_brdf, P_diff, hits)";
    case ViewAov::HistoryLength: return "history length";
    case ViewAov::Albedo: return "albedo";
    case ViewAov::Normal: return "normal";
    case ViewAov::Depth: return "depth";
  }
  return "?";
}

bool NeedsRendererAovs(ViewAov aov) {
  return aov == ViewAov::Noise || aov == ViewAov::FilterRadius || aov == ViewAov::Probabilities;
}

bool HasAov(ViewMethod method, ViewAov aov) {
  if (aov == ViewAov::Colour || aov == ViewAov::Albedo || aov == ViewAov::Normal || aov == ViewAov::Depth) return true;
  if (method == ViewMethod::Reference) return false;
  if (method == ViewMethod::Analytic) return aov == ViewAov::Unshadowed;
  return true;
}

std::pair<int, int> ScaledSize(int width, int height, float scale) {
  return {std::max(1, int(std::lround(width * scale))), std::max(1, int(std::lround(height * scale)))};
}

bool LightsChanged(const ViewState& before, const ViewState& after) { return before.lights != after.lights; }

ViewChange ClassifyChange(const ViewState& before, const ViewState& after) {
  const ViewSettings &a = before.settings, &b = after.settings;
  // What the renderer is built with (its options and the image size).
  const bool rendererAovs = NeedsRendererAovs(a.aov) != NeedsRendererAovs(b.aov);
  if (a.method != b.method || a.spp != b.spp || a.denoise != b.denoise || a.accumulate != b.accumulate ||
      a.sampler != b.sampler || !(a.denoiser == b.denoiser) || rendererAovs ||
      ScaledSize(before.width, before.height, a.resolutionScale) !=
          ScaledSize(after.width, after.height, b.resolutionScale))
    return ViewChange::Rebuild;
  // What the accumulation depends on.
  if (!(before.camera == after.camera) || LightsChanged(before, after)) return ViewChange::Restart;
  if (a.aov != b.aov || a.exposure != b.exposure) return ViewChange::Display;
  return ViewChange::None;
}

}  // namespace penumbra
