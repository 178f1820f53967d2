#pragma once
// Shadow-ray directions for one (shading point, light) pair, by the multiple importance
// sampling of Heitz, Hill & McGuire 2018 (section 5), driven by the analytic shading:
//
//   P_diff = E_D / (E_D + E_S)                  (lobe albedos, luminance)
//   P_brdf = lerp(U_S, U_D, P_diff)             (probability that a lobe sample hits the light)
//   q(w)   = lerp(q_light, lerp(q_spec, q_diff, P_diff), P_brdf)
//
// With probability P_brdf a lobe of the true BSDF is sampled (diffuse with probability
// P_diff), else the light by solid angle.
//
// Conditioned lobes (penumbra's variant, `--shadow-sampling conditioned`): the lobe
// strategies sample the LTC lobe (the cosine for diffuse) conditioned on the light
// (LtcPolygonSampler: capped rejection, with exact density), so lobe samples do not miss the
// light; when every try misses, the light is sampled instead. The probabilities are the
// paper's, P_brdf capped at MaxConditionedLobeProbability so that the light's own sampler
// keeps the directions the LTC cannot reach. The density is
//   q = w_light q_light + P_brdf (P_diff q_D|light + (1 - P_diff) q_S|light),
//   w_light = 1 - P_brdf + P_brdf (P_diff (1 - A_D) + (1 - P_diff) (1 - A_S)),
// A the samplers' acceptance probabilities. (Measured: giving the lobes more, P_brdf = 0.9,
// or each lobe its share of U, halves the error of the bundled glossy scene at 1 spp but
// triples a glossy dielectric floor's at 8 spp: where the LTC's tails fall short of the
// BSDF's, the weights f L cos / q grow.)
//
// Each direction w with q(w) > 0 gives the
// one-sample estimates of docs/design.md section 1, from the same w for both:
//   U_N term = f L cos / q  when the ray hits the light (ignoring occluders), else 0
//   S_N term = the same, times the visibility V(w) a shadow ray measures.

#include <optional>

#include "penumbra/bsdf/bsdf.h"
#include "penumbra/lights/area_light.h"
#include "penumbra/ltc/ltc_polygon_sampler.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/surface.h"

namespace penumbra {

struct ShadowRaySample {
  Vec3f wi;                // world, unit
  float pdf = 0;           // q(wi), solid angle
  bool hitsLight = false;  // the ray reaches the light's polygon, occluders ignored
  float distance = 0;      // to the light, when it hits it
  Vec3f value;             // f L cos / q when it hits (the U_N term), else 0
};

// The lobe samplers of the conditioned variant, in the LTC frame of AnalyticShader.
struct ConditionedLobes {
  const Frame* ltcFrame = nullptr;
  const LtcPolygonSampler* diffuse = nullptr;   // null when P_diff = 0
  const LtcPolygonSampler* specular = nullptr;  // null when P_diff = 1
};
inline constexpr float MaxConditionedLobeProbability = 0.9f;

class ShadowRayMis {
 public:
  // 'view' = the light seen from surface.position; 'terms' from AnalyticShader::Shade;
  // 'conditioned' selects the conditioned variant (else the paper's BSDF lobes).
  ShadowRayMis(const SurfacePoint& surface, const Bsdf& bsdf, Vec3f woLocal, const AreaLight& light,
               const LightFromPoint& view, const AnalyticLightTerms& terms,
               const ConditionedLobes* conditioned = nullptr);

  float LobeProbability() const { return lobeProbability_; }        // P_brdf
  float DiffuseProbability() const { return diffuseProbability_; }  // P_diff

  // A direction from the mixture: uStrategy picks lobe or light (and then which lobe),
  // u the direction inside it, 'key' (unique per ray) the conditioned lobes' retries. Nothing
  // when the sample is lost (a specular reflection below the horizon, a light sample that fails).
  std::optional<Vec3f> SampleDirection(float uStrategy, Vec2f u, uint64_t key = 0) const;
  // The mixture density q(wi) of SampleDirection's directions (0 below the shading horizon).
  float PDF(Vec3f wi) const;
  // The lobes' share of it: P_diff q_diff + (1 - P_diff) q_spec (or the conditioned lobes'), at
  // wiLocal in the shading frame.
  float LobePDF(Vec3f wiLocal) const;
  // SampleDirection, evaluated: the U_N term and the shadow ray's length.
  std::optional<ShadowRaySample> Sample(float uStrategy, Vec2f u, uint64_t key = 0) const;

 private:
  // Where a sample came from: a light sample keeps its own pdf and distance.
  struct Drawn {
    Vec3f wi;
    std::optional<LightSample> light;
  };
  std::optional<Drawn> Draw(float uStrategy, Vec2f u, uint64_t key) const;
  const SurfacePoint& surface_;
  const Bsdf& bsdf_;
  Vec3f woLocal_;
  const AreaLight& light_;
  const LightFromPoint& view_;
  const ConditionedLobes* conditioned_;
  float lobeProbability_ = 0, diffuseProbability_ = 0;
  float lightWeight_ = 0;  // the total probability of the light's sampler
};

}  // namespace penumbra
