#pragma once
// Choosing one light per sample for next-event estimation in the reference renderer.
//
// Two probability mass functions over the scene's lights at a shading point:
//   power     p_l proportional to luminance(L_l) x solid angle of l, blind to the BSDF
//             (LightPmf);
//   analytic  p_l = (1 - e) Y(U_l) / sum_k Y(U_k) + e p_floor,l (TileLightList, below),
// Y the luminance and U_l the light's unshadowed shading in closed form (the LTC terms of
// AnalyticShader: diffuse and GGX lobes, Heitz et al. 2016), which already weighs the BSDF,
// the cosine and the light's shape. The floor, with share e = AnalyticSelectionFloor, is the
// power pmf with each solid angle replaced by that of a point-like light of the same area at
// the centroid, min(2 pi, A cos(theta_c) / d_c^2) (the exact solid angles, an arctangent per
// polygon edge, cost more than the LTC terms where lights are many): the LTC is approximate
// (and U_l is 0 where it clips a light that the true BSDF still sees), so every light that
// can send anything to the point keeps a non-zero probability and the estimator stays
// unbiased.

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

// The power pmf at one shading point: 0 exactly for the lights that face away from the point or
// lie entirely below its geometric horizon (LightCanReach). Build() once per point, then
// Sample() and Probability() as often as needed; reused from point to point without allocating
// once it has grown to the light count.
class LightPmf {
 public:
  void Build(const Scene& scene, Vec3f p, Vec3f ng);
  // No light can reach the point.
  bool Empty() const { return candidates_.empty(); }
  // The light whose cumulative interval holds u in [0, 1).
  std::optional<LightChoice> Sample(float u) const;
  float Probability(int light) const { return probability_[light]; }
  // The solid angle of a candidate light at the point.
  float SolidAngle(int light) const { return solidAngle_[light]; }
  // The lights with a non-zero probability, in index order.
  std::span<const int> Candidates() const { return candidates_; }

 private:
  std::vector<float> probability_, cumulative_;  // cumulative_: over candidates_
  std::vector<float> solidAngle_;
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
// The same for the listed lights only: out.unshadowed[k * lights.size() + j] is Y(U) of light
// lights[j] at point k, and out.diffuse sums over the listed lights.
void ComputeUnshadowedTerms(const Scene& scene, std::span<const LightGeometry> geometry, SimdIsa isa,
                            std::span<const SurfacePoint> points, std::span<const int> lights, UnshadowedTerms& out,
                            UnshadowedScratch& scratch);

// Tile light lists: the analytic pmf for all the shading points of a tile (one sample index of
// one 16 x 16 pixel tile) from one list, so that the LTC terms are computed at every point for a
// bounded number of lights only.
//   - Candidates: the lights with radiance that can reach the tile (the bounding box of its points
//     is not entirely behind a one-sided light's plane). A conservative test: a candidate may be
//     unable to light some of the points, which then draw it in vain, but no light that can
//     light a point is left out, so the estimator stays unbiased.
//   - Ranking: by the largest Y(U_l) over up to TileRepresentatives points spread over the tile.
//     The first K = min(exactLights, candidates) lights get Y(U_l) at every point (exact terms,
//     the SIMD kernels). The others (the tail) get a point-light estimate at each point,
//     c_l Y(L_l) A_l cos(theta_l) cos(theta_p) / d^2 from the light's centroid, calibrated per
//     tile by c_l = sum of Y(U_l) / sum of the uncalibrated estimate over the representative
//     points (so that a glossy lobe's preference carries over on average).
//   - Floor: luminance x the point-light solid angle of the light's centroid seen from the mean
//     of the points (as LightPmf's floor, once per tile), and for the exact lights 0 at the
//     points that LightCanReach says they cannot reach.
//   p_l(point) = (1 - e) a_l / sum_k a_k + e f_l / sum_k f_k,
// a_l the exact term or the tail estimate (the floor alone where all a are 0). Per point that is
// K LTC terms and a few multiplications per tail light.
inline constexpr int TileRepresentatives = 8;
// K: measured on the 64- and 256-light halls (docs/methods.md, "Tile light lists").
inline constexpr int DefaultExactLights = 32;

struct TileLightList {
  std::vector<int> candidates;  // ranked, exact ones first
  int exactCount = 0;
  std::vector<int> slot;                   // per scene light: its index in candidates, or -1
  std::vector<float> floorWeight;          // per candidate
  std::vector<float> tailFloorCumulative;  // per candidate after the exact ones
  float tailFloorTotal = 0, floorShare = AnalyticSelectionFloor;
  const Scene* scene = nullptr;
  UnshadowedTerms exact;  // unshadowed[k * exactCount + j] for candidate j; diffuse[k] over them
  // The tail's point-light estimates, per candidate after the exact ones.
  std::vector<Vec3f> tailCentroid, tailNormal;
  std::vector<float> tailScale;  // c_l Y(L_l) A_l
  std::vector<uint8_t> tailTwoSided;

