#include "penumbra/render/light_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "penumbra/math/constants.h"

#include <stdexcept>
#include "penumbra/render/lighting.h"

namespace penumbra {

LightSelection ParseLightSelection(const std::string& name) {
  if (name == "power") return LightSelection::Power;
  if (name == "analytic") return LightSelection::Analytic;
  throw std::invalid_argument("unknown light selection '" + name + "' (power, analytic)");
}

const char* LightSelectionName(LightSelection selection) {
  return selection == LightSelection::Power ? "power" : "analytic";
}

namespace {
// Y(U_l) as a weight: negative or non-finite values (never expected of the LTC terms) count 0.
float UnshadowedWeight(float u) { return u > 0 && u < std::numeric_limits<float>::max() ? u : 0.0f; }
}  // namespace

void LightPmf::Build(const Scene& scene, Vec3f p, Vec3f ng) {
  const size_t n = scene.lights.size();
  probability_.assign(n, 0.0f);
  solidAngle_.assign(n, 0.0f);
  candidates_.clear();
  cumulative_.clear();

  // Luminance x solid angle, tiny but non-zero where that rounds to 0.
  float total = 0;
  for (size_t i = 0; i < n; ++i) {
    const AreaLight& light = scene.lights[i];
    if (!(MaxComponent(light.MeanRadiance()) > 0) || !LightCanReach(light, p, ng)) continue;
    solidAngle_[i] = light.SolidAngle(p);
    float w = Luminance(light.MeanRadiance()) * solidAngle_[i];
    if (!(w > 0)) w = 1e-12f;
    probability_[i] = w;
    total += w;
    candidates_.push_back(int(i));
  }
  if (candidates_.empty()) return;
  float acc = 0;
  for (int i : candidates_) {
    probability_[i] /= total;
    acc += probability_[i];
    cumulative_.push_back(acc);
  }
  // Normalise the rounding away, so that Probability() is the frequency Sample() realises.
  for (int i : candidates_) probability_[i] /= acc;
  for (float& c : cumulative_) c /= acc;
}

std::optional<LightChoice> LightPmf::Sample(float u) const {
  if (candidates_.empty()) return std::nullopt;
  // The first candidate whose cumulative probability exceeds u; rounding past the last one
  // takes the last.
  size_t k = size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin());
  k = std::min(k, candidates_.size() - 1);
  const int light = candidates_[k];
  return LightChoice{light, probability_[light], solidAngle_[light]};
}

float AnalyticSpecularProbability(float albedoProbability, float unshadowedTotal, float unshadowedDiffuse) {
  if (!(albedoProbability > 0 && albedoProbability < 1) || !(unshadowedTotal > 0)) return albedoProbability;
  const float analytic = Clamp(1 - unshadowedDiffuse / unshadowedTotal, 0, 1);
  return (1 - AnalyticSelectionFloor) * analytic + AnalyticSelectionFloor * albedoProbability;
}

void ComputeUnshadowedTerms(const Scene& scene, std::span<const LightGeometry> geometry, SimdIsa isa,
                            std::span<const SurfacePoint> points, UnshadowedTerms& out, UnshadowedScratch& scratch) {
  std::vector<int> all(scene.lights.size());
  for (size_t l = 0; l < all.size(); ++l) all[l] = int(l);
  ComputeUnshadowedTerms(scene, geometry, isa, points, all, out, scratch);
}

void ComputeUnshadowedTerms(const Scene& scene, std::span<const LightGeometry> geometry, SimdIsa isa,
                            std::span<const SurfacePoint> points, std::span<const int> lights, UnshadowedTerms& out,
                            UnshadowedScratch& scratch) {
  const size_t m = lights.size(), n = points.size();
  out.unshadowed.assign(n * m, 0.0f);
  out.diffuse.assign(n, 0.0f);
  if (n == 0 || m == 0) return;
  scratch.shader.clear();
  for (const SurfacePoint& sp : points) scratch.shader.emplace_back(sp);
  if (isa != SimdIsa::Scalar) {
    scratch.points.Resize(n);
    for (size_t k = 0; k < n; ++k) scratch.points.Set(k, scratch.shader[k]);
    scratch.points.Pad();
  }
  for (size_t j = 0; j < m; ++j) {
    const AreaLight& light = scene.lights[lights[j]];
    // Cull the lights that reach none of the points (a few dot products against the kernel's
    // hundreds of operations per point).
    bool reaches = false;
    for (size_t k = 0; k < n && !reaches; ++k) reaches = LightCanReach(light, points[k].position, points[k].ng);
    if (!reaches) continue;
    if (isa == SimdIsa::Scalar) {
      for (size_t k = 0; k < n; ++k) {
        const AnalyticLightTerms t = scratch.shader[k].Shade(light);
        out.unshadowed[k * m + j] = Luminance(t.unshadowed);
        out.diffuse[k] += Luminance(light.MeanRadiance() * t.diffuseAlbedo) * t.diffuseIntegral;
      }
      continue;
    }
    ShadeAnalyticSimd(isa, scratch.points, geometry[lights[j]], scratch.terms);
    const auto& u = scratch.terms.unshadowed;
    for (size_t k = 0; k < n; ++k) {
      out.unshadowed[k * m + j] = Luminance(Vec3f{u[0][k], u[1][k], u[2][k]});
      out.diffuse[k] +=
          Luminance(light.MeanRadiance() * scratch.shader[k].DiffuseAlbedo()) * scratch.terms.diffuseIntegral[k];
    }
  }
}

