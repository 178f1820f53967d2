#include "penumbra/render/shadow_ray_mis.h"

#include <cmath>

namespace penumbra {

ShadowRayMis::ShadowRayMis(const SurfacePoint& surface, const Bsdf& bsdf, Vec3f woLocal, const AreaLight& light,
                           const LightFromPoint& view, const AnalyticLightTerms& terms,
                           const ConditionedLobes* conditioned)
    : surface_(surface), bsdf_(bsdf), woLocal_(woLocal), light_(light), view_(view), conditioned_(conditioned) {
  const float diffuseAlbedo = Luminance(terms.diffuseAlbedo), specularAlbedo = Luminance(terms.specularAlbedo);
  const float total = diffuseAlbedo + specularAlbedo;
  diffuseProbability_ = total > 0 ? Clamp(diffuseAlbedo / total, 0, 1) : 1;
  // lerp(U_S, U_D, P_diff); the LTC integrals are approximate, so keep it a probability.
  lobeProbability_ =
      Clamp(terms.specularIntegral + diffuseProbability_ * (terms.diffuseIntegral - terms.specularIntegral), 0, 1);
  if (conditioned_) {
    // The paper's probabilities; a lobe without a sampler (nothing of it reaches the light)
    // gives its share to the other, and the light's own sampler keeps at least
    // 1 - MaxConditionedLobeProbability, for the directions the LTC cannot reach.
    if (!conditioned_->diffuse) diffuseProbability_ = 0;
    if (!conditioned_->specular) diffuseProbability_ = conditioned_->diffuse ? 1 : 0;
    if (!conditioned_->diffuse && !conditioned_->specular) lobeProbability_ = 0;
    lobeProbability_ = std::min(lobeProbability_, MaxConditionedLobeProbability);
    // Without a light to sample (solid angle 0), only the lobes can find it.
    if (!(view_.SolidAngle() > 0) && (conditioned_->diffuse || conditioned_->specular)) lobeProbability_ = 1;
    const float missDiffuse = conditioned_->diffuse ? 1 - conditioned_->diffuse->AcceptanceProbability() : 0;
    const float missSpecular = conditioned_->specular ? 1 - conditioned_->specular->AcceptanceProbability() : 0;
    lightWeight_ = 1 - lobeProbability_ +
                   lobeProbability_ * (diffuseProbability_ * missDiffuse + (1 - diffuseProbability_) * missSpecular);
  } else {
    // Without a light to sample (solid angle 0: behind it, or too small for float) only the
    // lobes can find it.
    if (!(view_.SolidAngle() > 0)) lobeProbability_ = 1;
    lightWeight_ = 1 - lobeProbability_;
  }
}

float ShadowRayMis::LobePDF(Vec3f wiLocal) const {
  if (wiLocal.z <= 0) return 0;
  float pdf = 0;
  if (conditioned_) {
    const Vec3f w = conditioned_->ltcFrame->ToLocal(surface_.shading.FromLocal(wiLocal));
    if (diffuseProbability_ > 0) pdf += diffuseProbability_ * conditioned_->diffuse->PDF(w);
    if (diffuseProbability_ < 1) pdf += (1 - diffuseProbability_) * conditioned_->specular->PDF(w);
    return pdf;
  }
  if (diffuseProbability_ > 0) pdf += diffuseProbability_ * bsdf_.DiffusePDF(wiLocal);
  if (diffuseProbability_ < 1) pdf += (1 - diffuseProbability_) * bsdf_.SpecularPDF(woLocal_, wiLocal);
  return pdf;
}

float ShadowRayMis::PDF(Vec3f wi) const {
  float pdf = 0;
  if (lobeProbability_ > 0) pdf += lobeProbability_ * LobePDF(surface_.shading.ToLocal(wi));
  if (lightWeight_ > 0) pdf += lightWeight_ * view_.PDF(wi);
  return pdf;
}

std::optional<ShadowRayMis::Drawn> ShadowRayMis::Draw(float uStrategy, Vec2f u, uint64_t key) const {
  if (uStrategy < lobeProbability_) {
    // Reuse uStrategy to pick the lobe (as uStrategy / P_brdf < P_diff, without the division,
    // whose rounding could pick a lobe of probability 0).
    const bool diffuse =
        diffuseProbability_ >= 1 || (diffuseProbability_ > 0 && uStrategy < lobeProbability_ * diffuseProbability_);
    if (conditioned_) {
      const LtcPolygonSampler& sampler = diffuse ? *conditioned_->diffuse : *conditioned_->specular;
      if (const auto w = sampler.Sample(u, key)) return Drawn{Normalize(conditioned_->ltcFrame->FromLocal(*w)), {}};
      // Every try missed: the light, with numbers independent of u and of the tries.
      const auto ls = view_.Sample(LtcPolygonSampler::RetryNumbers(key, sampler.MaxTries()));
      if (!ls) return std::nullopt;
      return Drawn{ls->wi, ls};
    }
    const Vec3f wiLocal = diffuse ? bsdf_.SampleDiffuse(u) : bsdf_.SampleSpecular(woLocal_, u);
    if (!(wiLocal.z > 0)) return std::nullopt;
    return Drawn{Normalize(surface_.shading.FromLocal(wiLocal)), {}};
  }
  const auto ls = view_.Sample(u);
  if (!ls) return std::nullopt;
  return Drawn{ls->wi, ls};
}

std::optional<Vec3f> ShadowRayMis::SampleDirection(float uStrategy, Vec2f u, uint64_t key) const {
  const auto d = Draw(uStrategy, u, key);
  if (!d) return std::nullopt;
  return d->wi;
}

std::optional<ShadowRaySample> ShadowRayMis::Sample(float uStrategy, Vec2f u, uint64_t key) const {
  const auto d = Draw(uStrategy, u, key);
  if (!d) return std::nullopt;
  // A light sample keeps its distance, radiance and pdf (not recomputed: a direction through
  // the polygon's very edge may miss it again); a lobe sample looks for the light.
  ShadowRaySample s;
  s.wi = d->wi;
  Vec3f emitted;
  float lightPdf = 0;
  if (d->light) {
    s.hitsLight = true;
    s.distance = d->light->distance;
    emitted = d->light->radiance;
    lightPdf = d->light->pdf;
  } else if (const auto t = light_.Intersect(surface_.position, s.wi)) {
    s.hitsLight = true;
    s.distance = *t;
    emitted = light_.EmittedFrom(surface_.position + s.wi * *t, s.wi);
    if (lightWeight_ > 0) lightPdf = view_.PDF(s.wi);
  }
  const Vec3f wiLocal = surface_.shading.ToLocal(s.wi);
  s.pdf = lightWeight_ * lightPdf + (lobeProbability_ > 0 ? lobeProbability_ * LobePDF(wiLocal) : 0);
  if (!(s.pdf > 0) || !std::isfinite(s.pdf)) return std::nullopt;
  // The BSDF's domain: above both the shading and the geometric surface (as the reference).
  if (s.hitsLight && wiLocal.z > 0 && Dot(s.wi, surface_.ng) > 0 && MaxComponent(emitted) > 0) {
    s.value = bsdf_.Eval(woLocal_, wiLocal) * emitted * (wiLocal.z / s.pdf);
  } else {
    s.hitsLight = false;
  }
  return s;
}

}  // namespace penumbra