  // The tail estimate a_l of tail entry j (candidate exactCount + j) at a point.
  float TailWeight(size_t j, Vec3f p, Vec3f ng) const;
  // The floor weight f_l of exact candidate j at a point.
  float ExactFloor(size_t j, Vec3f p, Vec3f ng) const;
  // p_l at point k (position p, geometric normal ng) whose sums of a and f are given.
  float Probability(size_t k, Vec3f p, Vec3f ng, float analyticTotal, float floorTotal, int light) const;

  // Scratch of the ranking (kept from tile to tile, so that building allocates nothing once
  // grown).
  std::vector<float> rankKey, analyticSum, estimateSum;
  std::vector<int> order, ranked;
  std::vector<SurfacePoint> representativePoints;
  UnshadowedTerms representativeTerms;
};
void BuildTileLightList(const Scene& scene, std::span<const LightGeometry> geometry, SimdIsa isa,
                        std::span<const SurfacePoint> points, int exactLights, float floor, TileLightList& out,
                        UnshadowedScratch& scratch);

struct TileLightChoice {
  int light = -1;
  float probability = 0;
};

// The pmf of point k of a tile list. 'tailCumulative' and 'pointFloor' are scratch for the
// tail's estimates and the exact lights' floor weights at the point (no allocation once grown);
// the list and the scratch must outlive the pmf.
class TilePointPmf {
 public:
  TilePointPmf(const TileLightList& list, size_t k, Vec3f p, Vec3f ng, std::vector<float>& tailCumulative,
               std::vector<float>& pointFloor);
  // No candidate can reach the point.
  bool Empty() const { return !(floorTotal_ > 0); }
  // The light whose interval of the mixture holds u in [0, 1).
  std::optional<TileLightChoice> Sample(float u) const;
  // Equals list.Probability(k, p, ng, AnalyticTotal(), FloorTotal(), light).
  float Probability(int light) const;
  // sum_l a_l and sum_l f_l: what TileLightList::Probability needs for this point later.
  float AnalyticTotal() const { return analyticTotal_; }
  float FloorTotal() const { return floorTotal_; }
  // sum_l Y(U_l) over the exact lights and its diffuse share (for the BSDF's lobe choice).
  float ExactTotal() const { return exactTotal_; }
  float ExactDiffuse() const { return list_.exact.diffuse[k_]; }

 private:
  const float* Exact() const { return list_.exact.unshadowed.data() + k_ * size_t(list_.exactCount); }
  const TileLightList& list_;
  size_t k_;
  Vec3f p_, ng_;
  const std::vector<float>& tailCumulative_;
  const std::vector<float>& pointFloor_;
  float exactTotal_ = 0, analyticTotal_ = 0, exactFloor_ = 0, floorTotal_ = 0;
};

}  // namespace penumbra
