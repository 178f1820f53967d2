#include "penumbra/render/lighting.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "penumbra/math/rng.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/analytic_simd.h"
#include "penumbra/render/sampling_simd.h"
#include "penumbra/render/shadow_ray_mis.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/timer.h"
#include "penumbra/util/progress.h"

namespace penumbra {

namespace {

constexpr int TileSize = LightingTileSize;
constexpr int ConditionedTries = 8;  // K of the conditioned lobe samplers
constexpr int SampleBatch = 64;      // shadow rays per pixel traced at once (at most)
constexpr float ShadowRayShortening = 1e-4f;  // relative, as in the reference renderer

// The outputs, in LightingBuffers' order.
enum Output { U, UN, SN, PerLightRatio, AverageVisibility, HardShadow, Probabilities, OutputCount };


// Per-thread state for one tile, reused from tile to tile: no allocation once grown.
struct TileWork {
  // The tile's valid pixels, and their coordinates.
  std::vector<uint32_t> pixel;
  std::vector<int> pixelX, pixelY;
  SurfacePoints points;  // their G-buffer fields, SoA
  // The scalar path's per-point state (the scalar ISA, the conditioned variant, or a light the
  // SIMD sampling does not handle).
  std::vector<SurfacePoint> surface;
  std::vector<Vec3f> woLocal;
  std::vector<AnalyticShader> shader;
  std::vector<Bsdf> bsdf;
  AnalyticPoints simdPoints;  // AnalyticShader's state in SoA form, for the SIMD kernels
  AnalyticTermsSoA simdTerms;
  SamplingPoints samplingPoints;  // the SIMD sampling's per-point inputs, once per tile
  bool samplingPointsSet = false;
  SamplingSetup samplingSetup;
  SamplingNumbers samplingNumbers;
  SamplingResults samplingResults;
  // Per pixel, for the light being rendered.
  std::vector<AnalyticLightTerms> terms;
  std::vector<ClippedLight> clipped;  // conditioned sampling only
  std::vector<Vec3f> unshadowedEstimate, shadowedEstimate;
  std::vector<float> hitWeight, visibleWeight, hardVisibility;
  // Per pixel, summed over lights: the outputs (LightingBuffers' order), and the weights of the
  // probabilities AOV.
  std::vector<Vec3f> sums[OutputCount];
  std::vector<float> lobeProbabilitySum, weightSum;
  std::vector<uint32_t> raysCast, raysHit;
  // The shadow rays of one light over the tile.
  std::vector<Ray> rays;
  std::vector<uint32_t> rayOwner;  // index into the tile's pixels
  std::vector<Vec3f> rayValue;     // f L cos / q
  std::vector<float> rayWeight;    // 1 / q
  std::vector<uint8_t> occluded;
  std::vector<Ray> hardRays;
  std::vector<uint32_t> hardOwner;
  std::vector<uint8_t> hardOccluded;
  // Counters and per-phase thread time.
  uint64_t shadowRays = 0, tileLights = 0, culledTileLights = 0;
  double analyticMs = 0, samplingMs = 0, traceMs = 0, compositeMs = 0;
};

Ray ShadowRay(Vec3f position, Vec3f ng, Vec3f wi, float distance) {
  Ray r;
  r.origin = OffsetRayOrigin(position, ng, wi);
  r.direction = wi;
  r.tnear = 0;
  r.tfar = distance * (1 - ShadowRayShortening);
  return r;
}


// U_l and the lobes' hit probabilities at every pixel of the tile: by the SIMD kernels, or by
// the scalar reference when isa is Scalar. The conditioned lobes also need the clipped light.
void ShadeTile(SimdIsa isa, const PolygonLight& light, const LightGeometry* geometry, bool conditioned, TileWork& w) {
  const size_t n = w.pixel.size();
  if (isa == SimdIsa::Scalar) {
    for (size_t k = 0; k < n; ++k) w.terms[k] = w.shader[k].Shade(light, conditioned ? &w.clipped[k] : nullptr);
    return;
  }
  ShadeAnalyticSimd(isa, w.simdPoints, *geometry, w.simdTerms);
  for (size_t k = 0; k < n; ++k) {
    AnalyticLightTerms& t = w.terms[k];
    t.unshadowed = {w.simdTerms.unshadowed[0][k], w.simdTerms.unshadowed[1][k], w.simdTerms.unshadowed[2][k]};
    t.diffuseIntegral = w.simdTerms.diffuseIntegral[k];
    t.specularIntegral = w.simdTerms.specularIntegral[k];
    t.diffuseAlbedo = w.simdPoints.DiffuseAlbedo(k);
    t.specularAlbedo = w.simdPoints.SpecularAlbedo(k);
    if (conditioned) {
      if (MaxComponent(t.unshadowed) > 0)
        w.shader[k].ClipLight(light, w.clipped[k]);
      else
        w.clipped[k].count = 0;
    }
  }
}

// Samples first..last-1 of every pixel with U_l > 0 by the SIMD kernel (the paper's mixture on a
// rectangle): the same numbers as ShadowRayMis in the scalar path, one sample index per call.
void SampleBatchSimd(SimdIsa isa, const SamplingLight& light, const ScreenSampler& sampler, uint32_t l,
                     uint32_t firstSample, int first, int last, TileWork& w) {
  const size_t n = w.pixel.size();
  if (!w.samplingPointsSet) {
    SetSamplingPointsSimd(isa, w.points, w.simdPoints, w.samplingPoints);
    w.samplingPointsSet = true;
  }
  if (first == 0) {
    SetupSamplingSimd(isa, w.samplingPoints, light, w.simdTerms.diffuseIntegral.data(),
                      w.simdTerms.specularIntegral.data(), w.samplingSetup);
    const float* lobe = w.samplingSetup[SamplingSetup::LobeProbability];
    for (size_t k = 0; k < n; ++k) {
      const float weight = Luminance(w.terms[k].unshadowed);
      if (!(MaxComponent(w.terms[k].unshadowed) > 0)) continue;
      w.lobeProbabilitySum[k] += weight * lobe[k];
      w.weightSum[k] += weight;
    }
  }
  w.samplingNumbers.Resize(PaddedSimdCount(n));
  SamplingNumbers& u = w.samplingNumbers;
  const SamplingResults& r = w.samplingResults;
  for (int j = first; j < last; ++j) {
    const uint32_t index = firstSample + uint32_t(j);
    sampler.Get1D(w.pixelX.data(), w.pixelY.data(), n, l, index, 0, u.strategy.data());
    sampler.Get2D(w.pixelX.data(), w.pixelY.data(), n, l, index, 1, u.u0.data(), u.u1.data());
    SampleShadowRaysSimd(isa, w.samplingPoints, light, w.samplingSetup, u, w.samplingResults);
    for (size_t k = 0; k < n; ++k) {
      if (!(MaxComponent(w.terms[k].unshadowed) > 0)) continue;
      ++w.raysCast[k];
      if (!(r.hit[k] > 0)) continue;
      ++w.raysHit[k];
      const Vec3f value{r.valueR[k], r.valueG[k], r.valueB[k]};
      w.unshadowedEstimate[k] += value;
      w.hitWeight[k] += 1 / r.pdf[k];
      w.rays.push_back(ShadowRay(w.points.Position(k), w.points.GeometricNormal(k), Vec3f{r.wx[k], r.wy[k], r.wz[k]},
                                 r.distance[k]));
      w.rayOwner.push_back(uint32_t(k));
      w.rayValue.push_back(value);
      w.rayWeight.push_back(1 / r.pdf[k]);
    }
  }
}

// U_l S_N,l / U_N,l per channel; 1 where no sample reached the light.
Vec3f PerLightRatioTerm(Vec3f u, Vec3f sn, Vec3f un) {
  auto channel = [](float u, float s, float n) { return n > 0 ? u * (s / n) : u; };
  return {channel(u.x, sn.x, un.x), channel(u.y, sn.y, un.y), channel(u.z, sn.z, un.z)};
}

}  // namespace

ShadowSampling ParseShadowSampling(const std::string& name) {
  if (name == "paper") return ShadowSampling::Paper;
  if (name == "conditioned") return ShadowSampling::Conditioned;
  throw std::invalid_argument("unknown shadow sampling '" + name + "' (paper or conditioned)");
}

bool LightCanReach(const PolygonLight& light, Vec3f p, Vec3f ng) {
  if (!light.Faces(p)) return false;
  for (const Vec3f& v : light.Vertices())
    if (Dot(v - p, ng) > 0) return true;
  return false;
}

LightingBuffers RenderLighting(const Scene& scene, const EmbreeScene& accel, const GBuffer& g,
                               const LightingOptions& options, RenderStats& stats) {
  LightingBuffers out;
  RenderLighting(scene, accel, g, options, out, stats);
  return out;
}

void RenderLighting(const Scene& scene, const EmbreeScene& accel, const GBuffer& g, const LightingOptions& options,
                    LightingBuffers& out, RenderStats& stats) {
  const auto start = Clock::now();
  const int width = g.width, height = g.height;
  // Every pixel is written once, by its tile: no clearing.
  Image* const images[OutputCount] = {&out.unshadowed,        &out.unshadowedEstimate, &out.shadowedEstimate,
                                      &out.perLightRatio,     &out.averageVisibility,  &out.hardShadow,
                                      &out.probabilities};
  for (Image* image : images)
    if (image->Width() != width || image->Height() != height || image->Channels() != 3) *image = Image(width, height, 3);
  if (options.rayLog) {
    options.rayLog->resize(size_t(TileCount(width, height, TileSize)));
    for (auto& tileRays : *options.rayLog) tileRays.clear();
  }

  std::vector<uint32_t> lights = options.lights;
  if (lights.empty()) {
    lights.resize(scene.lights.size());
    std::iota(lights.begin(), lights.end(), 0u);
  }
  const ScreenSampler sampler(options.sampler, options.seed);
  const bool conditioned = options.shadowSampling == ShadowSampling::Conditioned;
  const int spp = std::max(options.spp, 1);
  tbb::enumerable_thread_specific<TileWork> workers;
  std::vector<LightGeometry> geometry;  // per scene light, for the SIMD kernels
  std::vector<SamplingLight> samplingLights;  // per scene light, for the SIMD sampling
  if (options.isa != SimdIsa::Scalar)
    for (const PolygonLight& light : scene.lights) geometry.emplace_back(light);
  if (options.isa != SimdIsa::Scalar && !conditioned)
    for (const PolygonLight& light : scene.lights) samplingLights.emplace_back(light);
  // The scalar per-point state is built only where something needs it.
  bool scalarPoints = options.isa == SimdIsa::Scalar || conditioned;
  for (const uint32_t l : lights) scalarPoints = scalarPoints || !SimdSamplingSupports(scene.lights[l]);
  ProgressBar progress("lighting", uint64_t(TileCount(width, height, TileSize)), options.progressBar);

  ParallelForTiles(width, height, TileSize, [&](const Tile& tile) {
    EnableFlushToZero();
    TileWork& w = workers.local();
    auto t0 = Clock::now();

    // The tile's shading points and the light-independent part of the LTC.
    w.pixel.clear();
    w.pixelX.clear();
    w.pixelY.clear();
    for (int y = tile.y0; y < tile.y1; ++y)
      for (int x = tile.x0; x < tile.x1; ++x) {
        const size_t i = g.Index(x, y);
        if (!g.valid[i]) continue;
        w.pixel.push_back(uint32_t(i));
        w.pixelX.push_back(x);
        w.pixelY.push_back(y);
      }
    const size_t n = w.pixel.size();
    w.points.Resize(n);
    for (size_t k = 0; k < n; ++k) w.points.Set(k, g, w.pixel[k]);
    w.points.Pad();
    if (options.isa != SimdIsa::Scalar) {
      SetupAnalyticSimd(options.isa, w.points, w.simdPoints);
      w.samplingPointsSet = false;
    }
    w.surface.clear();
    w.woLocal.clear();
    w.shader.clear();
    w.bsdf.clear();
    if (scalarPoints)
      for (size_t k = 0; k < n; ++k) {
        w.surface.push_back(g.Surface(w.pixel[k]));
        const SurfacePoint& s = w.surface.back();
        w.woLocal.push_back(s.shading.ToLocal(s.wo));
        w.shader.emplace_back(s);
        w.bsdf.emplace_back(s.bsdf);
      }
    w.terms.resize(n);
    if (conditioned) w.clipped.resize(n);
    w.unshadowedEstimate.resize(n);
    w.shadowedEstimate.resize(n);
    w.hitWeight.resize(n);
    w.visibleWeight.resize(n);
    w.hardVisibility.resize(n);
    for (auto& sum : w.sums) sum.assign(n, Vec3f{0});
    w.lobeProbabilitySum.assign(n, 0);
    w.weightSum.assign(n, 0);
    w.raysCast.assign(n, 0);
    w.raysHit.assign(n, 0);
    w.analyticMs += MillisecondsSince(t0);

    for (const uint32_t l : lights) {
      const PolygonLight& light = scene.lights[l];
      ++w.tileLights;
      // Tile light culling: a light that cannot reach any pixel of the tile has U = 0 there.
      if (options.tileCulling) {
        bool reaches = false;
        for (size_t k = 0; k < n && !reaches; ++k)
          reaches = LightCanReach(light, w.points.Position(k), w.points.GeometricNormal(k));
        if (!reaches) {
          ++w.culledTileLights;
          continue;
        }
      }

      // The paper's mixture on a rectangle runs in the SIMD kernel; other lights, the
      // conditioned variant and the scalar ISA in ShadowRayMis.
      const bool simdSampling = !samplingLights.empty() && SimdSamplingSupports(light);

      // U_l and the lobes' hit probabilities.
      t0 = Clock::now();
      ShadeTile(options.isa, light, geometry.empty() ? nullptr : &geometry[l], conditioned, w);
      w.analyticMs += MillisecondsSince(t0);

      // N directions per pixel from the MIS mixture, the U_N terms, the rays and their
      // visibility, in batches of at most SampleBatch samples per pixel, so that the tile's
      // rays take bounded memory for any N (the same samples, keyed by index, in any batching).
      for (size_t k = 0; k < n; ++k) {
        w.unshadowedEstimate[k] = w.shadowedEstimate[k] = Vec3f{0};
        w.hitWeight[k] = w.visibleWeight[k] = w.hardVisibility[k] = 0;
      }
      for (int first = 0; first < spp; first += SampleBatch) {
        const int last = std::min(spp, first + SampleBatch);
        t0 = Clock::now();
        w.rays.clear();
        w.rayOwner.clear();
        w.rayValue.clear();
        w.rayWeight.clear();
        w.hardRays.clear();
        w.hardOwner.clear();
        if (simdSampling) {
          SampleBatchSimd(options.isa, samplingLights[l], sampler, l, options.firstSample, first, last, w);
        } else {
          for (size_t k = 0; k < n; ++k) {
            const AnalyticLightTerms& t = w.terms[k];
            if (!(MaxComponent(t.unshadowed) > 0)) continue;
            const SurfacePoint& s = w.surface[k];
            const LightFromPoint view(light, s.position);
            // The conditioned variant's lobe samplers, for the lobes the material has.
            std::optional<LtcPolygonSampler> diffuseLobe, specularLobe;
            ConditionedLobes lobes;
            if (conditioned) {
              const AnalyticShader& shader = w.shader[k];
              const ClippedLight& c = w.clipped[k];
              lobes.ltcFrame = &shader.LtcFrame();
              if (Luminance(shader.DiffuseAlbedo()) > 0 && t.diffuseIntegral > 0)
                lobes.diffuse = &diffuseLobe.emplace(Ltc(), c.vertices, c.count, light.TwoSided(),
                                                     shader.GeometricNormalLtc(), t.diffuseIntegral, ConditionedTries);
              if (shader.HasSpecular() && Luminance(shader.SpecularAlbedo()) > 0 && t.specularIntegral > 0)
                lobes.specular = &specularLobe.emplace(shader.SpecularLtc(), c.vertices, c.count, light.TwoSided(),
                                                       shader.GeometricNormalLtc(), t.specularIntegral, ConditionedTries);
            }
            const ShadowRayMis mis(s, w.bsdf[k], w.woLocal[k], light, view, t, conditioned ? &lobes : nullptr);
            if (first == 0) {
              const float weight = Luminance(t.unshadowed);
              w.lobeProbabilitySum[k] += weight * mis.LobeProbability();
              w.weightSum[k] += weight;
            }
            const int x = int(w.pixel[k] % uint32_t(width)), y = int(w.pixel[k] / uint32_t(width));
            for (int j = first; j < last; ++j) {
              const uint32_t index = options.firstSample + uint32_t(j);
              const float uStrategy = sampler.Get1D(x, y, l, index, 0);
              const Vec2f u = sampler.Get2D(x, y, l, index, 1);
              ++w.raysCast[k];
              const auto sample = mis.Sample(uStrategy, u, HashKey(options.seed, w.pixel[k], (uint64_t(l) << 32) | index));
              if (!sample || !sample->hitsLight) continue;
              ++w.raysHit[k];
              w.unshadowedEstimate[k] += sample->value;
              w.hitWeight[k] += 1 / sample->pdf;
              w.rays.push_back(ShadowRay(s.position, s.ng, sample->wi, sample->distance));
              w.rayOwner.push_back(uint32_t(k));
              w.rayValue.push_back(sample->value);
              w.rayWeight.push_back(1 / sample->pdf);
            }
          }
        }
        if (options.hardShadows && first == 0)
          for (size_t k = 0; k < n; ++k) {
            if (!(MaxComponent(w.terms[k].unshadowed) > 0)) continue;
            const Vec3f position = w.points.Position(k), ng = w.points.GeometricNormal(k);
            const Vec3f d = light.Centroid() - position;
            const float distance = Length(d);
            if (distance > 0 && Dot(d, ng) > 0) {
              w.hardRays.push_back(ShadowRay(position, ng, d / distance, distance));
              w.hardOwner.push_back(uint32_t(k));
            }
          }
        w.samplingMs += MillisecondsSince(t0);

        // Visibility of every ray of the batch, in packets.
        t0 = Clock::now();
        w.occluded.assign(w.rays.size(), 0);
        if (!w.rays.empty()) accel.Occluded(w.rays, w.occluded);
        w.hardOccluded.assign(w.hardRays.size(), 0);
        if (!w.hardRays.empty()) accel.Occluded(w.hardRays, w.hardOccluded);
        w.shadowRays += w.rays.size() + w.hardRays.size();
        w.traceMs += MillisecondsSince(t0);
        if (options.rayLog) {
          auto& log = (*options.rayLog)[size_t(tile.index)];
          log.insert(log.end(), w.rays.begin(), w.rays.end());
          log.insert(log.end(), w.hardRays.begin(), w.hardRays.end());
        }

        // The S_N terms.
        t0 = Clock::now();
        for (size_t r = 0; r < w.rays.size(); ++r) {
          if (w.occluded[r]) continue;
          w.shadowedEstimate[w.rayOwner[r]] += w.rayValue[r];
          w.visibleWeight[w.rayOwner[r]] += w.rayWeight[r];
        }
        for (size_t r = 0; r < w.hardRays.size(); ++r)
          if (!w.hardOccluded[r]) w.hardVisibility[w.hardOwner[r]] = 1;
        w.compositeMs += MillisecondsSince(t0);
      }

      // This light's share of every method's image.
      t0 = Clock::now();
      const float inverseSpp = 1.0f / float(spp);
      for (size_t k = 0; k < n; ++k) {
        const Vec3f u = w.terms[k].unshadowed;
        if (!(MaxComponent(u) > 0)) continue;
        const Vec3f un = w.unshadowedEstimate[k] * inverseSpp, sn = w.shadowedEstimate[k] * inverseSpp;
        w.sums[U][k] += u;
        w.sums[UN][k] += un;
        w.sums[SN][k] += sn;
        w.sums[PerLightRatio][k] += PerLightRatioTerm(u, sn, un);
        const float visibility = w.hitWeight[k] > 0 ? w.visibleWeight[k] / w.hitWeight[k] : 1;
        w.sums[AverageVisibility][k] += u * visibility;
        w.sums[HardShadow][k] += u * w.hardVisibility[k];
      }
      w.compositeMs += MillisecondsSince(t0);
    }

    t0 = Clock::now();
    for (size_t k = 0; k < n; ++k) {
      const bool scalar = options.isa == SimdIsa::Scalar;
      const float diffuse = Luminance(scalar ? w.shader[k].DiffuseAlbedo() : w.simdPoints.DiffuseAlbedo(k));
      const float specular = Luminance(scalar ? w.shader[k].SpecularAlbedo() : w.simdPoints.SpecularAlbedo(k));
      w.sums[Probabilities][k] = {w.weightSum[k] > 0 ? w.lobeProbabilitySum[k] / w.weightSum[k] : 0,
                                  diffuse + specular > 0 ? diffuse / (diffuse + specular) : 1,
                                  w.raysCast[k] > 0 ? float(w.raysHit[k]) / float(w.raysCast[k]) : 0};
    }
    // Write the tile once: its valid pixels (in row order, like w.pixel) and zeros elsewhere.
    size_t next = 0;
    for (int y = tile.y0; y < tile.y1; ++y)
      for (int x = tile.x0; x < tile.x1; ++x) {
        const size_t i = g.Index(x, y);
        const bool valid = next < n && w.pixel[next] == i;
        for (int o = 0; o < OutputCount; ++o) {
          const Vec3f v = valid ? w.sums[o][next] : Vec3f{0};
          float* p = images[o]->Data() + i * 3;
          p[0] = v.x;
          p[1] = v.y;
          p[2] = v.z;
        }
        next += valid;
      }
    w.compositeMs += MillisecondsSince(t0);
    progress.Advance(1);
  });
  progress.Done();

  const double wallMs = MillisecondsSince(start);
  stats.spp = spp;
  double threadMs = 0;
  double analytic = 0, sampling = 0, trace = 0, composite = 0;
  for (const TileWork& w : workers) {
    stats.shadowRays += w.shadowRays;
    stats.shadowTraceThreadMs += w.traceMs;
    stats.tileLights += w.tileLights;
    stats.culledTileLights += w.culledTileLights;
    analytic += w.analyticMs;
    sampling += w.samplingMs;
    trace += w.traceMs;
    composite += w.compositeMs;
  }
  threadMs = analytic + sampling + trace + composite;
  // The phases interleave tile by tile; each gets the share of the pass's wall time that
  // the threads spent in it.
  const double scale = threadMs > 0 ? wallMs / threadMs : 0;
  stats.AddPass("analytic", analytic * scale);
  stats.AddPass("sampling", sampling * scale);
  stats.AddPass("shadow_rays", trace * scale);
  stats.AddPass("composite", composite * scale);
}

}  // namespace penumbra
