#pragma once
// ShadowRayMis::Sample (the paper's mixture, Heitz, Hill & McGuire 2018, section 5) over many
// shading points at once, for one light of any shape but a polygon other than a rectangle: Google Highway kernels for
// SSE4 / AVX2 / AVX-512 (util/simd_isa.h picks one), lanes = pixels of a tile, masks instead of branches.
//
// Per lane, as the scalar reference: the probabilities P_diff, P_brdf from the analytic terms,
// the strategy (lobe or light, then which lobe) from uStrategy, the direction (cosine lobe,
// GGX visible normals, or the light: the spherical rectangle of Urena et al. 2013, area
// sampling below SmallSolidAngle; a sphere uniformly in its cap; a disk or a tube by area), the
// mixture density q(w) (for a lobe sample, the light's pdf through a ray-rectangle, -sphere, -disk
// or -capsule test), f L cos / q and the distance to the light.
//
// The spherical rectangle in float (the scalar code needs double for it): the solid angle is the
// sum of two triangles' tan(Omega / 2) = [a b c] / (|a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b|)
// (Van Oosterom & Strackee 1983), whose triple product is exactly z0 (x1 - x0)(y1 - y0) in the
// rectangle's frame, instead of g0 + g1 + g2 + g3 - 2 pi (a difference of angles near 2 pi); the
// angle k = 2 pi - g2 - g3 enters only through cos k and sin k, from the edge normals without an
// arccosine, and cos(k + u S), sin(k + u S) by the angle sum with 1 - cos(u S) = 2 sin^2(u S / 2).
// Accuracy against the scalar reference: tests/render/sampling_simd_test.cpp (docs/simd.md).
//
// Only IEEE operations (add, sub, mul, div, sqrt, comparisons; sine, cosine and arctangent by
// polynomials here, no fused multiply-adds: CMakeLists.txt), so every ISA gives the same bits.

#include <cstddef>
#include <optional>
#include <vector>

#include "penumbra/lights/area_light.h"
#include "penumbra/math/sampling.h"
#include "penumbra/render/analytic_simd.h"
#include "penumbra/render/surface.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {

// A light as the sampling kernel reads it (once per light and frame): a rectangle (textured or
// not), sphere, disk or tube.
struct SamplingLight {
  float v[4][3] = {};                    // vertices, counter-clockwise about the normal
  float n[3] = {};                       // unit normal
  float ex[3] = {}, ey[3] = {};          // unit edges v1 - v0, v3 - v0 (the spherical rectangle's x, y)
  float ez[3] = {};                      // ex x ey
  float lengthX = 0, lengthY = 0;        // |v1 - v0|, |v3 - v0|
  float area = 0, triangleArea[2] = {};  // the area-sampling fan (v0 v1 v2), (v0 v2 v3)
  float planeTolerance = 0;
  bool twoSided = false;
  float radiance[3] = {};
  // A sphere (AreaLight::SampleSphere: uniform in its cap; the rectangle's fields are unused), or
  // a disk (uniform by area, the concentric map in Frame::FromZ(n): its x and y; v[0] a point of
  // its plane).
  bool sphere = false, disk = false;
  float centre[3] = {}, radius = 0, frameX[3] = {}, frameY[3] = {};
  // A tube (AreaLight::SampleTube: uniform by area over the capsule, a sample on its far half is
  // none): its ends, the axis p1 - p0, its unit vector (frameX, frameY about it), its length and
  // the side's share of the area 2 pi r L / A.
  bool tube = false;
  float end0[3] = {}, end1[3] = {}, axis[3] = {}, unit[3] = {}, length = 0, sideShare = 0;
  // A textured rectangle's texture (AreaLight::SampleTextured's mixture: SampleShadowRaysSimd
  // draws the texture half's points and weighs the kernel's results by the texture).
  const LightTexture* texture = nullptr;

  explicit SamplingLight(const AreaLight& light);
  SamplingLight() = default;
};

// Whether the SIMD sampling kernel handles this light: every rectangle (textured or not), sphere,
// disk and tube (other polygons stay scalar).
inline bool SimdSamplingSupports(const AreaLight& light) {
  return light.Shape() != LightShape::Polygon || light.IsRectangle();
}

// The light-independent per-point inputs, SoA, padded like AnalyticPoints.
struct SamplingPoints {
  // clang-format off
  enum Field {
    Px, Py, Pz,                       // position
    Sxx, Sxy, Sxz, Syx, Syy, Syz, Szx, Szy, Szz,  // the shading frame's x, y, z (world)
    Ngx, Ngy, Ngz,                    // geometric normal
    Wox, Woy, Woz,                    // wo in the shading frame
    DiffuseR, DiffuseG, DiffuseB,     // BSDF diffuse albedo
    F0R, F0G, F0B, F90R, F90G, F90B,  // Fresnel
    Alpha, HasSpecular,               // GGX alpha; 1 or 0
    DiffuseProbability,               // P_diff (ShadowRayMis)
    FieldCount
  };
  // clang-format on
  size_t count = 0;
  std::vector<float> field[FieldCount];

