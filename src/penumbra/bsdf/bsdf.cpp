#include "penumbra/bsdf/bsdf.h"

#include <cmath>

#include "penumbra/math/constants.h"
#include "penumbra/math/sampling.h"

namespace penumbra {

Bsdf::Bsdf(const BsdfParams& params) : params_(params), ggx_{params.alpha} {}

Vec3f Bsdf::Fresnel(float cosThetaD) const {
  const float m = Clamp(1 - cosThetaD, 0, 1);
  const float m5 = (m * m) * (m * m) * m;
  return params_.f0 + (params_.f90 - params_.f0) * m5;
}

Vec3f Bsdf::EvalDiffuse(Vec3f wo, Vec3f wi) const {
  if (wo.z <= 0 || wi.z <= 0) return {};
  return params_.diffuse * InvPi;
}

Vec3f Bsdf::EvalSpecular(Vec3f wo, Vec3f wi) const {
  if (wo.z <= 0 || wi.z <= 0 || !params_.HasSpecular()) return {};
  const Vec3f hSum = wo + wi;
  if (LengthSquared(hSum) == 0) return {};
  const Vec3f h = Normalize(hSum);
  const float value = ggx_.D(h) * ggx_.G2(wo, wi) / (4 * wo.z * wi.z);
  return Fresnel(Dot(wo, h)) * value;
}

float Bsdf::SpecularProbability(Vec3f wo) const {
  // Weigh the lobes by (luminance) estimates of their directional albedos.
  const float spec = Luminance(Fresnel(std::max(wo.z, 0.0f)));
  const float diff = Luminance(params_.diffuse);
  if (spec + diff <= 0) return 0;
  return spec / (spec + diff);
}

float Bsdf::DiffusePDF(Vec3f wi) const { return CosineHemispherePDF(wi.z); }

float Bsdf::SpecularPDF(Vec3f wo, Vec3f wi) const {
  if (wo.z <= 0 || wi.z <= 0) return 0;
  const Vec3f hSum = wo + wi;
  if (LengthSquared(hSum) == 0) return 0;
  const Vec3f h = Normalize(hSum);
  // Reflection Jacobian dh/dwi = 1 / (4 wo.h).
  const float woh = Dot(wo, h);
  if (woh <= 0) return 0;
  return ggx_.VisibleNormalPDF(wo, h) / (4 * woh);
}

float Bsdf::PDF(Vec3f wo, Vec3f wi) const {
  const float pSpec = SpecularProbability(wo);
  float pdf = 0;
  if (pSpec > 0) pdf += pSpec * SpecularPDF(wo, wi);
  if (pSpec < 1) pdf += (1 - pSpec) * DiffusePDF(wi);
  return pdf;
}

Vec3f Bsdf::SampleDiffuse(Vec2f u) const { return SampleCosineHemisphere(u); }

Vec3f Bsdf::SampleSpecular(Vec3f wo, Vec2f u) const {
  const Vec3f h = ggx_.SampleVisibleNormal(wo, u);
  return h * (2 * Dot(wo, h)) - wo;
}

std::optional<BsdfSample> Bsdf::Sample(Vec3f wo, float uLobe, Vec2f u) const {
  if (wo.z <= 0) return std::nullopt;
  const float pSpec = SpecularProbability(wo);
  if (pSpec <= 0 && Luminance(params_.diffuse) <= 0) return std::nullopt;
  const Vec3f wi = uLobe < pSpec ? SampleSpecular(wo, u) : SampleDiffuse(u);
  if (wi.z <= 0) return std::nullopt;
  const float pdf = PDF(wo, wi);
  if (!(pdf > 0)) return std::nullopt;
  return BsdfSample{wi, Eval(wo, wi), pdf};
}

}  // namespace penumbra
