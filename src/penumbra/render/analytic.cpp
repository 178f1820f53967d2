#include "penumbra/render/analytic.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "penumbra/ltc/ltc_table.h"
#include "penumbra/ltc/polygon_integral.h"
#include "penumbra/render/analytic_simd.h"
#include "penumbra/util/flush_to_zero.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/timer.h"

namespace penumbra {

AnalyticShader::AnalyticShader(const SurfacePoint& s, EdgeForm edgeForm)
    : position_(s.position), emitted_(s.emitted), edgeForm_(edgeForm) {
  const Vec3f n = s.shading.z;
  ltcFrame_ = LtcShadingFrame(n, s.wo);
  geometricNormalLtc_ = ltcFrame_.ToLocal(s.ng);
  const float cosThetaO = Clamp(Dot(n, s.wo), 0, 1);
  // Like Bsdf::EvalDiffuse: nothing when the viewer is below the shading horizon.
  diffuseAlbedo_ = cosThetaO > 0 ? s.bsdf.diffuse : Vec3f{0};
  hasSpecular_ = s.bsdf.HasSpecular() && cosThetaO > 0;
  if (hasSpecular_) {
    // The table's roughness axis is glTF roughness = sqrt(alpha).
    const LtcLookup lookup = LookupGgxLtc(std::sqrt(s.bsdf.alpha), cosThetaO);
    specularLtc_ = lookup.ltc;
    specularModel_ = lookup;
    specularAlbedo_ = lookup.SpecularAlbedo(s.bsdf.f0, s.bsdf.f90);
    woLtc_ = ltcFrame_.ToLocal(s.wo);
    f0_ = s.bsdf.f0;
    f90_ = s.bsdf.f90;
    lobeFresnel_ = lookup.magnitude > 0 ? lookup.fresnel / lookup.magnitude : 0;
  }
}

Vec3f AnalyticShader::SpecularAlbedoTowards(const ClippedLight& clipped, float specularIntegral) const {
  // The mean direction of the polygon's vertices, and its half vector with wo.
  Vec3f sum{0};
  for (int i = 0; i < clipped.count; ++i) sum += clipped.vertices[i] / Length(clipped.vertices[i]);
  const Vec3f h = sum / Length(sum) + woLtc_;
  const float cosThetaD = Clamp(Dot(woLtc_, h) / Length(h), 0, 1);
  const float x = 1 - cosThetaD, towards = x * x * x * x * x;
  const float coverage = Clamp(specularIntegral, 0, 1);
  const float k = (1 - coverage) * towards + coverage * lobeFresnel_;
  // A finite k whatever the polygon (a degenerate sum: the lobe's mean).
  const float fresnel = k >= 0 && k <= 1 ? k : lobeFresnel_;
  return (f0_ + (f90_ - f0_) * fresnel) * specularModel_.magnitude;
}

void AnalyticShader::ClipLight(const AreaLight& light, ClippedLight& clipped) const {
  clipped.count = 0;
  if (!light.Faces(position_)) return;  // behind it, or on it
  // The light's vertices relative to the shading point, in the LTC frame, on the
  // geometric normal's side.
  Vec3f relative[MaxPolygonVertices];
  int count = light.PolygonSeenFrom(position_, relative);
  for (int i = 0; i < count; ++i) relative[i] = ltcFrame_.ToLocal(relative[i]);
  const Vec3f* local = ClipToHalfSpace(relative, count, geometricNormalLtc_, clipped.vertices);
  if (local != clipped.vertices) std::copy(local, local + count, clipped.vertices);
  clipped.count = count;
}

AnalyticLightTerms AnalyticShader::Shade(const AreaLight& light, ClippedLight* clipped) const {
  AnalyticLightTerms t;
  t.diffuseAlbedo = diffuseAlbedo_;
  t.specularAlbedo = specularAlbedo_;
  if (light.Texture()) {
    // The sum over the light's cells, each of uniform radiance (AreaLight::TextureCells).
    for (const AreaLight& cell : light.TextureCells()) {
      const AnalyticLightTerms part = Shade(cell);
      t.unshadowed += part.unshadowed;
      t.diffuseIntegral += part.diffuseIntegral;
      t.specularIntegral += part.specularIntegral;
    }
    if (clipped) ClipLight(light, *clipped);
    return t;
  }
  ClippedLight own;
  ClippedLight& c = clipped ? *clipped : own;
  ClipLight(light, c);
  if (c.count < 3) return t;
  t.diffuseIntegral = ClampedCosineIntegral(c.vertices, c.count, light.TwoSided(), edgeForm_);
  if (hasSpecular_) t.specularIntegral = specularLtc_.PolygonIntegral(c.vertices, c.count, light.TwoSided(), edgeForm_);
  // The specular lobe's model: the LTC and a share of the clamped cosine (LtcLookup).
  const float specular = hasSpecular_ ? specularModel_.SpecularIntegral(t.specularIntegral, t.diffuseIntegral) : 0.0f;
  // A Fresnel that does not vary (F0 = F90: a white conductor) keeps the table's E_S.
  const bool followLight = hasSpecular_ && !(f0_.x == f90_.x && f0_.y == f90_.y && f0_.z == f90_.z);
  const Vec3f specularAlbedo = followLight ? SpecularAlbedoTowards(c, t.specularIntegral) : specularAlbedo_;
  t.unshadowed = light.Radiance() * (diffuseAlbedo_ * t.diffuseIntegral + specularAlbedo * specular);
  return t;
}

Vec3f AnalyticShader::ShadeAll(const Scene& scene) const {
  Vec3f sum = emitted_;
  for (const AreaLight& light : scene.lights) sum += Shade(light).unshadowed;
  return sum;
}

void ShadePoints(const Scene& scene, std::span<const LightGeometry> geometry, SimdIsa isa,
                 std::span<const SurfacePoint> points, std::span<Vec3f> out, AnalyticScratch& scratch) {
  if (isa == SimdIsa::Scalar) {
    for (size_t k = 0; k < points.size(); ++k) out[k] = AnalyticShader(points[k]).ShadeAll(scene);
    return;
  }
  // The SIMD set-up (AnalyticShader's constructor for every point), then every light over all
  // points, in ShadeAll's order of sums.
  const size_t n = points.size();
  scratch.surfaces.Set(points);
  SetupAnalyticSimd(isa, scratch.surfaces, scratch.points);
  for (size_t k = 0; k < n; ++k) out[k] = points[k].emitted;
  for (const LightGeometry& light : geometry) {
    ShadeAnalyticSimd(isa, scratch.points, light, scratch.terms);
    const auto& u = scratch.terms.unshadowed;
    for (size_t k = 0; k < n; ++k) out[k] += Vec3f{u[0][k], u[1][k], u[2][k]};
  }
}

std::vector<LightGeometry> SceneLightGeometry(const Scene& scene) {
  std::vector<LightGeometry> geometry;
  for (const AreaLight& light : scene.lights) geometry.emplace_back(light);
  return geometry;
}

Image RenderAnalytic(const Scene& scene, const GBuffer& g, RenderStats& stats, SimdIsa isa) {
  const auto start = std::chrono::steady_clock::now();
  Image image(g.width, g.height, 3);
  const std::vector<LightGeometry> geometry = SceneLightGeometry(scene);
  // Per thread, reused from tile to tile.
  struct TileWork {
    std::vector<uint32_t> pixel;
    std::vector<SurfacePoint> surface;
    std::vector<Vec3f> sum;
    AnalyticScratch scratch;
    SurfacePoints points;
  };
  tbb::enumerable_thread_specific<TileWork> workers;
  ParallelForTiles(g.width, g.height, 16, [&](const Tile& tile) {
    const FlushToZeroScope ftz;
    TileWork& w = workers.local();
    w.pixel.clear();
    for (int y = tile.y0; y < tile.y1; ++y)
      for (int x = tile.x0; x < tile.x1; ++x)
        if (g.valid[g.Index(x, y)]) w.pixel.push_back(uint32_t(g.Index(x, y)));
    const size_t n = w.pixel.size();
    w.sum.resize(n);
    if (isa == SimdIsa::Scalar) {
      w.surface.clear();
      for (const uint32_t i : w.pixel) w.surface.push_back(g.Surface(i));
      ShadePoints(scene, geometry, isa, w.surface, w.sum, w.scratch);
    } else {
      // The set-up and U of every light by the kernels, emission added.
      w.points.Gather(g, w.pixel);
      SetupAnalyticSimd(isa, w.points, w.scratch.points);
      for (size_t k = 0; k < n; ++k) w.sum[k] = g.emitted[w.pixel[k]];
      for (const LightGeometry& light : geometry) {
        ShadeAnalyticSimd(isa, w.scratch.points, light, w.scratch.terms);
        const auto& u = w.scratch.terms.unshadowed;
        for (size_t k = 0; k < n; ++k) w.sum[k] += Vec3f{u[0][k], u[1][k], u[2][k]};
      }
    }
    for (size_t k = 0; k < n; ++k)
      image.SetRgb(int(w.pixel[k] % uint32_t(g.width)), int(w.pixel[k] / uint32_t(g.width)), w.sum[k]);
  });
  stats.passes.push_back({"analytic", MillisecondsSince(start)});
  return image;
}

}  // namespace penumbra
