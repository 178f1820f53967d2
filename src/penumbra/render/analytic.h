#pragma once
// Unshadowed direct illumination U from polygonal lights in closed form (Heitz et al. 2016,
// "Real-time polygonal-light shading with linearly transformed cosines"): per light,
//   U_l = L_l (diffuse * I_D + E_S(P) * ((1 - w) I_S / H + w I_D)),
// I_D the clamped-cosine integral of the light polygon (exact: Lambert's formula) and I_S the
// integral of the fitted LTC of the GGX lobe, both horizon-clipped, in the shading frame; H
// the LTC's mass above the horizon and w the clamped cosine's fitted share of the GGX lobe
// (LtcLookup::SpecularIntegral, docs/ltc.md). The specular albedo follows the light's
// direction (docs/ltc.md, "Dielectric Fresnel"): with Schlick's F = F0 + (F90 - F0) k,
// k = (1 - wo.h)^5,
//   E_S(P) = A (F0 + (F90 - F0) [(1 - c) k(h_P) + c B / A]),   c = clamp(I_S, 0, 1),
// h_P the half vector of wo and the mean direction of the polygon's vertices, A and B the
// table's lobe magnitude and Fresnel integral: a light covering the whole lobe (c = 1) gets
// the lobe's hemispherical albedo F0 (A - B) + F90 B (the table's E_S, exact there), a small
// one the Fresnel towards itself (for F0 = 0.04 the mean over the lobe is up to ~1.3x the
// Fresnel at its peak). Where F0 = F90 (a white conductor) the Fresnel is constant and E_S
// is kept as it is.
// A textured light's U is the sum of its cells' (AreaLight::TextureCells: each the texture's mean
// over it).
// Like the reference renderer (which needs wi.ng > 0 and wi.ns > 0), the light is also
// clipped to the geometric normal's hemisphere, which matters for smooth or normal-mapped
// shading normals.

#include "penumbra/image/image.h"
#include "penumbra/ltc/ltc.h"
#include "penumbra/ltc/ltc_table.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/surface.h"
#include "penumbra/util/render_stats.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {

// The analytic terms of one light at one shading point. The normalised integrals
// I_D, I_S in [0, 1] are the probabilities that a diffuse or specular lobe sample hits
// the light (the U_D, U_S of docs/design.md section 1, "Shadow rays"); E_D, E_S the lobes' albedos.
struct AnalyticLightTerms {
  Vec3f unshadowed;                     // U_l
  float diffuseIntegral = 0;            // I_D = U_D
  float specularIntegral = 0;           // I_S = U_S
  Vec3f diffuseAlbedo, specularAlbedo;  // E_D, E_S (RGB)
};

// The light polygon Shade() integrates: relative to the shading point, in the LTC frame,
// clipped to the geometric normal's half-space (count < 3: nothing is left).
struct ClippedLight {
  Vec3f vertices[2 * MaxPolygonVertices];
  int count = 0;
};

// The shading-point part shared by all lights: frames and the LTC lookup.
class AnalyticShader {
 public:
  explicit AnalyticShader(const SurfacePoint& surface, EdgeForm edgeForm = EdgeForm::Fast);
  // 'clipped', if given, receives the polygon the integrals were taken over. This is the
  // readable reference; ShadeAnalyticSimd (analytic_simd.h) computes the same over many points.
  AnalyticLightTerms Shade(const AreaLight& light, ClippedLight* clipped = nullptr) const;
  // Only the polygon Shade() integrates (count 0 when the point does not face the light).
  void ClipLight(const AreaLight& light, ClippedLight& clipped) const;
  // U summed over all lights, plus what the surface emits towards the viewer.
  Vec3f ShadeAll(const Scene& scene) const;
  Vec3f Position() const { return position_; }
  Vec3f Emitted() const { return emitted_; }
  Vec3f DiffuseAlbedo() const { return diffuseAlbedo_; }    // E_D (RGB)
  Vec3f SpecularAlbedo() const { return specularAlbedo_; }  // E_S (RGB)
  const Frame& LtcFrame() const { return ltcFrame_; }
  Vec3f GeometricNormalLtc() const { return geometricNormalLtc_; }
  const Ltc& SpecularLtc() const { return specularLtc_; }
  bool HasSpecular() const { return hasSpecular_; }
  // The specular lobe's model beyond the LTC: its scale and the clamped cosine's share.
  const LtcLookup& SpecularModel() const { return specularModel_; }
  // What E_S(P) needs (zero without a specular lobe): wo in the LTC frame, F0, F90, and B / A.
  Vec3f WoLtc() const { return woLtc_; }
  Vec3f F0() const { return f0_; }
  Vec3f F90() const { return f90_; }
  float LobeFresnel() const { return lobeFresnel_; }
  // E_S(P) of the polygon Shade() integrates (clipped, count >= 3) whose normalised LTC
  // integral is I_S.
  Vec3f SpecularAlbedoTowards(const ClippedLight& clipped, float specularIntegral) const;

 private:
  Vec3f position_, emitted_;
  Frame ltcFrame_;            // (T1, T2, N) with wo in the T1-N plane
  Vec3f geometricNormalLtc_;  // the geometric normal in that frame
  Ltc specularLtc_;
  LtcLookup specularModel_;  // the LTC's scale and the cosine lobe's share
  Vec3f diffuseAlbedo_, specularAlbedo_;
  Vec3f woLtc_, f0_, f90_;
  float lobeFresnel_ = 0;  // B / A
  bool hasSpecular_ = false;
  EdgeForm edgeForm_;
};

// --method analytic: U for every pixel of the G-buffer (pixel centres), tile-parallel, by the
// SIMD kernels on 'isa' or by ShadeAll (Scalar); the same U as the lighting pass's.
Image RenderAnalytic(const Scene& scene, const GBuffer& gbuffer, RenderStats& stats, SimdIsa isa = DefaultSimdIsa());

}  // namespace penumbra
