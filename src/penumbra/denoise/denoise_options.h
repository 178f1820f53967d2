#pragma once
// Parameters of the shadow denoiser (docs/denoiser.md), with the defaults the project
// measured, their validation, and their JSON form:
//   {"radius": 5, "noise_scale": 0.8, "accumulated_noise_scale": 1.5, "noise_radius": 8, "lines": 4,
//    "depth_weight": 16, "normal_weight": 16, "plane_weight": 16, "analytic_weight": 1}
// Every key is optional; an unknown key is an error.

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace penumbra {

struct DenoiseOptions {
  // R: the largest filter radius in pixels. A pixel's Gaussian has σ = saturate(s·noise)·R
  // and its taps stop at min(R, ceil(2.5σ)): R bounds both the blur and the kernel's support.
  int radius = 5;
  // s: how the noise estimate maps to the radius in a single frame. The talk's 1.5 saturates
  // σ at R in most penumbrae at 1-2 spp and blurs contact shadows from one side; 0.8 lets σ
  // follow the estimate (σ ≤ 0.8 R = 4 pixels): with R = 5 it lowered single frames' relMSE
  // by 8 % (geometric mean) over the bundled and validation scenes, 20-25 % on the Cornell
  // boxes, and cost the validation glossy floor 1-7 % (docs/denoiser.md, "Radius and noise scale").
  float noiseScale = 0.8f;
  // s for accumulated inputs (Denoise with a per-pixel filter scale: the temporal renderer's
  // histories, whose schedule steps the radius back by itself). There the estimate only gates
  // the filter: a smaller s would step back twice, and left accumulated glossy frames up to 2x
  // noisier (measured).
  float accumulatedNoiseScale = 1.5f;
  // R_e: half length of each noise-estimation line, in samples (2·R_e + 1 samples a line).
  // Longer lines tell a hard edge from noise better (the edge's share falls as 1/sqrt(R_e)).
  int noiseRadius = 8;
  // Lines through each pixel for the noise estimate, π/lines apart from a random start.
  int lineCount = 4;
  // Edge stops: a tap's weight is exp(−(t/σ)² − Σ weight·distance) with, between the centre
  // pixel p and the tap q,
  //   depth:    |ln depth_q − ln depth_p|           (relative depth difference)
  //   normal:   1 − n_p·n_q                          (geometric normals)
  //   plane:    max((n_p·d)², (n_q·d)²) / |d|²       (d = x_q − x_p; sin² of the angle
  //                                                  between d and the surfaces' planes)
  //   analytic: |ln U_q − ln U_p|                    (luminance of the analytic U)
  // A weight of 0 turns that stop off.
  float depthWeight = 16;
  float normalWeight = 16;
  float planeWeight = 16;
  float analyticWeight = 1;

  // Throws std::invalid_argument naming the first impossible value.
  void Validate() const;
  bool operator==(const DenoiseOptions&) const = default;
};

inline constexpr int MaxDenoiseRadius = 32;
inline constexpr int MaxNoiseRadius = 32;
inline constexpr int MaxNoiseLines = 16;

// Reads an options object (keys as in the comment at the top) over the defaults; throws
// InputError(file, problem) for unknown keys, wrong types and values Validate() rejects.
DenoiseOptions DenoiseOptionsFromJson(const nlohmann::json& object, const std::string& file);
nlohmann::json DenoiseOptionsToJson(const DenoiseOptions& options);

}  // namespace penumbra