namespace {

// Whether some point of the box [lo, hi] lies in front of the light's plane (either side for a
// two-sided light): the box's extreme corner along the normal. A sphere or tube lights all around.
bool LightCanReachBox(const AreaLight& light, Vec3f lo, Vec3f hi) {
  if (!light.Planar()) return true;
  const Vec3f n = light.Normal(), v = light.Vertices()[0];
  const Vec3f front{n.x > 0 ? hi.x : lo.x, n.y > 0 ? hi.y : lo.y, n.z > 0 ? hi.z : lo.z};
  const Vec3f back{n.x > 0 ? lo.x : hi.x, n.y > 0 ? lo.y : hi.y, n.z > 0 ? lo.z : hi.z};
  const float tolerance = light.PlaneTolerance();
  return Dot(n, front - v) > tolerance || (light.TwoSided() && Dot(n, back - v) < -tolerance);
}

// The analytic pmf's floor weight: luminance x the point-light solid angle of the centroid,
// min(2 pi, A |cos| / d^2) (a sphere or tube: its FacingArea / d^2), tiny but non-zero where that rounds to 0.
float CentroidFloorWeight(const AreaLight& light, Vec3f p) {
  const Vec3f toPoint = p - light.Centroid();
  const float d2 = LengthSquared(toPoint);
  const float projected = !light.Planar() ? light.FacingArea() * std::sqrt(d2)
                                          : light.FacingArea() * std::abs(Dot(light.Normal(), toPoint));
  const float omega = d2 > 0 ? std::min(TwoPi, projected / (d2 * std::sqrt(d2))) : TwoPi;
  const float w = Luminance(light.MeanRadiance()) * omega;
  return w > 0 && std::isfinite(w) ? w : 1e-12f;
}

// The uncalibrated point-light estimate Y(L) A cos(theta_l) cos(theta_p) / d^2 of a light's
// centroid c (normal n; a sphere's or tube's is zero: cos(theta_l) = 1, A its FacingArea) at p.
float PointLightEstimate(Vec3f c, Vec3f n, bool twoSided, float scale, Vec3f p, Vec3f ng) {
  const Vec3f d = c - p;
  const float d2 = LengthSquared(d);
  if (!(d2 > 0)) return 0;
  const float cosLight = LengthSquared(n) == 0 ? std::sqrt(d2)
                         : twoSided            ? std::abs(Dot(n, d))
                                               : std::max(-Dot(n, d), 0.0f);
  const float cosPoint = std::max(Dot(ng, d), 0.0f);
  return scale * cosLight * cosPoint / (d2 * d2);
}
}  // namespace

float TileLightList::TailWeight(size_t j, Vec3f p, Vec3f ng) const {
  return PointLightEstimate(tailCentroid[j], tailNormal[j], tailTwoSided[j], tailScale[j], p, ng);
}

float TileLightList::ExactFloor(size_t j, Vec3f p, Vec3f ng) const {
  const AreaLight& light = scene->lights[candidates[j]];
  if (!LightCanReach(light, p, ng)) return 0.0f;
  return floorWeight[j];
}

float TileLightList::Probability(size_t k, Vec3f p, Vec3f ng, float analyticTotal, float floorTotal, int light) const {
  const int s = slot[light];
  if (s < 0 || !(floorTotal > 0)) return 0;
  const bool isExact = s < exactCount;
  const float f = isExact ? ExactFloor(size_t(s), p, ng) : floorWeight[size_t(s)];
  if (!(analyticTotal > 0)) return f / floorTotal;
  const float a = isExact ? exact.unshadowed[k * size_t(exactCount) + s] : TailWeight(size_t(s - exactCount), p, ng);
  return (1 - floorShare) * a / analyticTotal + floorShare * f / floorTotal;
}

