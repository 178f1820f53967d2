#pragma once
// AnalyticShader::Shade (LTC shading, Heitz et al. 2016) over many shading points at once: the
// same arithmetic in float, a batch of SIMD lanes per call, masks instead of branches
// (Google Highway kernels for SSE4 / AVX2 / AVX-512, util/simd_isa.h picks one).
//
// Clipping without branches: Sutherland-Hodgman emits, for each input vertex slot, two output
// slots (the vertex if it is inside, the edge's crossing point if the edge crosses), so every lane
// has the same number of slots. Slots a lane did not emit repeat the lane's previous emitted
// vertex (cyclically), so they add edges of length zero, whose edge integrals are exactly 0: the
// polygon's edge sum is the scalar code's, the same vertices in the same order, up to where the
// cycle starts (the order of the float additions). Batches where no lane needs a clip skip it.
//
// Accuracy against the scalar reference (tests/render/analytic_simd_test.cpp, every ISA): the
// integrals agree within 1e-6 absolute + 1e-5 relative on random and adversarial points
// (grazing, horizon-crossing, tiny, huge, behind the light; largest difference seen 1.8e-7).
// The kernels repeat the scalar float operations in the scalar order, compiled without fused
// multiply-adds (CMakeLists.txt), so most lanes are bit-identical; the others differ by where
// the edge sum of a clipped polygon starts. A lane's result does not depend on the lanes beside
// it, so every ISA gives the same bits (and the lighting pass the same image on every ISA).
// Only the rational edge form (EdgeForm::Fast, the lighting pass's) is implemented.

#include <cstddef>
#include <span>
#include <vector>

#include "penumbra/lights/area_light.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {

// The widest batch any kernel processes (AVX-512: 16 floats); arrays are padded to a multiple.
inline constexpr size_t MaxSimdLanes = 16;
inline size_t PaddedSimdCount(size_t n) { return (n + MaxSimdLanes - 1) / MaxSimdLanes * MaxSimdLanes; }

// Fills the padding of structure-of-arrays fields (each padded to PaddedSimdCount(count)) with
// the last point, so that the lanes past 'count' compute something finite and are ignored.
template <typename Fields>
void PadFields(Fields& fields, size_t count) {
  if (count == 0) return;
  for (auto& f : fields)
    for (size_t i = count; i < f.size(); ++i) f[i] = f[count - 1];
}

// A light's geometry as the kernels read it (computed once per light and frame).
struct LightGeometry {
  int count = 0;  // vertices
  float vx[MaxPolygonVertices] = {}, vy[MaxPolygonVertices] = {}, vz[MaxPolygonVertices] = {};
  float nx = 0, ny = 0, nz = 0;  // the unit normal
  float planeTolerance = 0;      // of AreaLight::Faces
  bool twoSided = false;
  // A sphere or tube: no fixed vertices; each point integrates its own polygon
  // (AreaLight::PolygonSeenFrom). A tube's ends, and its axis p1 - p0 with its length squared.
  bool sphere = false, tube = false;
  float cx = 0, cy = 0, cz = 0, radius = 0;
  float end[2][3] = {}, axis[3] = {}, axisLength2 = 0;
  float radiance[3] = {};
  // A textured rectangle: its cells' (AreaLight::TextureCells), whose U the kernel sums.
  std::vector<LightGeometry> cells;

  explicit LightGeometry(const AreaLight& light);
  LightGeometry() = default;
};

// Shading points in structure-of-arrays form: what AnalyticShader keeps per point, in float.
struct AnalyticPoints {
  // clang-format off
  enum Field {
    Px, Py, Pz,              // position, world
    T1x, T1y, T1z,           // LTC frame (T1, T2, N), world (AnalyticShader::LtcFrame)
    T2x, T2y, T2z,
    Nx, Ny, Nz,
    GnX, GnY, GnZ,           // geometric normal in the LTC frame
    Inv11, Inv13, Inv22, Inv31, Inv33,  // the specular LTC's M^-1 (cosineFromLocal)
    Hor31, Hor33,            // M's last row (m31, 0, m33): the local horizon in the cosine frame
    HasSpecular,             // 1 or 0
    DiffuseR, DiffuseG, DiffuseB,    // E_D
    SpecularR, SpecularG, SpecularB, // E_S
    LtcScale, CosineWeight,  // the specular model's (1 - w) / H and w (LtcLookup::SpecularIntegral)
    WoX, WoY, WoZ,           // wo in the LTC frame; with the next, E_S(P) (AnalyticShader::SpecularAlbedoTowards)
    F0R, F0G, F0B, F90R, F90G, F90B,
    Magnitude, LobeFresnel,  // A and B / A of the specular lobe
    FieldCount
  };
  // clang-format on
  size_t count = 0;  // points; the arrays hold PaddedSimdCount(count), the padding repeats the last
  std::vector<float> field[FieldCount];

