#pragma once
// How far the shadow denoiser steps back on accumulated inputs: a per-pixel multiplier of
// its radius (ShadowDenoiser's filterScale), from the history length n and the standard
// error of the accumulated ratio.
//
// For the first ScheduledFrames frames the scale is n^(-1/4), the MSE-optimal bandwidth of a
// smoother whose bias grows like σ (a shadow's edges and kinks) and whose variance like
// 1/(n σ²); a standard error from so few frames is itself too noisy to trust (a glossy
// floor's heavy-tailed samples: with 4 frames it often reads near 0 where the ratio is still
// far off, measured). From then on the scale stays at that of frame ScheduledFrames (1/2)
// where the ratio's standard error is at least ConvergedRatioError, falls linearly with it
// below, and never below 2/√n (the standard error of a mean of n frames): where the ratio
// has converged the pixel passes through (σ <= 0.5; for one shadow ray of Lambertian
// visibility, SE <= 0.5/√n, by 256 frames at R = 4), so the limit is the unfiltered ratio of
// converged estimates, not the filter's bias, while a pixel whose samples are still
// heavy-tailed (one ray on a glossy lobe) keeps its filter (docs/temporal.md, "The denoiser
// steps back").

namespace penumbra {

inline constexpr float ScheduledFrames = 16;
inline constexpr float ConvergedRatioError = 0.1f;  // in units of the ratio S/U, in [0, 1]

// The standard error of r = mean(s) / mean(u) over n frames (s, u the frames' luminances of
// S_N and U_N; mean_ss, mean_uu, mean_su their running second moments), by the delta method:
//   SE^2 = (var s - 2 r cov(s, u) + r^2 var u) / (n mean(u)^2),
// the variances with Bessel's n / (n - 1). Infinite below 2 frames or where mean(u) = 0.
float RatioStandardError(float n, float meanS, float meanU, float meanSS, float meanUU, float meanSU);

// The multiplier of the denoiser's radius for n frames whose ratio has standard error se.
float FilterScale(float n, float se);

}  // namespace penumbra
