#pragma once
// The penumbra material model (docs/design.md section 1): a Lambertian diffuse lobe PLUS a GGX
// specular lobe, added without the (1 - F) weighting of glTF Appendix B, as LTC shading
// models them. Everything is in the local shading frame (+z = shading normal).
//
//   f(wo, wi) = diffuse / pi + F(wo.h) D(h) G2(wo, wi) / (4 wo.z wi.z)
//   F = F0 + (F90 - F0) (1 - wo.h)^5       (Schlick, with F90 from KHR_materials_specular)
//
// Differences from the glTF spec (Appendix B) and Blender Cycles' Principled BSDF are
// documented in docs/materials.md.

#include <optional>

#include "penumbra/bsdf/ggx.h"
#include "penumbra/math/vec.h"

namespace penumbra {

// Material parameters resolved at one shading point (after textures).
struct BsdfParams {
  Vec3f diffuse{0.8f};  // Lambert albedo: baseColor (1 - metallic)
  Vec3f f0{0.04f};      // lerp(0.04 specular specularColor, baseColor, metallic)
  Vec3f f90{1.0f};      // lerp(specular, 1, metallic)
  float alpha = 1;      // roughness^2, at least MinGgxAlpha

  static BsdfParams FromMetallicRoughness(Vec3f baseColor, float metallic, float roughness, float specular = 1,
                                          Vec3f specularColor = Vec3f(1)) {
    metallic = Clamp(metallic, 0, 1);
    roughness = Clamp(roughness, 0, 1);
    specular = std::max(specular, 0.0f);
    BsdfParams p;
    p.diffuse = baseColor * (1 - metallic);
    const Vec3f dielectricF0 = Min(Vec3f(0.04f) * specularColor, Vec3f(1)) * specular;
    p.f0 = Lerp(metallic, dielectricF0, baseColor);
    p.f90 = Vec3f(specular * (1 - metallic) + metallic);
    p.alpha = std::max(roughness * roughness, MinGgxAlpha);
    return p;
  }
  bool HasSpecular() const { return MaxComponent(f90) > 0 || MaxComponent(f0) > 0; }
};

struct BsdfSample {
  Vec3f wi;
  Vec3f f;        // f(wo, wi), not divided by the pdf
  float pdf = 0;  // of the mixture of both lobes, solid angle
};

class Bsdf {
 public:
  explicit Bsdf(const BsdfParams& params);

  Vec3f Eval(Vec3f wo, Vec3f wi) const { return EvalDiffuse(wo, wi) + EvalSpecular(wo, wi); }
  Vec3f EvalDiffuse(Vec3f wo, Vec3f wi) const;
  Vec3f EvalSpecular(Vec3f wo, Vec3f wi) const;
  Vec3f Fresnel(float cosThetaD) const;

  // Probability of choosing the specular lobe when sampling from wo.
  float SpecularProbability(Vec3f wo) const;
  float PDF(Vec3f wo, Vec3f wi) const;
  float DiffusePDF(Vec3f wi) const;
  float SpecularPDF(Vec3f wo, Vec3f wi) const;
  // uLobe picks the lobe, u the direction inside it.
  std::optional<BsdfSample> Sample(Vec3f wo, float uLobe, Vec2f u) const;
  // One lobe's sampler alone (pdf DiffusePDF / SpecularPDF); a specular reflection of the
  // sampled microfacet normal may point below the horizon (wi.z <= 0): the caller rejects it.
  Vec3f SampleDiffuse(Vec2f u) const;
  Vec3f SampleSpecular(Vec3f wo, Vec2f u) const;

  const BsdfParams& Params() const { return params_; }

 private:
  BsdfParams params_;
  Ggx ggx_;
};

}  // namespace penumbra
