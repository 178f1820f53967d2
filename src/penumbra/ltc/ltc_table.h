#pragma once
// The fitted LTC table of penumbra's GGX specular lobe and the horizon-clipped sphere table,
// compiled from the generated data in ltc_table_data.inc (written by the `ltc-fit` tool,
// apps/ltc_fit.cpp; the header of that file names the command that produced it).
//
// GGX table parameterisation (exact; the fitter and this lookup share these functions):
//   an N x N grid (N = GgxLtcTableSize(), 64 by default). Entry (i, j) was fitted at
//     roughness_i = i / (N - 1)                    (glTF roughness; alpha = max(roughness^2, MinGgxAlpha))
//     x_j = sqrt(1 - cos theta_o) = j / (N - 1)    (cos theta_o = 1 - x_j^2; the last one, theta = 90
//                                                   degrees, is fitted at cos theta_o = LtcMinFitCosTheta)
//   Both ends of both axes are samples of the table. As a GPU texture of N texels these samples
//   sit at the texel centres (k + 0.5) / N, and a parameter p in [0, 1] is looked up at texture
//   coordinate p (N - 1) / N + 0.5 / N (the LUT_SCALE / LUT_BIAS of LTC 2016's shaders), which is
//   index coordinate p (N - 1) - the one used here: bilinear between the samples
//   floor(p (N - 1)) and the next, so a lookup at a sample returns the stored entry and halfway
//   between two samples their average.
//
// Per entry (LTC 2016, Sec. 4 and the LTC fitting code's "magnitude" and "fresnel" terms):
//   M^-1 normalised by its middle element (M^-1 = [[inv11, 0, inv13], [0, 1, 0], [inv31, 0, inv33]];
//     the scale of M^-1 does not change the distribution, and fixing the middle element makes the
//     bilinear interpolation of the four others consistent);
//   magnitude A = integral of f cos over the hemisphere for F = 1 (the directional albedo);
//   fresnel   B = the same integral weighted by (1 - wo.h)^5.
//   With Schlick's F = F0 + (F90 - F0)(1 - wo.h)^5 the lobe's albedo is F0 (A - B) + F90 B, which
//   for F90 = 1 is F0 A + (1 - F0) B. LtcLookup::SpecularAlbedo.
//
// Sphere table (Dupuy et al. 2017 / Heitz & Hill 2017 "spherical cap" approximation): for a
// spherical cap whose vector form factor F (the unclipped integral of w / pi over the cap) has
// length len = |F| = sin^2(sigma) (sigma: the cap's half-angle) and z = F.z / |F| = cos(omega)
// (omega: the angle from the normal to the cap's axis), the horizon-clipped form factor
//   I(z, len) = integral over the cap of max(0, w.z) / pi
// is len * S(z, len). The table stores S on an N x N grid of samples
//   z_i = 2 i / (N - 1) - 1,   len_j = j / (N - 1)      (sample (i, j) at SphereTable index i N + j)
// with the same sample-at-texel-centre convention as the GGX table (texture u = z / 2 + 1/2,
// v = len). S = max(z, 0) exactly where the cap does not cross the horizon; len = 0 stores that limit.

#include "penumbra/ltc/ltc.h"
#include "penumbra/math/vec.h"

namespace penumbra {

// The view angle at which the last column (theta_o = 90 degrees) is fitted: there G1(wo) = 0
// and f cos = D G2 / (4 cos theta_o) is 0/0; the lobe has a finite limit, fitted here at
// theta_o = 89.94 degrees.
inline constexpr float LtcMinFitCosTheta = 1e-3f;

inline float LtcTableRoughness(int i, int n) { return float(i) / float(n - 1); }
inline float LtcTableViewX(int j, int n) { return float(j) / float(n - 1); }
// cos theta_o of column j as the fitter uses it.
inline float LtcTableFitCosTheta(int j, int n) {
  const float x = LtcTableViewX(j, n);
  return std::max(1 - x * x, LtcMinFitCosTheta);
}
inline float SphereTableZ(int i, int n) { return 2 * float(i) / float(n - 1) - 1; }
inline float SphereTableLength(int j, int n) { return float(j) / float(n - 1); }

// One entry as stored (see above for the meaning of each field).
struct LtcTableRecord {
  float inv11 = 1, inv13 = 0, inv31 = 0, inv33 = 1;  // M^-1 / (M^-1)_22
  float magnitude = 1;                               // A
  float fresnel = 0;                                 // B
  // The fitted parameters, M = R(phi) [[m11, 0, m13], [0, m22, 0], [0, 0, 1]] (ltc_fit.h), for
  // warm starts and re-fits (InterpolateGgxLtc interpolates them too, but between samples only
  // the fields above describe the lobe).
  float m11 = 1, m22 = 1, m13 = 0, phi = 0;
  // w, the clamped cosine's share of the lobe (see LtcLookup::SpecularIntegral).
  float cosineWeight = 0;
};

// What the renderer needs at one shading point.
struct LtcLookup {
  Ltc ltc;                 // the lobe's shape, in the local frame LtcShadingFrame(n, wo)
  float magnitude = 1;     // A
  float fresnel = 0;       // B
  float cosineWeight = 0;  // w
  // The normalised specular integral of a light (docs/ltc.md): the lobe is modelled
  // as A [(1 - w) D / H + w D_cos], D the LTC horizon-clipped, H its mass above the horizon
  // (Ltc::HorizonFraction; so the whole sky receives exactly A) and D_cos the clamped cosine,
  // whose integral over the light (Lambert's, I_D) the shader has anyway. Given the LTC's
  // integral I_S and I_D of the same polygon: (1 - w) I_S / H + w I_D.
  float SpecularIntegral(float ltcIntegral, float cosineIntegral) const {
    return ltcScale * ltcIntegral + cosineWeight * cosineIntegral;
  }
  float ltcScale = 1;  // (1 - w) / H
  // Albedo of the specular lobe F D G2 / (4 cos_o cos_i) cos_i with Schlick's Fresnel:
  // F0 (A - B) + F90 B. The unshadowed specular light of a polygon is this times
  // ltc.PolygonIntegral(...) times the radiance.
  Vec3f SpecularAlbedo(Vec3f f0, Vec3f f90) const { return f0 * (magnitude - fresnel) + f90 * fresnel; }
};

int GgxLtcTableSize();
// The stored entry (i: roughness index, j: view index), both in [0, N).
const LtcTableRecord& GgxLtcTableEntry(int i, int j);
// Bilinear interpolation of the stored fields at (roughness, cos theta_o), both clamped to [0, 1].
LtcTableRecord InterpolateGgxLtc(float roughness, float cosThetaO);
// The LTC lobe of penumbra's GGX BSDF at this roughness and view (roughness = sqrt(alpha) of
// BsdfParams: the table's roughness axis is glTF roughness, alpha = roughness^2).
LtcLookup LookupGgxLtc(float roughness, float cosThetaO);

int SphereTableSize();
float SphereTableEntry(int i, int j);
// Bilinear lookup of S(z, len), arguments clamped to their ranges ([-1, 1] and [0, 1]).
float LookupSphereTable(float z, float formFactorLength);
// The horizon-clipped form factor of the spherical cap with vector form factor F (local frame,
// +z the normal): |F| S(F.z / |F|, |F|).
float ClippedSphereFormFactor(Vec3f formFactor);

}  // namespace penumbra
