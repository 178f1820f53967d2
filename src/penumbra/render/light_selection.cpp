#include "penumbra/render/light_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "penumbra/math/constants.h"

#include "penumbra/render/lighting.h"
#include <stdexcept>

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

void LightPmf::Build(const Scene& scene, Vec3f p, Vec3f ng, std::span<const float> unshadowed, float floor) {
  const size_t n = scene.lights.size();
  scene_ = &scene;
  p_ = p;
  probability_.assign(n, 0.0f);
  solidAngle_.assign(n, unshadowed.empty() ? 0.0f : -1.0f);
  candidates_.clear();
  cumulative_.clear();

  // The power weights: luminance x solid angle (exact, or for the floor the centroid's
  // point-light estimate), tiny but non-zero where that rounds to 0.
  float powerTotal = 0, analyticTotal = 0;
  for (size_t i = 0; i < n; ++i) {
    const PolygonLight& light = scene.lights[i];
    if (!(MaxComponent(light.Radiance()) > 0) || !LightCanReach(light, p, ng)) continue;
    float omega;
    if (unshadowed.empty()) {
      omega = solidAngle_[i] = light.SolidAngle(p);
    } else {
      const Vec3f toPoint = p - light.Centroid();
      const float d2 = LengthSquared(toPoint);
      omega = std::min(TwoPi, light.Area() * std::abs(Dot(light.Normal(), toPoint)) / (d2 * std::sqrt(d2)));
    }
    float w = Luminance(light.Radiance()) * omega;
    if (!(w > 0)) w = 1e-12f;
    probability_[i] = w;
    powerTotal += w;
    if (!unshadowed.empty()) analyticTotal += UnshadowedWeight(unshadowed[i]);
    candidates_.push_back(int(i));
  }
  if (candidates_.empty()) return;

  // p_l = (1 - e) Y(U_l) / sum Y(U) + e p_floor,l (the floor alone where U is 0 everywhere).
  const bool analytic = !unshadowed.empty() && analyticTotal > 0 && std::isfinite(analyticTotal);
  const float powerShare = analytic ? floor / powerTotal : 1 / powerTotal;
  const float analyticShare = analytic ? (1 - floor) / analyticTotal : 0;
  float acc = 0;
  for (int i : candidates_) {
    const float u = analytic ? UnshadowedWeight(unshadowed[i]) : 0.0f;
    probability_[i] = probability_[i] * powerShare + u * analyticShare;
    acc += probability_[i];
    cumulative_.push_back(acc);
  }
  // Normalise the rounding away, so that Probability() is the frequency Sample() realises.
  for (int i : candidates_) probability_[i] /= acc;
  for (float& c : cumulative_) c /= acc;
}

float LightPmf::SolidAngle(int light) const {
  if (solidAngle_[light] < 0) solidAngle_[light] = scene_->lights[light].SolidAngle(p_);
  return solidAngle_[light];
}

std::optional<LightChoice> LightPmf::Sample(float u) const {
  if (candidates_.empty()) return std::nullopt;
  // The first candidate whose cumulative probability exceeds u; rounding past the last one
  // takes the last.
  size_t k = size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin());
  k = std::min(k, candidates_.size() - 1);
  const int light = candidates_[k];
  return LightChoice{light, probability_[light], SolidAngle(light)};
}

float AnalyticSpecularProbability(float albedoProbability, float unshadowedTotal, float unshadowedDiffuse) {
  if (!(albedoProbability > 0 && albedoProbability < 1) || !(unshadowedTotal > 0)) return albedoProbability;
  const float analytic = Clamp(1 - unshadowedDiffuse / unshadowedTotal, 0, 1);
  return (1 - AnalyticSelectionFloor) * analytic + AnalyticSelectionFloor * albedoProbability;
}

void ComputeUnshadowedTerms(const Scene& scene, std::span<const LightGeometry> geometry, SimdIsa isa,
                            std::span<const SurfacePoint> points, UnshadowedTerms& out, UnshadowedScratch& scratch) {
  const size_t lights = scene.lights.size(), n = points.size();
  out.unshadowed.assign(n * lights, 0.0f);
  out.diffuse.assign(n, 0.0f);
  if (n == 0) return;
  scratch.shader.clear();
  for (const SurfacePoint& sp : points) scratch.shader.emplace_back(sp);
  if (isa != SimdIsa::Scalar) {
    scratch.points.Resize(n);
    for (size_t k = 0; k < n; ++k) scratch.points.Set(k, scratch.shader[k]);
    scratch.points.Pad();
  }
  for (size_t l = 0; l < lights; ++l) {
    const PolygonLight& light = scene.lights[l];
    // Cull the lights that reach none of the points (a few dot products against the kernel's
    // hundreds of operations per point).
    bool reaches = false;
    for (size_t k = 0; k < n && !reaches; ++k) reaches = LightCanReach(light, points[k].position, points[k].ng);
    if (!reaches) continue;
    if (isa == SimdIsa::Scalar) {
      for (size_t k = 0; k < n; ++k) {
        const AnalyticLightTerms t = scratch.shader[k].Shade(light);
        out.unshadowed[k * lights + l] = Luminance(t.unshadowed);
        out.diffuse[k] += Luminance(light.Radiance() * t.diffuseAlbedo) * t.diffuseIntegral;
      }
      continue;
    }
    ShadeAnalyticSimd(isa, scratch.points, geometry[l], scratch.terms);
    const auto& u = scratch.terms.unshadowed;
    for (size_t k = 0; k < n; ++k) {
      out.unshadowed[k * lights + l] = Luminance(Vec3f{u[0][k], u[1][k], u[2][k]});
      out.diffuse[k] +=
          Luminance(light.Radiance() * scratch.shader[k].DiffuseAlbedo()) * scratch.terms.diffuseIntegral[k];
    }
  }
}

}  // namespace penumbra