  // Sets the size (no allocation once grown); then Set each point and Pad.
  void Resize(size_t n);
  void Set(size_t i, const AnalyticShader& shader);
  void Pad();
  const float* operator[](Field f) const { return field[f].data(); }
  Vec3f DiffuseAlbedo(size_t i) const { return {field[DiffuseR][i], field[DiffuseG][i], field[DiffuseB][i]}; }
  Vec3f SpecularAlbedo(size_t i) const { return {field[SpecularR][i], field[SpecularG][i], field[SpecularB][i]}; }
};

// Shading points as the G-buffer stores them, SoA, padded like AnalyticPoints: the input of
// SetupAnalyticSimd, read once per tile (the shading normal, its frame not yet built).
struct SurfacePoints {
  // clang-format off
  enum Field {
    Px, Py, Pz,                       // position
    Ngx, Ngy, Ngz,                    // geometric normal
    Nsx, Nsy, Nsz,                    // shading normal
    Wox, Woy, Woz,                    // towards the viewer
    Alpha,                            // GGX alpha
    DiffuseR, DiffuseG, DiffuseB,     // BsdfParams
    F0R, F0G, F0B, F90R, F90G, F90B,
    FieldCount
  };
  // clang-format on
  size_t count = 0;
  std::vector<float> field[FieldCount];

  // The G-buffer's fields of these pixels, in this order (resized and padded; no allocation
  // once grown).
  void Gather(const GBuffer& g, std::span<const uint32_t> pixels);
  // The same fields of resolved surface points (the edge pass's sub-samples).
  void Set(std::span<const SurfacePoint> points);
  const float* operator[](Field f) const { return field[f].data(); }
  Vec3f Position(size_t i) const { return {field[Px][i], field[Py][i], field[Pz][i]}; }
  Vec3f GeometricNormal(size_t i) const { return {field[Ngx][i], field[Ngy][i], field[Ngz][i]}; }
};

// AnalyticShader's constructor followed by AnalyticPoints::Set, for every point at once on
// 'isa' (Scalar: the baseline target's kernel): the LTC frame, the table lookup (bilinear, by
// gathers), M from M^-1, the horizon fraction and the lobes' albedos, in the scalar code's order
// of float operations, so the fields are bit-identical to the scalar path's
// (tests/render/analytic_simd_test.cpp). 'out' is resized to in.count.
void SetupAnalyticSimd(SimdIsa isa, const SurfacePoints& in, AnalyticPoints& out);

// The kernels' results per point, padded like AnalyticPoints.
struct AnalyticTermsSoA {
  std::vector<float> diffuseIntegral, specularIntegral;  // I_D, I_S
  std::vector<float> unshadowed[3];                      // U_l (RGB)
  void Resize(size_t padded);
};

// AnalyticShader::Shade for every point and one light on 'isa' (not Scalar: the scalar path is
// AnalyticShader itself). 'out' is resized to the padded count.
void ShadeAnalyticSimd(SimdIsa isa, const AnalyticPoints& points, const LightGeometry& light, AnalyticTermsSoA& out);

// U summed over all lights plus emission (ShadeAll) of many surface points at once, by the
// SIMD kernels on 'isa' (geometry: SceneLightGeometry) or by ShadeAll (Scalar). 'scratch'
// is reused from call to call.
struct AnalyticScratch {
  SurfacePoints surfaces;
  AnalyticPoints points;
  AnalyticTermsSoA terms;
};
void ShadePoints(const Scene& scene, std::span<const LightGeometry> geometry, SimdIsa isa,
                 std::span<const SurfacePoint> points, std::span<Vec3f> out, AnalyticScratch& scratch);
std::vector<LightGeometry> SceneLightGeometry(const Scene& scene);

}  // namespace penumbra
