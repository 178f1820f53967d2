#include "penumbra/render/reference.h"

#include <tbb/enumerable_thread_specific.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/math/sampler.h"
#include "penumbra/render/analytic_simd.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/light_selection.h"
#include "penumbra/render/surface.h"
#include "penumbra/util/flush_to_zero.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/progress.h"
#include "penumbra/util/timer.h"

namespace penumbra {

namespace {

constexpr int TileSize = 16;
// Above this many lights a BSDF direction is traced to its closest hit rather than intersected
// with every light's polygon (docs/methods.md, "Tile light lists").
constexpr size_t ClosestHitLights = 8;

float MisWeight(MisHeuristic h, float pdfThis, float pdfOther) {
  // Written with the ratio, so that huge pdfs (area-sampled lights at grazing angles)
  // cannot overflow to inf / inf.
  const float r = pdfOther / pdfThis;
  return h == MisHeuristic::Power ? 1 / (1 + r * r) : 1 / (1 + r);
}

// The BSDF strategy: the specular lobe (GGX visible normals) with probability 'specular', else
// the diffuse one (cosine); Bsdf::Sample with its lobe probability replaced.
struct LobeMixture {
  const Bsdf& bsdf;
  float specular;

  float PDF(Vec3f wo, Vec3f wi) const {
    float pdf = 0;
    if (specular > 0) pdf += specular * bsdf.SpecularPDF(wo, wi);
    if (specular < 1) pdf += (1 - specular) * bsdf.DiffusePDF(wi);
    return pdf;
  }
  std::optional<BsdfSample> Sample(Vec3f wo, float uLobe, Vec2f u) const {
    if (wo.z <= 0 || (specular <= 0 && Luminance(bsdf.Params().diffuse) <= 0)) return std::nullopt;
    const Vec3f wi = uLobe < specular ? bsdf.SampleSpecular(wo, u) : bsdf.SampleDiffuse(u);
    if (wi.z <= 0) return std::nullopt;
    const float pdf = PDF(wo, wi);
    if (!(pdf > 0)) return std::nullopt;
    return BsdfSample{wi, bsdf.Eval(wo, wi), pdf};
  }
};

// A BSDF direction traced to its closest hit: its point (index into the tile's surfaces),
// f cos / pdf, and the pdf for the MIS weight.
struct BsdfRaySample {
  uint32_t point;
  Vec3f value;
  float pdf;
};

// Per-thread buffers for one tile and one sample index, reused from tile to tile.
struct TileWork {
  std::vector<Ray> cameraRays;
  std::vector<RayHit> hits;
  std::vector<uint32_t> pixelOf;  // pixel index (in the image) of each camera ray
  std::vector<Ray> shadowRays;
  std::vector<Vec3f> shadowValue;
  std::vector<uint32_t> shadowPixel;
  std::vector<uint8_t> occluded;
  std::vector<SurfacePoint> surfaces;
  std::vector<uint32_t> surfacePixel;  // pixel index of each surface
  TileLightList lights;                // of the surfaces (analytic selection)
  UnshadowedScratch unshadowedScratch;
  LightPmf pmf;                                   // power selection
  std::vector<float> powerProbability;            // [point * lights + light], power selection with shadows
  std::vector<float> analyticTotal, floorTotal;   // per point, analytic selection with shadows
  std::vector<float> tailCumulative, pointFloor;  // TilePointPmf's scratch
  std::vector<Ray> bsdfRays;
  std::vector<RayHit> bsdfHits;
  std::vector<BsdfRaySample> bsdfSamples;
  uint64_t cameraRayCount = 0, shadowRayCount = 0;
  double shadowTraceMs = 0;
};

}  // namespace

Image RenderReference(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                      const ReferenceOptions& options, RenderStats& stats, const ProgressCallback& onPass) {
  const CameraRays cameraRays(camera, width, height);
  const size_t lightCount = scene.lights.size();
  const std::vector<LightGeometry> geometry = SceneLightGeometry(scene);
  std::vector<int> lightsWithoutGeometry;
  {
    std::vector<uint8_t> hasTriangles(lightCount, 0);
    for (int32_t l : scene.mesh.triangleLight)
      if (l >= 0) hasTriangles[size_t(l)] = 1;
    for (size_t l = 0; l < lightCount; ++l)
      if (!hasTriangles[l]) lightsWithoutGeometry.push_back(int(l));
  }
  std::vector<double> sum(size_t(width) * height * 3, 0.0);
  tbb::enumerable_thread_specific<TileWork> workers;
  const int tiles = TileCount(width, height, TileSize);
  ProgressBar progress("reference", uint64_t(tiles) * options.spp, options.progressBar);
  const auto start = std::chrono::steady_clock::now();

  // Render one sample index s for every pixel of a tile.
  auto renderTileSample = [&](const Tile& tile, int s, TileWork& w) {
    w.cameraRays.clear();
    w.pixelOf.clear();
    w.shadowRays.clear();
    w.shadowValue.clear();
    w.shadowPixel.clear();
    // Camera rays in 4x4 blocks, so that each 16-wide packet is coherent.
    for (int by = tile.y0; by < tile.y1; by += 4)
      for (int bx = tile.x0; bx < tile.x1; bx += 4)
        for (int y = by; y < std::min(by + 4, tile.y1); ++y)
          for (int x = bx; x < std::min(bx + 4, tile.x1); ++x) {
            const uint32_t pixel = uint32_t(y) * width + x;
            PixelSampler sampler(HashKey(options.seed, pixel, 0), uint32_t(s));
            const Vec2f jitter = options.pixelCenter ? Vec2f{0.5f, 0.5f} : sampler.Get2D();
            w.cameraRays.push_back(cameraRays.Generate(x + jitter.x, y + jitter.y));
            w.pixelOf.push_back(pixel);
          }
    w.hits.resize(w.cameraRays.size());
    accel.IntersectCamera(w.cameraRays, w.hits);
    w.cameraRayCount += w.cameraRays.size();

    // Resolve the surfaces first, so that the analytic terms of all of them and every light
    // can run in SIMD batches.
    w.surfaces.clear();
    w.surfacePixel.clear();
    for (size_t i = 0; i < w.cameraRays.size(); ++i) {
      if (w.hits[i].triangle == NoHit) continue;
      const uint32_t pixel = w.pixelOf[i];
      const SurfacePoint sp = ResolveSurface(scene, w.cameraRays[i], w.hits[i]);
      double* out = &sum[size_t(pixel) * 3];
      out[0] += sp.emitted.x;
      out[1] += sp.emitted.y;
      out[2] += sp.emitted.z;
      w.surfaces.push_back(sp);
      w.surfacePixel.push_back(pixel);
    }
    const bool analytic = options.lightSelection == LightSelection::Analytic;
    if (analytic)
      BuildTileLightList(scene, geometry, options.isa, w.surfaces, options.exactLights, options.analyticFloor, w.lights,
                         w.unshadowedScratch);
    // With shadows and more than a few lights, a BSDF direction is traced to its closest hit, and
    // the light it hits (if any) is the only one it can see; its weight needs that light's
    // probability at the point after the trace, so the power pmf keeps every point's
    // probabilities. With few lights, intersecting their polygons is cheaper.
    const size_t tileLights = analytic ? w.lights.candidates.size() : lightCount;
    const bool closestHit = options.shadows && tileLights > ClosestHitLights;
    if (!analytic && closestHit) w.powerProbability.assign(w.surfaces.size() * lightCount, 0.0f);
    if (analytic && closestHit)
      w.analyticTotal.assign(w.surfaces.size(), 0.0f), w.floorTotal.assign(w.surfaces.size(), 0.0f);
    w.bsdfRays.clear();
    w.bsdfSamples.clear();

    for (size_t k = 0; k < w.surfaces.size(); ++k) {
      const SurfacePoint& sp = w.surfaces[k];
      const uint32_t pixel = w.surfacePixel[k];

      // The pixel's sample s, continued after the camera jitter (dimension pair 1).
      PixelSampler sampler(HashKey(options.seed, pixel, 0), uint32_t(s));
      sampler.Get2D();
      const float uLight = sampler.Get1D();
      const Vec2f uLightSample = sampler.Get2D();
      const float uLobe = sampler.Get1D();
      const Vec2f uBsdf = sampler.Get2D();

      // The pmf: the tile list's view of this point (analytic), or the power pmf.
      std::optional<TilePointPmf> tilePmf;
      LightPmf& pmf = w.pmf;
      if (analytic) {
        tilePmf.emplace(w.lights, k, sp.position, sp.ng, w.tailCumulative, w.pointFloor);
        if (tilePmf->Empty()) continue;
        if (closestHit) w.analyticTotal[k] = tilePmf->AnalyticTotal(), w.floorTotal[k] = tilePmf->FloorTotal();
      } else {
        pmf.Build(scene, sp.position, sp.ng);
        if (pmf.Empty()) continue;
        if (closestHit)
          for (int l : pmf.Candidates()) w.powerProbability[k * lightCount + l] = pmf.Probability(l);
      }
      const auto probability = [&](int l) { return analytic ? tilePmf->Probability(l) : pmf.Probability(l); };
      const Bsdf bsdf(sp.bsdf);
      const Vec3f woLocal = sp.shading.ToLocal(sp.wo);
      float specularProbability = bsdf.SpecularProbability(woLocal);
      if (analytic && options.analyticLobes)
        specularProbability =
            AnalyticSpecularProbability(specularProbability, tilePmf->ExactTotal(), tilePmf->ExactDiffuse());
      const LobeMixture lobes{bsdf, specularProbability};

      auto addShadowRay = [&](Vec3f wi, float distance, Vec3f value) {
        w.shadowRays.push_back(ShadowRay(sp.position, sp.ng, wi, distance));
        w.shadowValue.push_back(value);
        w.shadowPixel.push_back(pixel);
      };

      // Strategy 1: choose a light from the pmf, then a direction on it by solid angle.
      int chosen;
      float chosenProbability;
      if (analytic) {
        const auto c = tilePmf->Sample(uLight);
        chosen = c->light, chosenProbability = c->probability;
      } else {
        const auto c = pmf.Sample(uLight);
        chosen = c->light, chosenProbability = c->probability;
      }
      const AreaLight& light = scene.lights[chosen];
      const float solidAngle = analytic ? light.SolidAngle(sp.position) : pmf.SolidAngle(chosen);
      if (const auto ls = light.Sample(sp.position, uLightSample, solidAngle); ls && MaxComponent(ls->radiance) > 0) {
        const Vec3f wiLocal = sp.shading.ToLocal(ls->wi);
        if (Dot(ls->wi, sp.ng) > 0 && wiLocal.z > 0) {
          const Vec3f f = bsdf.Eval(woLocal, wiLocal);
          const float pdfLight = chosenProbability * ls->pdf;
          const float weight = MisWeight(options.heuristic, pdfLight, lobes.PDF(woLocal, wiLocal));
          const Vec3f value = f * ls->radiance * (wiLocal.z * weight / pdfLight);
          if (MaxComponent(value) > 0) addShadowRay(ls->wi, ls->distance, value);
        }
      }
      // Strategy 2: sample the BSDF's lobes. With closestHit the direction is traced to its
      // closest hit below; otherwise it counts for every light whose polygon it meets.
      const auto bs = lobes.Sample(woLocal, uLobe, uBsdf);
      if (!bs) continue;
      const Vec3f wi = sp.shading.FromLocal(bs->wi);
      if (!(Dot(wi, sp.ng) > 0)) continue;
      // The direction meets light l's polygon: its MIS-weighted value, with its own shadow ray.
      const auto meet = [&](int l) {
        const AreaLight& target = scene.lights[l];
        const auto t = target.Intersect(sp.position, wi);
        if (!t) return;
        const Vec3f le = target.EmittedFrom(sp.position + wi * *t, wi);
        if (!(MaxComponent(le) > 0)) return;
        const float pdfLight = probability(l) * target.PDF(sp.position, wi);
        const float weight = MisWeight(options.heuristic, bs->pdf, pdfLight);
        const Vec3f value = bs->f * le * (bs->wi.z * weight / bs->pdf);
        if (MaxComponent(value) > 0) addShadowRay(wi, *t, value);
      };
      if (closestHit) {
        // Lights that are not scene geometry (a Scene built in code) no ray can hit.
        for (int l : lightsWithoutGeometry) meet(l);
        Ray r;
        r.origin = OffsetRayOrigin(sp.position, sp.ng, wi);
        r.direction = wi;
        r.tnear = 0;
        r.tfar = std::numeric_limits<float>::infinity();
        w.bsdfRays.push_back(r);
        w.bsdfSamples.push_back({uint32_t(k), bs->f * (bs->wi.z / bs->pdf), bs->pdf});
        continue;
      }
      for (int l : analytic ? std::span<const int>(w.lights.candidates) : pmf.Candidates()) meet(l);
    }

    // The BSDF directions' closest hits: the light hit, weighted against the light strategy's
    // pdf of that direction at the point.
    if (!w.bsdfRays.empty()) {
      w.bsdfHits.resize(w.bsdfRays.size());
      const auto t0 = std::chrono::steady_clock::now();
      accel.Intersect(w.bsdfRays, w.bsdfHits);
      w.shadowTraceMs += MillisecondsSince(t0);
      w.shadowRayCount += w.bsdfRays.size();
      for (size_t i = 0; i < w.bsdfRays.size(); ++i) {
        const RayHit& hit = w.bsdfHits[i];
        if (hit.triangle == NoHit) continue;
        const int l = scene.mesh.triangleLight[hit.triangle];
        if (l < 0) continue;
        const BsdfRaySample& b = w.bsdfSamples[i];
        const SurfacePoint& sp = w.surfaces[b.point];
        const AreaLight& target = scene.lights[l];
        const Vec3f wi = w.bsdfRays[i].direction;
        // The light's own polygon must agree (its pdf is 0 off it): where Embree's triangles and
        // the polygon differ by rounding at an edge, the direction counts for neither.
        const auto t = target.Intersect(sp.position, wi);
        if (!t) continue;
        const Vec3f le = target.EmittedFrom(sp.position + wi * *t, wi);
        if (!(MaxComponent(le) > 0)) continue;
        const float p = analytic ? w.lights.Probability(b.point, sp.position, sp.ng, w.analyticTotal[b.point],
                                                        w.floorTotal[b.point], l)
                                 : w.powerProbability[b.point * lightCount + l];
        const float pdfLight = p > 0 ? p * target.PDF(sp.position, wi) : 0.0f;
        const float weight = MisWeight(options.heuristic, b.pdf, pdfLight);
        const Vec3f value = b.value * le * weight;
        double* out = &sum[size_t(w.surfacePixel[b.point]) * 3];
        out[0] += value.x;
        out[1] += value.y;
        out[2] += value.z;
      }
    }

    // Trace the shadow rays of the whole tile together, then add what is visible.
    w.occluded.assign(w.shadowRays.size(), 0);
    if (options.shadows && !w.shadowRays.empty()) {
      const auto t0 = std::chrono::steady_clock::now();
      accel.Occluded(w.shadowRays, w.occluded);
      w.shadowTraceMs += MillisecondsSince(t0);
      w.shadowRayCount += w.shadowRays.size();
    }
    for (size_t i = 0; i < w.shadowRays.size(); ++i) {
      if (w.occluded[i]) continue;
      double* out = &sum[size_t(w.shadowPixel[i]) * 3];
      out[0] += w.shadowValue[i].x;
      out[1] += w.shadowValue[i].y;
      out[2] += w.shadowValue[i].z;
    }
  };

  // Progressive passes of 1, 1, 2, 4, ... samples per pixel; every pixel adds its samples
  // in index order, so the sums do not depend on the schedule.
  Image mean(width, height, 3);
  int done = 0;
  int passSamples = 1;
  while (done < options.spp) {
    const int s0 = done, s1 = std::min(options.spp, done + passSamples);
    ParallelForTiles(width, height, TileSize, [&](const Tile& tile) {
      const FlushToZeroScope ftz;
      TileWork& w = workers.local();
      for (int s = s0; s < s1; ++s) renderTileSample(tile, s, w);
      progress.Advance(uint64_t(s1 - s0));
    });
    done = s1;
    if (done > 1) passSamples *= 2;
    if (onPass || done == options.spp) {
      const double inv = 1.0 / done;
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          const double* p = &sum[(size_t(y) * width + x) * 3];
          mean.SetRgb(x, y, Vec3f(float(p[0] * inv), float(p[1] * inv), float(p[2] * inv)));
        }
      if (onPass) onPass(done, mean);
    }
  }
  progress.Done();

  const double ms = MillisecondsSince(start);
  stats.passes.push_back({"reference", ms});
  stats.spp = options.spp;
  for (const TileWork& w : workers) {
    stats.cameraRays += w.cameraRayCount;
    stats.shadowRays += w.shadowRayCount;
    stats.shadowTraceThreadMs += w.shadowTraceMs;
  }
  return mean;
}

}  // namespace penumbra
