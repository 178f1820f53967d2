#pragma once
// Isotropic GGX / Trowbridge-Reitz microfacet distribution in a local frame (+z = normal),
// with the height-correlated Smith masking-shadowing function (Heitz 2014, Eq. 99) and
// visible-normal sampling (Heitz 2018, "Sampling the GGX distribution of visible normals").

#include "penumbra/math/vec.h"

namespace penumbra {

// The smallest alpha we evaluate: roughness 0 would be a delta lobe.
inline constexpr float MinGgxAlpha = 1e-3f;

struct Ggx {
  float alpha;

  // D(h), normalised so that the integral of D(h) cos(theta_h) over the hemisphere is 1.
  float D(Vec3f h) const;
  // Smith Lambda(w); G1 = 1 / (1 + Lambda).
  float Lambda(Vec3f w) const;
  float G1(Vec3f w) const { return 1 / (1 + Lambda(w)); }
  // Height-correlated G2 = 1 / (1 + Lambda(wo) + Lambda(wi)).
  float G2(Vec3f wo, Vec3f wi) const { return 1 / (1 + Lambda(wo) + Lambda(wi)); }
  // Distribution of visible normals D_wo(h) = G1(wo) max(0, wo.h) D(h) / wo.z.
  float VisibleNormalPDF(Vec3f wo, Vec3f h) const;
  // A visible normal for wo (wo.z > 0), distributed as VisibleNormalPDF.
  Vec3f SampleVisibleNormal(Vec3f wo, Vec2f u) const;
};

}  // namespace penumbra