void BuildTileLightList(const Scene& scene, std::span<const LightGeometry> geometry, SimdIsa isa,
                        std::span<const SurfacePoint> points, int exactLights, float floor, TileLightList& out,
                        UnshadowedScratch& scratch) {
  const size_t lightCount = scene.lights.size(), n = points.size();
  out.candidates.clear();
  out.slot.assign(lightCount, -1);
  out.floorWeight.clear();
  out.tailFloorCumulative.clear();
  out.tailFloorTotal = 0;
  out.floorShare = floor;
  out.scene = &scene;
  out.exactCount = 0;
  out.exact.unshadowed.clear();
  out.exact.diffuse.assign(n, 0.0f);
  out.tailCentroid.clear();
  out.tailNormal.clear();
  out.tailScale.clear();
  out.tailTwoSided.clear();
  if (n == 0) return;

  Vec3f lo = points[0].position, hi = lo, mean{0, 0, 0};
  for (const SurfacePoint& sp : points) {
    lo = Min(lo, sp.position);
    hi = Max(hi, sp.position);
    mean += sp.position;
  }
  mean = mean * (1 / float(n));
  for (size_t l = 0; l < lightCount; ++l) {
    const AreaLight& light = scene.lights[l];
    if (MaxComponent(light.MeanRadiance()) > 0 && LightCanReachBox(light, lo, hi)) out.candidates.push_back(int(l));
  }
  const size_t m = out.candidates.size();
  if (m == 0) return;

  // Rank by the largest Y(U_l) at representative points (all exact when K covers every
  // candidate), and calibrate the tail's estimates there.
  out.exactCount = int(std::min<size_t>(m, size_t(std::max(exactLights, 1))));
  if (size_t(out.exactCount) < m) {
    const size_t r = std::min<size_t>(n, TileRepresentatives);
    out.representativePoints.clear();
    for (size_t i = 0; i < r; ++i) out.representativePoints.push_back(points[(2 * i + 1) * n / (2 * r)]);
    ComputeUnshadowedTerms(scene, geometry, isa, out.representativePoints, out.candidates, out.representativeTerms,
                           scratch);
    out.rankKey.assign(m, 0.0f);
    std::vector<float>& analyticSum = out.analyticSum;
    std::vector<float>& estimateSum = out.estimateSum;
    analyticSum.assign(m, 0.0f);
    estimateSum.assign(m, 0.0f);
    for (size_t j = 0; j < m; ++j) {
      const AreaLight& light = scene.lights[out.candidates[j]];
      const float scale = Luminance(light.MeanRadiance()) * light.FacingArea();
      for (size_t i = 0; i < r; ++i) {
        const float u = UnshadowedWeight(out.representativeTerms.unshadowed[i * m + j]);
        out.rankKey[j] = std::max(out.rankKey[j], u);
        analyticSum[j] += u;
        const SurfacePoint& sp = out.representativePoints[i];
        estimateSum[j] +=
            PointLightEstimate(light.Centroid(), light.Normal(), light.TwoSided(), scale, sp.position, sp.ng);
      }
    }
    // Order candidates by key, descending; ties by light index, so the list is deterministic.
    out.order.resize(m);
    for (size_t j = 0; j < m; ++j) out.order[j] = int(j);
    std::sort(out.order.begin(), out.order.end(),
              [&](int a, int b) { return out.rankKey[a] != out.rankKey[b] ? out.rankKey[a] > out.rankKey[b] : a < b; });
    std::vector<int>& ranked = out.ranked;
    ranked.resize(m);
    for (size_t j = 0; j < m; ++j) ranked[j] = out.candidates[out.order[j]];
    for (size_t j = size_t(out.exactCount); j < m; ++j) {
      const int o = out.order[j];
      const AreaLight& light = scene.lights[ranked[j]];
      const float c = estimateSum[o] > 0 ? analyticSum[o] / estimateSum[o] : 0.0f;
      out.tailCentroid.push_back(light.Centroid());
      out.tailNormal.push_back(light.Normal());
      out.tailTwoSided.push_back(light.TwoSided());
      const float scale = c * Luminance(light.MeanRadiance()) * light.FacingArea();
      out.tailScale.push_back(std::isfinite(scale) ? scale : 0.0f);
    }
    out.candidates.swap(ranked);
  }
  for (size_t j = 0; j < m; ++j) out.slot[out.candidates[j]] = int(j);

  // The floor's weights, once per tile.
  for (size_t j = 0; j < m; ++j) {
    out.floorWeight.push_back(CentroidFloorWeight(scene.lights[out.candidates[j]], mean));
    if (j < size_t(out.exactCount)) continue;
    out.tailFloorTotal += out.floorWeight.back();
    out.tailFloorCumulative.push_back(out.tailFloorTotal);
  }

  // The exact terms at every point.
  ComputeUnshadowedTerms(scene, geometry, isa, points,
                         std::span<const int>(out.candidates.data(), size_t(out.exactCount)), out.exact, scratch);
  for (float& u : out.exact.unshadowed) u = UnshadowedWeight(u);
}

