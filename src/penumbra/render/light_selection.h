#pragma once
// Choosing one light per sample for next-event estimation in the reference renderer.
//
// Two probability mass functions over the scene's lights at a shading point:
//   power     p_l proportional to luminance(L_l) x solid angle of l, blind to the BSDF;
//   analytic  p_l = (1 - e) Y(U_l) / sum_k Y(U_k) + e p_floor,l,
// Y the luminance and U_l the light's unshadowed shading in closed form (the LTC terms of
// AnalyticShader: diffuse and GGX lobes, Heitz et al. 2016), which already weighs the BSDF,
// the cosine and the light's shape. The floor, with share e = AnalyticSelectionFloor, is the
// power pmf with each solid angle replaced by that of a point-like light of the same area at
// the centroid, min(2 pi, A cos(theta_c) / d_c^2) (the exact solid angles, an arctangent per
// polygon edge, cost more than the LTC terms where lights are many): the LTC is approximate
// (and U_l is 0 where it clips a light that the true BSDF still sees), so every light that
// can send anything to the point keeps a non-zero probability and the estimator stays
// unbiased. Both pmfs are 0 exactly for the lights that face away from the point or lie
// entirely below its geometric horizon.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "penumbra/render/analytic_simd.h"
#include "penumbra/render/surface.h"
#include "penumbra/scene/scene.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {

enum class LightSelection { Power, Analytic };
LightSelection ParseLightSelection(const std::string& name);  // "power", "analytic"
const char* LightSelectionName(LightSelection selection);

// The share e of the power pmf in the analytic one. Measured on the two-light room and the
// 64-light hall (docs/methods.md, "Light selection"): e in [0.05, 0.2] are within noise of each
// other; 0.1 keeps at most a tenfold loss where the LTC underestimates a light.
inline constexpr float AnalyticSelectionFloor = 0.1f;

// The BSDF strategy's probability of sampling the specular lobe, from the analytic terms: the
// specular share of sum_l Y(U_l) (the lobe that carries the light the point receives, e.g. the
// whole highlight of a small light on a glossy dielectric, where the albedos give it 4 %),
// mixed with the albedo-based 'albedoProbability' (Bsdf::SpecularProbability) at the share
// e = AnalyticSelectionFloor, so that both lobes keep being sampled wherever the BSDF has them
// (0 or 1 stay as they are). Any value in (0, 1) leaves the MIS estimate unbiased.
float AnalyticSpecularProbability(float albedoProbability, float unshadowedTotal, float unshadowedDiffuse);

struct LightChoice {
  int light = -1;
  float probability = 0;
  float solidAngle = 0;  // of the chosen light at the shading point
};

// The light-selection pmf at one shading point. Build() once per point, then Sample() and
// Probability() as often as needed; reused from point to point without allocating once it has
// grown to the light count.
class LightPmf {
 public:
  // The power pmf at (p, ng); with 'unshadowedLuminance' (Y(U_l) for every light of the scene,
  // see UnshadowedLuminance) the analytic one with floor share 'floor'.
  void Build(const Scene& scene, Vec3f p, Vec3f ng, std::span<const float> unshadowedLuminance = {},
             float floor = AnalyticSelectionFloor);
  // No light can reach the point.
  bool Empty() const { return candidates_.empty(); }
  // The light whose cumulative interval holds u in [0, 1).
  std::optional<LightChoice> Sample(float u) const;
  float Probability(int light) const { return probability_[light]; }
  // The exact solid angle of a candidate light at the point (computed on first use with the
  // analytic pmf, whose floor does not need it).
  float SolidAngle(int light) const;
  // The lights with a non-zero probability, in index order.
  std::span<const int> Candidates() const { return candidates_; }

 private:
  const Scene* scene_ = nullptr;
  Vec3f p_;
  std::vector<float> probability_, cumulative_;  // cumulative_: over candidates_
  mutable std::vector<float> solidAngle_;        // < 0: not computed yet
  std::vector<int> candidates_;
};

// The analytic terms a batch of shading points needs for light and lobe selection: Y(U_l) of
// every light at every point, unshadowed[k * lights + l] for point k, and per point the
// diffuse lobe's share summed over lights, diffuse[k] = sum_l Y(L_l E_D) I_D,l (the rest of
// sum_l Y(U_l) is the specular lobe's). By the SIMD kernels on 'isa' (geometry:
// SceneLightGeometry) or by AnalyticShader::Shade (Scalar). Lights that reach none of the
// points (LightCanReach) are skipped for the batch and get 0.
struct UnshadowedTerms {
  std::vector<float> unshadowed, diffuse;
};
struct UnshadowedScratch {
  std::vector<AnalyticShader> shader;
  AnalyticPoints points;
  AnalyticTermsSoA terms;
};
void ComputeUnshadowedTerms(const Scene& scene, std::span<const LightGeometry> geometry, SimdIsa isa,
                            std::span<const SurfacePoint> points, UnshadowedTerms& out, UnshadowedScratch& scratch);

}  // namespace penumbra