  void Resize(size_t n);
  // 'diffuseAlbedo', 'specularAlbedo': E_D, E_S of AnalyticShader.
  void Set(size_t i, const SurfacePoint& s, Vec3f woLocal, Vec3f diffuseAlbedo, Vec3f specularAlbedo);
  void Pad();
  const float* operator[](Field f) const { return field[f].data(); }
};

// Float's limit of the spherical rectangle: a rectangle that extends more than GrazingRatio
// times the point's height above its plane (|z0|) in x or y is seen so obliquely that Urena's
// formulas cancel (cos(a_u) b0 - b1, 1 - c_u^2, 1 - h_v^2: errors grow as (extent / |z0|)^2);
// those lanes' solid angle and light samples come from the scalar SphericalRectangle, in double
// (as a hemisphere-sized rectangle's solid angle, a sum of two triangles whose denominators cancel).
inline constexpr float GrazingRatio = 16;

// The per-(point, light) set-up: the mixture's weights and the light seen from the point.
struct SamplingSetup {
  // clang-format off
  enum Field {
    LobeProbability,  // P_brdf
    LightWeight,      // 1 - P_brdf
    SolidAngle,       // 0 when the point does not face the light
    AreaSampling,     // 1 where the light is sampled by area (SolidAngle < SmallSolidAngle)
    FlipZ,            // -1 where the rectangle frame's z is reversed, else 1
    X0, Y0, Z0, X1, Y1,  // the rectangle in its frame, seen from the point (Z0 < 0)
    B0, B1,           // the z components of the edge normals n0, n2
    CosK, SinK,       // of k = 2 pi - g2 - g3
    NeedsDouble,      // 1 where the rectangle is seen too obliquely for float (GrazingRatio)
    AxisX, AxisY, AxisZ, CapOneMinusCos,  // a sphere's cap: the unit axis to its centre, 1 - cos(alpha)
    FieldCount
  };
  // clang-format on
  std::vector<float> field[FieldCount];
  std::vector<std::optional<SphericalRectangle>> exact;  // the NeedsDouble lanes' rectangles
  void Resize(size_t padded);
  const float* operator[](Field f) const { return field[f].data(); }
};

// The random numbers of one sample per point (ScreenSampler's Get1D and Get2D).
struct SamplingNumbers {
  std::vector<float> strategy, u0, u1;
  void Resize(size_t padded);
};

// One sample per point: hit = 1 where ShadowRayMis::Sample returns a sample that reaches the
// light (the U_N term and the shadow ray), else 0.
struct SamplingResults {
  std::vector<float> hit, wx, wy, wz, pdf, distance, valueR, valueG, valueB;
  std::vector<float> doublePoint[3];  // scratch: the light samples of the NeedsDouble lanes
  // Scratch of a textured rectangle: the numbers with the mixture's choice taken out of u0, and
  // the lanes whose light sample is the texture's (1) with its point.
  SamplingNumbers textureNumbers;
  std::vector<float> fromTexture, texturePoint[3];
  void Resize(size_t padded);
};

// The shadow rays of one sample per point, as ShadowRay (math/ray.h) makes them from the point,
// its geometric normal and the sample: the origin offset along the normal towards the sample's
// direction (OffsetRayOrigin) and tfar = distance (1 - ShadowRayShortening).
struct ShadowRayEnds {
  std::vector<float> ox, oy, oz, tfar;
  void Resize(size_t padded);
};

// SamplingPoints::Set for every point at once on 'isa', from the G-buffer's fields and the
// lobes' albedos E_D, E_S that SetupAnalyticSimd computed for the same points: bit-identical to
// the scalar Set (tests/render/sampling_simd_test.cpp). 'out' is resized to in.count.
void SetSamplingPointsSimd(SimdIsa isa, const SurfacePoints& in, const AnalyticPoints& analytic, SamplingPoints& out);

// The set-up for every point: diffuseIntegral, specularIntegral are I_D, I_S (AnalyticTermsSoA).
void SetupSamplingSimd(SimdIsa isa, const SamplingPoints& points, const SamplingLight& light,
                       const float* diffuseIntegral, const float* specularIntegral, SamplingSetup& out);
// One sample per point from the numbers. A textured rectangle's mixture (AreaLight::SampleTextured)
// takes three steps: its texture half's points are drawn per lane (a search of the texture's CDF),
// the kernel samples and weighs the rectangle as an untextured one, and each lane that reaches
// the light is then weighed by the texture's radiance there and the mixture's density.
void SampleShadowRaysSimd(SimdIsa isa, const SamplingPoints& points, const SamplingLight& light,
                          const SamplingSetup& setup, const SamplingNumbers& numbers, SamplingResults& out);
// The shadow rays of those samples at every point (misses included: the caller keeps the
// hits), bit-identical to ShadowRay (tests/render/sampling_simd_test.cpp).
void ShadowRayEndsSimd(SimdIsa isa, const SurfacePoints& points, const SamplingResults& samples, ShadowRayEnds& out);

}  // namespace penumbra