TilePointPmf::TilePointPmf(const TileLightList& list, size_t k, Vec3f p, Vec3f ng, std::vector<float>& tailCumulative,
                           std::vector<float>& pointFloor)
    : list_(list), k_(k), p_(p), ng_(ng), tailCumulative_(tailCumulative), pointFloor_(pointFloor) {
  tailCumulative.clear();
  pointFloor.clear();
  if (list.candidates.empty()) return;
  for (int j = 0; j < list.exactCount; ++j) {
    pointFloor.push_back(list.ExactFloor(size_t(j), p, ng));
    exactFloor_ += pointFloor.back();
  }
  floorTotal_ = exactFloor_ + list.tailFloorTotal;
  const float* a = Exact();
  for (int j = 0; j < list.exactCount; ++j) exactTotal_ += a[j];
  float acc = exactTotal_;
  for (size_t j = 0; j < list.tailScale.size(); ++j) {
    acc += list.TailWeight(j, p, ng);
    tailCumulative.push_back(acc);
  }
  analyticTotal_ = acc;
  if (!(analyticTotal_ > 0 && std::isfinite(analyticTotal_))) analyticTotal_ = 0;
}

float TilePointPmf::Probability(int light) const {
  // TileLightList::Probability's formula, with this point's floor weights at hand.
  const TileLightList& t = list_;
  const int s = t.slot[light];
  if (s < 0 || !(floorTotal_ > 0)) return 0;
  const bool isExact = s < t.exactCount;
  const float f = isExact ? pointFloor_[size_t(s)] : t.floorWeight[size_t(s)];
  if (!(analyticTotal_ > 0)) return f / floorTotal_;
  const float a = isExact ? Exact()[s] : t.TailWeight(size_t(s - t.exactCount), p_, ng_);
  return (1 - t.floorShare) * a / analyticTotal_ + t.floorShare * f / floorTotal_;
}

std::optional<TileLightChoice> TilePointPmf::Sample(float u) const {
  if (Empty()) return std::nullopt;
  // One cumulative distribution over the candidates in list order (exact ones, then the tail),
  // as LightPmf's: each light owns one interval of u, which keeps the stratification of u.
  const TileLightList& t = list_;
  const bool analytic = analyticTotal_ > 0;
  const float analyticScale = analytic ? (1 - t.floorShare) / analyticTotal_ : 0.0f;
  const float floorScale = (analytic ? t.floorShare : 1.0f) / floorTotal_;
  const float* a = Exact();
  const int exact = t.exactCount;
  const float exactFloor = exactFloor_;
  // The cumulative probability up to and including the tail's entry j.
  const auto tailCumulative = [&](size_t j) {
    return analyticScale * tailCumulative_[j] + floorScale * (exactFloor + t.tailFloorCumulative[j]);
  };
  int slot = -1;
  const float exactEnd = analyticScale * exactTotal_ + floorScale * exactFloor;
  if (tailCumulative_.empty() || u < exactEnd) {
    float acc = 0;
    for (int j = 0; j < exact; ++j) {
      acc += analyticScale * a[j] + floorScale * pointFloor_[j];
      if (u < acc) {
        slot = j;
        break;
      }
    }
  }
  if (slot < 0 && !tailCumulative_.empty()) {
    // The first tail entry whose cumulative probability exceeds u (the cumulative is monotone).
    size_t lo = 0, hi = tailCumulative_.size() - 1;
    while (lo < hi) {
      const size_t mid = (lo + hi) / 2;
      if (u < tailCumulative(mid)) hi = mid;
      else lo = mid + 1;
    }
    slot = exact + int(lo);
  }
  if (slot < 0) slot = int(t.candidates.size()) - 1;  // rounding past the end
  // Rounding can land on a light of probability 0: take the nearest one before it that has some.
  while (slot > 0 && !(Probability(t.candidates[slot]) > 0)) --slot;
  const int light = t.candidates[slot];
  return TileLightChoice{light, Probability(light)};
}

}  // namespace penumbra
