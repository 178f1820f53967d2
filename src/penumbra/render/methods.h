#pragma once
// The methods `penumbra render --method M` offers (docs/design.md section 1), and how the ones
// built on the lighting pass turn its buffers into an image. All of them shade the same
// G-buffer with the same rays, so their differences are the estimators' alone.

#include <string>

#include "penumbra/image/image.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/lighting.h"

namespace penumbra {

enum class Method {
  Reference,          // Monte Carlo, shadowed (the ground truth)
  Analytic,           // U alone (LTC, no shadows)
  Ratio,              // U S_N / U_N: analytic shading, stochastic visibility (the paper)
  Stochastic,         // S_N alone ("go fully stochastic")
  AverageVisibility,  // U x the light's average visibility ("just ray trace soft shadows")
  HardShadow,         // U x the visibility of the light's centroid
};

// How the ratio combines lights: one RGB ratio of the sums over lights, or one ratio per
// light (both consistent; docs/design.md "Many lights").
enum class LightRatio { Summed, PerLight };

// Names as on the command line: "reference", "analytic", "ratio", "stochastic",
// "average-visibility", "hard-shadow". Parse throws std::invalid_argument.
Method ParseMethod(const std::string& name);
std::string MethodName(Method method);
LightRatio ParseLightRatio(const std::string& name);  // "summed", "per-light"
bool UsesLightingPass(Method method);
// Throws std::invalid_argument unless the method reads only U, U_N and S_N, what the lighting
// pass writes under a ray budget (LightingOptions::rayBudget): the summed ratio or the
// stochastic estimate. No-op for a budget of 0.
void CheckRayBudget(Method method, LightRatio lightRatio, int rayBudget);

// S_N / U_N per channel (RatioChannel, math/ratio.h): the "correct soft shadow" image of the
// talk, raw.
Image ShadowRatio(const LightingBuffers& buffers);

// The image of a lighting-pass method (Ratio, Stochastic, AverageVisibility, HardShadow),
// with what the surfaces emit added.
Image ComposeMethod(Method method, LightRatio lightRatio, const LightingBuffers& buffers, const GBuffer& gbuffer);

}  // namespace penumbra
