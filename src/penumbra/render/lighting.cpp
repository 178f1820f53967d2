#include "penumbra/render/lighting.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/math/lane_select.h"
#include "penumbra/math/ratio.h"
#include "penumbra/math/rng.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/analytic_simd.h"
#include "penumbra/render/sampling_simd.h"
#include "penumbra/render/shadow_ray_mis.h"
#include "penumbra/util/flush_to_zero.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/progress.h"
#include "penumbra/util/stream_store.h"
#include "penumbra/util/timer.h"

namespace penumbra {

namespace {

constexpr int TileSize = LightingTileSize;
constexpr int ConditionedTries = 8;  // K of the conditioned lobe samplers
constexpr int SampleBatch = 64;      // shadow rays per pixel traced at once, at most (the SIMD sampling: one)

// The outputs, in LightingBuffers' order.
enum Output { U, UN, SN, PerLightRatio, AverageVisibility, HardShadow, Probabilities, OutputCount };

// Three per-pixel planes (RGB) of a tile's valid pixels: structure of arrays, so that the
// per-pixel sums vectorise.
using Planes = std::array<std::vector<float>, 3>;

void AssignPlanes(Planes& planes, size_t n) {
  for (auto& plane : planes) plane.assign(n, 0.0f);
}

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
  // Per pixel, for the light being rendered: U_l in simdTerms.unshadowed (either path), the
  // scalar path's terms, lit = 1 where U_l > 0 (MaxComponent), the estimates' sums.
  std::vector<AnalyticLightTerms> terms;
  std::vector<ClippedLight> clipped;  // conditioned sampling only
  std::vector<float> lit;
  Planes unshadowedEstimate, shadowedEstimate;
  std::vector<float> hitWeight, visibleWeight, hardVisibility;
  // Per pixel, for one sample index of the SIMD sampling: 1 where the sample hit the light (its
  // ray is traced), and 1 / pdf.
  std::vector<float> sampleHit, sampleWeight;
  std::vector<Ray> sampleRays;  // the hits' rays, in pixel order ([0, count) in use)
  std::vector<uint32_t> sampleOwner;
  // Per pixel, summed over lights: the outputs (LightingBuffers' order), and the weights of the
  // probabilities AOV.
  Planes sums[OutputCount];
  std::vector<float> lobeProbabilitySum, weightSum;
  std::vector<uint32_t> raysCast, raysHit;
  std::vector<Vec3f> outputRow;     // one output's row of the tile, before it is streamed out
  std::vector<uint32_t> rowSource;  // per column of the row, its entry in the sums
  // The shadow rays of one light over the tile.
  std::vector<Ray> rays;
  std::vector<uint32_t> rayOwner;  // index into the tile's pixels
  std::vector<Vec3f> rayValue;     // f L cos / q
  std::vector<float> rayWeight;    // 1 / q
  std::vector<uint8_t> occluded;
  std::vector<Ray> hardRays;
  std::vector<uint32_t> hardOwner;
  std::vector<uint8_t> hardOccluded;
  // The ray budget: the tile's lights with some U_l > 0, their terms per pixel ([light * n + k]),
  // the pixels' cumulative luminance over those lights, and one batch's choices grouped by light.
  std::vector<uint32_t> budgetLights;
  std::vector<float> budgetDiffuse, budgetSpecular;  // I_D, I_S
  std::vector<float> budgetCdf;                      // [light * n + k], built light by light
  std::vector<float> pixelCdf;                       // the same, [k * lights + light]: one pixel's contiguous
  std::vector<float> luminance;                      // Y(U_l) of the light being shaded, per pixel
  std::vector<uint32_t> choiceLight, choiceCount, choiceStart, choiceNext, choicePixel, choiceSample;
  std::vector<float> choiceProbability;
  std::vector<float> choiceNumbers[3];  // per choice: the strategy's number and the 2-D sample
  std::vector<uint32_t> groupedPixel, groupedSample;
  std::vector<float> groupedProbability, groupedNumbers[3];
  std::vector<float> tileNumbers[4];  // one sample index's numbers at every pixel of the tile
  SamplingPoints chosenPoints;        // the chosen pixels' rows of samplingPoints
  ShadowRayEnds rayEnds;              // the shadow rays of one sample at every pixel
  std::vector<float> chosenDiffuseIntegral, chosenSpecularIntegral;
  // Counters and per-phase thread time.
  uint64_t shadowRays = 0, tileLights = 0, culledTileLights = 0;
  double analyticMs = 0, samplingMs = 0, traceMs = 0, compositeMs = 0;
};

// The scalar reference's sampler for pixel k and one light: ShadowRayMis and, for the conditioned
// variant (clipped: the light as AnalyticShader clipped it), the lobe samplers it points to.
struct ScalarMis {
  LightFromPoint view;
  std::optional<LtcPolygonSampler> diffuseLobe, specularLobe;
  ConditionedLobes lobes;
  std::optional<ShadowRayMis> mis;

  ScalarMis(const TileWork& w, size_t k, const AreaLight& light, const AnalyticLightTerms& t,
            const ClippedLight* clipped)
      : view(light, w.surface[k].position) {
    if (clipped) {
      const AnalyticShader& shader = w.shader[k];
      lobes.ltcFrame = &shader.LtcFrame();
      if (Luminance(shader.DiffuseAlbedo()) > 0 && t.diffuseIntegral > 0)
        lobes.diffuse = &diffuseLobe.emplace(Ltc(), clipped->vertices, clipped->count, light.TwoSided(),
                                             shader.GeometricNormalLtc(), t.diffuseIntegral, ConditionedTries);
      if (shader.HasSpecular() && Luminance(shader.SpecularAlbedo()) > 0 && t.specularIntegral > 0)
        lobes.specular =
            &specularLobe.emplace(shader.SpecularLtc(), clipped->vertices, clipped->count, light.TwoSided(),
                                  shader.GeometricNormalLtc(), t.specularIntegral, ConditionedTries);
    }
    mis.emplace(w.surface[k], w.bsdf[k], w.woLocal[k], light, view, t, clipped ? &lobes : nullptr);
  }
  ScalarMis(const ScalarMis&) = delete;
  ScalarMis& operator=(const ScalarMis&) = delete;
};

// The per-pixel sums of the SIMD path, over a tile's n pixels, at the lit ones (lit[k] = 1): bit
// selects, so that the loops vectorise (math/lane_select.h), and __restrict parameters, which
// GCC honours where it ignores them on local pointers. Each is the scalar path's ?: exactly.

// The probabilities AOV's weights: Y(U_l) and Y(U_l) P_brdf.
void AddLobeWeights(size_t n, const float* __restrict lit, const float* __restrict ur, const float* __restrict ug,
                    const float* __restrict ub, const float* __restrict lobe, float* __restrict lobeSum,
                    float* __restrict weightSum) {
  for (size_t k = 0; k < n; ++k) {
    const uint32_t add = LaneMask(lit[k] > 0);
    const float weight = Luminance(Vec3f{ur[k], ug[k], ub[k]});
    lobeSum[k] = SelectBits(add, lobeSum[k] + weight * lobe[k], lobeSum[k]);
    weightSum[k] = SelectBits(add, weightSum[k] + weight, weightSum[k]);
  }
}

// One sample index: a ray is cast at the lit pixels and counts for U_N where it hits the light
// (hit > 0); hitMask = 1 there, weight = 1 / pdf.
void AddHits(size_t n, const float* __restrict lit, const float* __restrict hit, const float* __restrict pdf,
             const float* __restrict vr, const float* __restrict vg, const float* __restrict vb,
             uint32_t* __restrict raysCast, uint32_t* __restrict raysHit, float* __restrict hitMask,
             float* __restrict weight, float* __restrict unR, float* __restrict unG, float* __restrict unB,
             float* __restrict hitWeight) {
  for (size_t k = 0; k < n; ++k) {
    const bool cast = lit[k] > 0, hits = cast & (hit[k] > 0);
    const uint32_t add = LaneMask(hits);
    raysCast[k] += uint32_t(cast);
    raysHit[k] += uint32_t(hits);
    weight[k] = 1 / pdf[k];
    hitMask[k] = KeepIf(hits, 1.0f);
    unR[k] = SelectBits(add, unR[k] + vr[k], unR[k]);
    unG[k] = SelectBits(add, unG[k] + vg[k], unG[k]);
    unB[k] = SelectBits(add, unB[k] + vb[k], unB[k]);
    hitWeight[k] = SelectBits(add, hitWeight[k] + weight[k], hitWeight[k]);
  }
}

// One channel of a light's share: U_l, and U_N and S_N over spp.
void AddShare(size_t n, const float* __restrict lit, const float* __restrict u, const float* __restrict un,
              const float* __restrict sn, float inverseSpp, float* __restrict sumU, float* __restrict sumUN,
              float* __restrict sumSN) {
  for (size_t k = 0; k < n; ++k) {
    const uint32_t add = LaneMask(lit[k] > 0);
    sumU[k] = SelectBits(add, sumU[k] + u[k], sumU[k]);
    sumUN[k] = SelectBits(add, sumUN[k] + un[k] * inverseSpp, sumUN[k]);
    sumSN[k] = SelectBits(add, sumSN[k] + sn[k] * inverseSpp, sumSN[k]);
  }
}

// The rays of the hits (hitMask = 1), in pixel order, and their pixels; returns their count.
// Every pixel's ray is written at the next free slot and kept where it hit: no branch.
size_t CompactRays(size_t n, const float* __restrict hitMask, const ShadowRayEnds& ends, const SamplingResults& r,
                   Ray* __restrict rays, uint32_t* __restrict owner) {
  const float *ox = ends.ox.data(), *oy = ends.oy.data(), *oz = ends.oz.data(), *tfar = ends.tfar.data();
  const float *wx = r.wx.data(), *wy = r.wy.data(), *wz = r.wz.data();
  size_t count = 0;
  for (size_t k = 0; k < n; ++k) {
    Ray& ray = rays[count];
    ray.origin = {ox[k], oy[k], oz[k]};
    ray.tnear = 0;
    ray.direction = {wx[k], wy[k], wz[k]};
    ray.tfar = tfar[k];
    owner[count] = uint32_t(k);
    count += hitMask[k] > 0 ? 1 : 0;
  }
  return count;
}

// lit[k] = 1 where U_l > 0 (in some channel), else 0.
void MarkLitPixels(TileWork& w) {
  const size_t n = w.pixel.size();
  w.lit.resize(n);
  const float* __restrict r = w.simdTerms.unshadowed[0].data();
  const float* __restrict g = w.simdTerms.unshadowed[1].data();
  const float* __restrict b = w.simdTerms.unshadowed[2].data();
  float* __restrict lit = w.lit.data();
  for (size_t k = 0; k < n; ++k) lit[k] = MaxComponent(Vec3f{r[k], g[k], b[k]}) > 0 ? 1.0f : 0.0f;
}

// U_l and the lobes' hit probabilities at every pixel of the tile: by the SIMD kernels, or by
// the scalar reference when isa is Scalar; U_l in w.simdTerms.unshadowed either way, and lit.
// The conditioned lobes also need the clipped light. w.terms is filled only when allTerms (the
// scalar sampling's ShadowRayMis reads them; the SIMD sampling reads w.simdTerms).
void ShadeTile(SimdIsa isa, const AreaLight& light, const LightGeometry* geometry, bool conditioned, bool allTerms,
               TileWork& w) {
  const size_t n = w.pixel.size();
  if (isa == SimdIsa::Scalar) {
    w.simdTerms.Resize(PaddedSimdCount(n));
    for (size_t k = 0; k < n; ++k) {
      w.terms[k] = w.shader[k].Shade(light, conditioned ? &w.clipped[k] : nullptr);
      for (int c = 0; c < 3; ++c) w.simdTerms.unshadowed[c][k] = w.terms[k].unshadowed[c];
    }
    MarkLitPixels(w);
    return;
  }
  ShadeAnalyticSimd(isa, w.simdPoints, *geometry, w.simdTerms);
  MarkLitPixels(w);
  if (!allTerms) return;
  for (size_t k = 0; k < n; ++k) {
    AnalyticLightTerms& t = w.terms[k];
    t.unshadowed = {w.simdTerms.unshadowed[0][k], w.simdTerms.unshadowed[1][k], w.simdTerms.unshadowed[2][k]};
    t.diffuseIntegral = w.simdTerms.diffuseIntegral[k];
    t.specularIntegral = w.simdTerms.specularIntegral[k];
    t.diffuseAlbedo = w.simdPoints.DiffuseAlbedo(k);
    t.specularAlbedo = w.simdPoints.SpecularAlbedo(k);
    if (conditioned) {
      if (w.lit[k] > 0) w.shader[k].ClipLight(light, w.clipped[k]);
      else w.clipped[k].count = 0;
    }
  }
}

// Visibility of 'rays' in Embree packets, into 'occluded'; logged where bench asks for them.
void TraceRays(const EmbreeScene& accel, const LightingOptions& options, const Tile& tile, std::span<const Ray> rays,
               std::vector<uint8_t>& occluded, TileWork& w) {
  const auto t0 = Clock::now();
  occluded.resize(rays.size());
  if (!rays.empty()) accel.Occluded(rays, occluded);
  w.shadowRays += rays.size();
  w.traceMs += MillisecondsSince(t0);
  if (options.rayLog) {
    auto& log = (*options.rayLog)[size_t(tile.index)];
    log.insert(log.end(), rays.begin(), rays.end());
  }
}

// The pass-wide inputs of a tile's sampling.
struct PassInputs {
  const Scene& scene;
  const EmbreeScene& accel;
  const GBuffer& g;
  const LightingOptions& options;
  const ScreenSampler& sampler;
  const std::vector<LightGeometry>& geometry;
  const std::vector<SamplingLight>& samplingLights;  // empty: no SIMD sampling
  bool conditioned;
  bool scalarPoints;  // some light needs the scalar per-point state
  int spp;
  bool perLightOutputs;  // the per-light ratio, average visibility and hard shadow are written
};

// Samples first..last-1 of every pixel with U_l > 0 by the SIMD kernel (the paper's mixture on a
// rectangle): the same numbers as ShadowRayMis in the scalar path. One sample index at a time
// over the tile: its rays are traced at once and summed into U_N and S_N per pixel, in loops
// over the tile's planes that vectorise (the same sums, in the same order, as the scalar path).
void SampleLightSimd(const PassInputs& in, const SamplingLight& light, uint32_t l, int first, int last,
                     const Tile& tile, TileWork& w) {
  auto t0 = Clock::now();
  const SimdIsa isa = in.options.isa;
  const size_t n = w.pixel.size();
  if (!w.samplingPointsSet) {
    SetSamplingPointsSimd(isa, w.points, w.simdPoints, w.samplingPoints);
    w.samplingPointsSet = true;
  }
  const float* lit = w.lit.data();
  if (first == 0) {
    SetupSamplingSimd(isa, w.samplingPoints, light, w.simdTerms.diffuseIntegral.data(),
                      w.simdTerms.specularIntegral.data(), w.samplingSetup);
    AddLobeWeights(n, lit, w.simdTerms.unshadowed[0].data(), w.simdTerms.unshadowed[1].data(),
                   w.simdTerms.unshadowed[2].data(), w.samplingSetup[SamplingSetup::LobeProbability],
                   w.lobeProbabilitySum.data(), w.weightSum.data());
  }
  w.samplingNumbers.Resize(PaddedSimdCount(n));
  SamplingNumbers& u = w.samplingNumbers;
  const SamplingResults& r = w.samplingResults;
  const ShadowRayEnds& ends = w.rayEnds;
  w.sampleHit.resize(n);
  w.sampleWeight.resize(n);
  if (w.sampleRays.size() < n) w.sampleRays.resize(n);
  if (w.sampleOwner.size() < n) w.sampleOwner.resize(n);
  float* snR = w.shadowedEstimate[0].data();
  float* snG = w.shadowedEstimate[1].data();
  float* snB = w.shadowedEstimate[2].data();
  float* visibleWeight = w.visibleWeight.data();
  const float* sampleHit = w.sampleHit.data();
  const float* sampleWeight = w.sampleWeight.data();
  for (int j = first; j < last; ++j) {
    const uint32_t index = in.options.firstSample + uint32_t(j);
    in.sampler.Get1D(w.pixelX.data(), w.pixelY.data(), n, l, index, 0, u.strategy.data());
    in.sampler.Get2D(w.pixelX.data(), w.pixelY.data(), n, l, index, 1, u.u0.data(), u.u1.data());
    SampleShadowRaysSimd(isa, w.samplingPoints, light, w.samplingSetup, u, w.samplingResults);
    ShadowRayEndsSimd(isa, w.points, w.samplingResults, w.rayEnds);
    // U_N's sums: a ray is cast where U_l > 0 and counts where it hits the light.
    const float* vr = r.valueR.data();
    const float* vg = r.valueG.data();
    const float* vb = r.valueB.data();
    AddHits(n, lit, r.hit.data(), r.pdf.data(), vr, vg, vb, w.raysCast.data(), w.raysHit.data(), w.sampleHit.data(),
            w.sampleWeight.data(), w.unshadowedEstimate[0].data(), w.unshadowedEstimate[1].data(),
            w.unshadowedEstimate[2].data(), w.hitWeight.data());
    const size_t count = CompactRays(n, sampleHit, ends, r, w.sampleRays.data(), w.sampleOwner.data());
    w.samplingMs += MillisecondsSince(t0);
    TraceRays(in.accel, in.options, tile, std::span<const Ray>(w.sampleRays.data(), count), w.occluded, w);
    // S_N's sums: the hits whose ray reached the light.
    t0 = Clock::now();
    for (size_t c = 0; c < count; ++c) {
      if (w.occluded[c]) continue;
      const uint32_t k = w.sampleOwner[c];
      snR[k] += vr[k];
      snG[k] += vg[k];
      snB[k] += vb[k];
      visibleWeight[k] += sampleWeight[k];
    }
    w.compositeMs += MillisecondsSince(t0);
    t0 = Clock::now();
  }
  w.samplingMs += MillisecondsSince(t0);
}

// The sampler stream of the ray budget (no light has this index): per sample, the pair of
// dimensions 0 gives the light's choice and the strategy's number, the pair 1 the 2-D sample
// of the chosen light's mixture, so that the numbers of a sample index come in one batched
// call for the whole tile.
constexpr uint32_t BudgetStream = 0xffffffffu;

// The ray budget, first half: U_l of every light at every pixel of the tile (summed into U), and
// the per-pixel cumulative luminance of the lights' U_l, the selection pmf's CDF.
void ShadeBudgetLights(const PassInputs& in, const std::vector<uint32_t>& lights, TileWork& w) {
  const size_t n = w.pixel.size();
  const bool scalar = in.options.isa == SimdIsa::Scalar;
  w.budgetLights.clear();
  w.budgetDiffuse.clear();
  w.budgetSpecular.clear();
  w.budgetCdf.clear();
  w.luminance.resize(n);
  for (const uint32_t l : lights) {
    const AreaLight& light = in.scene.lights[l];
    ++w.tileLights;
    bool reaches = !in.options.tileCulling;
    for (size_t k = 0; k < n && !reaches; ++k)
      reaches = LightCanReach(light, w.points.Position(k), w.points.GeometricNormal(k));
    if (!reaches) {
      ++w.culledTileLights;
      continue;
    }
    // U_l, I_D, I_S in SoA: by the kernels (AnalyticTermsSoA), or from the scalar shader's terms.
    AnalyticTermsSoA& terms = w.simdTerms;
    if (scalar) {
      ShadeTile(SimdIsa::Scalar, light, nullptr, false, true, w);
      terms.Resize(PaddedSimdCount(n));
      for (size_t k = 0; k < n; ++k) {
        for (int c = 0; c < 3; ++c) terms.unshadowed[c][k] = w.terms[k].unshadowed[c];
        terms.diffuseIntegral[k] = w.terms[k].diffuseIntegral;
        terms.specularIntegral[k] = w.terms[k].specularIntegral;
      }
    } else {
      ShadeAnalyticSimd(in.options.isa, w.simdPoints, in.geometry[l], terms);
    }
    bool lit = false;
    for (size_t k = 0; k < n; ++k) {
      const Vec3f u{terms.unshadowed[0][k], terms.unshadowed[1][k], terms.unshadowed[2][k]};
      for (int c = 0; c < 3; ++c) w.sums[U][c][k] += u[c];
      const float weight = Luminance(u);
      w.luminance[k] = weight > 0 ? weight : 0.0f;  // (NaN weighs 0)
      lit = lit || weight > 0;
    }
    if (!lit) continue;
    // The light's row of I_D, I_S and of the cumulative luminance over the tile's lit lights.
    const size_t row = w.budgetCdf.size();
    w.budgetLights.push_back(l);
    w.budgetDiffuse.insert(w.budgetDiffuse.end(), terms.diffuseIntegral.begin(),
                           terms.diffuseIntegral.begin() + ptrdiff_t(n));
    w.budgetSpecular.insert(w.budgetSpecular.end(), terms.specularIntegral.begin(),
                            terms.specularIntegral.begin() + ptrdiff_t(n));
    w.budgetCdf.resize(row + n);
    for (size_t k = 0; k < n; ++k) w.budgetCdf[row + k] = (row > 0 ? w.budgetCdf[row - n + k] : 0.0f) + w.luminance[k];
  }
  const size_t count = w.budgetLights.size();
  w.pixelCdf.resize(count * n);
  for (size_t t = 0; t < count; ++t)
    for (size_t k = 0; k < n; ++k) w.pixelCdf[k * count + t] = w.budgetCdf[t * n + k];
}

// The ray budget's choice for pixel k with number u in [0, 1): the first light whose cumulative
// luminance exceeds u times the total (never one of luminance 0), and its probability.
uint32_t ChooseLight(const TileWork& w, size_t k, float u, float& probability) {
  const size_t count = w.budgetLights.size();
  const float* cdf = &w.pixelCdf[k * count];
  const float total = cdf[count - 1];
  const float target = u * total;
  // The first light whose cumulative luminance exceeds the target.
  size_t lo = size_t(std::upper_bound(cdf, cdf + count - 1, target) - cdf);
  // u just below 1 can round u * total up to the total: never return a light of weight 0.
  auto below = [&](size_t t) { return t > 0 ? cdf[t - 1] : 0.0f; };
  while (lo > 0 && !(cdf[lo] > below(lo))) --lo;
  probability = (cdf[lo] - below(lo)) / total;
  return uint32_t(lo);
}

// The ray budget, second half: samples first..last-1 of every pixel, each choosing its light
// (ChooseLight), grouped by light and drawn by that light's sampler (the SIMD kernel on the
// chosen pixels' rows, or ShadowRayMis); values divided by the choice's probability.
void SampleBudgetBatch(const PassInputs& in, int first, int last, TileWork& w) {
  const size_t n = w.pixel.size(), count = w.budgetLights.size();
  if (count == 0) return;
  const LightingOptions& options = in.options;
  // The choices, counted per light, then grouped by light (a counting sort).
  w.choiceCount.assign(count, 0);
  w.choicePixel.clear();
  w.choiceSample.clear();
  w.choiceProbability.clear();
  w.choiceLight.clear();
  for (auto& v : w.choiceNumbers) v.clear();
  for (auto& v : w.tileNumbers) v.resize(n);
  for (int j = first; j < last; ++j) {
    const uint32_t index = options.firstSample + uint32_t(j);
    float* choice = w.tileNumbers[0].data();
    in.sampler.Get2D(w.pixelX.data(), w.pixelY.data(), n, BudgetStream, index, 0, choice, w.tileNumbers[1].data());
    in.sampler.Get2D(w.pixelX.data(), w.pixelY.data(), n, BudgetStream, index, 1, w.tileNumbers[2].data(),
                     w.tileNumbers[3].data());
    for (size_t k = 0; k < n; ++k) {
      if (!(w.pixelCdf[k * count + count - 1] > 0)) continue;
      float probability = 0;
      const uint32_t t = ChooseLight(w, k, choice[k], probability);
      w.choicePixel.push_back(uint32_t(k));
      w.choiceSample.push_back(index);
      w.choiceProbability.push_back(probability);
      w.choiceLight.push_back(t);
      for (int d = 0; d < 3; ++d) w.choiceNumbers[d].push_back(w.tileNumbers[1 + d][k]);
      ++w.choiceCount[t];
    }
  }
  const size_t choices = w.choicePixel.size();
  w.groupedPixel.resize(choices);
  w.groupedSample.resize(choices);
  w.groupedProbability.resize(choices);
  for (auto& v : w.groupedNumbers) v.resize(choices);
  std::vector<uint32_t>& start = w.choiceStart;
  start.assign(count + 1, 0);
  for (size_t t = 0; t < count; ++t) start[t + 1] = start[t] + w.choiceCount[t];
  w.choiceNext.assign(start.begin(), start.end() - 1);
  for (size_t c = 0; c < choices; ++c) {
    const uint32_t slot = w.choiceNext[w.choiceLight[c]]++;
    w.groupedPixel[slot] = w.choicePixel[c];
    w.groupedSample[slot] = w.choiceSample[c];
    w.groupedProbability[slot] = w.choiceProbability[c];
    for (int d = 0; d < 3; ++d) w.groupedNumbers[d][slot] = w.choiceNumbers[d][c];
  }

  auto addSample = [&](uint32_t k, float probability, Vec3f value, float pdf, Vec3f wi, float distance) {
    ++w.raysHit[k];
    const Vec3f weighted = value * (1 / probability);
    for (int c = 0; c < 3; ++c) w.unshadowedEstimate[c][k] += weighted[c];
    w.hitWeight[k] += 1 / (pdf * probability);
    w.rays.push_back(ShadowRay(w.points.Position(k), w.points.GeometricNormal(k), wi, distance));
    w.rayOwner.push_back(k);
    w.rayValue.push_back(weighted);
    w.rayWeight.push_back(1 / (pdf * probability));
  };
  for (size_t t = 0; t < count; ++t) {
    const size_t begin = start[t], end = start[t + 1], m = end - begin;
    if (m == 0) continue;
    const uint32_t l = w.budgetLights[t];
    const AreaLight& polygon = in.scene.lights[l];
    for (size_t c = begin; c < end; ++c) ++w.raysCast[w.groupedPixel[c]];
    if (!in.samplingLights.empty() && SimdSamplingSupports(polygon)) {
      // The chosen pixels' rows, their integrals and numbers, through the SIMD kernels.
      if (!w.samplingPointsSet) {
        SetSamplingPointsSimd(options.isa, w.points, w.simdPoints, w.samplingPoints);
        w.samplingPointsSet = true;
      }
      SamplingPoints& rows = w.chosenPoints;
      rows.Resize(m);
      w.chosenDiffuseIntegral.resize(PaddedSimdCount(m));
      w.chosenSpecularIntegral.resize(PaddedSimdCount(m));
      w.samplingNumbers.Resize(PaddedSimdCount(m));
      const uint32_t* chosen = &w.groupedPixel[begin];
      for (int f = 0; f < SamplingPoints::FieldCount; ++f) {  // field by field: one gather each
        const float* from = w.samplingPoints.field[f].data();
        float* to = rows.field[f].data();
        for (size_t r = 0; r < m; ++r) to[r] = from[chosen[r]];
      }
      for (size_t r = 0; r < m; ++r) {
        const uint32_t k = chosen[r];
        w.chosenDiffuseIntegral[r] = w.budgetDiffuse[t * n + k];
        w.chosenSpecularIntegral[r] = w.budgetSpecular[t * n + k];
      }
      std::copy_n(&w.groupedNumbers[0][begin], m, w.samplingNumbers.strategy.begin());
      std::copy_n(&w.groupedNumbers[1][begin], m, w.samplingNumbers.u0.begin());
      std::copy_n(&w.groupedNumbers[2][begin], m, w.samplingNumbers.u1.begin());
      rows.Pad();
      for (size_t r = m; r < PaddedSimdCount(m); ++r) {
        w.chosenDiffuseIntegral[r] = w.chosenDiffuseIntegral[m - 1];
        w.chosenSpecularIntegral[r] = w.chosenSpecularIntegral[m - 1];
        w.samplingNumbers.strategy[r] = w.samplingNumbers.strategy[m - 1];
        w.samplingNumbers.u0[r] = w.samplingNumbers.u0[m - 1];
        w.samplingNumbers.u1[r] = w.samplingNumbers.u1[m - 1];
      }
      const SamplingLight& simdLight = in.samplingLights[l];
      SetupSamplingSimd(options.isa, rows, simdLight, w.chosenDiffuseIntegral.data(), w.chosenSpecularIntegral.data(),
                        w.samplingSetup);
      SampleShadowRaysSimd(options.isa, rows, simdLight, w.samplingSetup, w.samplingNumbers, w.samplingResults);
      const SamplingResults& out = w.samplingResults;
      const float* lobe = w.samplingSetup[SamplingSetup::LobeProbability];
      for (size_t r = 0; r < m; ++r) {
        const uint32_t k = w.groupedPixel[begin + r];
        w.lobeProbabilitySum[k] += lobe[r];
        w.weightSum[k] += 1;
        if (out.hit[r] > 0)
          addSample(k, w.groupedProbability[begin + r], Vec3f{out.valueR[r], out.valueG[r], out.valueB[r]}, out.pdf[r],
                    Vec3f{out.wx[r], out.wy[r], out.wz[r]}, out.distance[r]);
      }
    } else {
      for (size_t c = begin; c < end; ++c) {
        const uint32_t k = w.groupedPixel[c], index = w.groupedSample[c];
        // What ShadowRayMis reads of the light's terms: the integrals and the lobes' albedos.
        AnalyticLightTerms terms;
        terms.diffuseIntegral = w.budgetDiffuse[t * n + k];
        terms.specularIntegral = w.budgetSpecular[t * n + k];
        terms.diffuseAlbedo = w.shader[k].DiffuseAlbedo();
        terms.specularAlbedo = w.shader[k].SpecularAlbedo();
        ClippedLight clipped;
        if (in.conditioned) w.shader[k].ClipLight(polygon, clipped);
        const ScalarMis scalar(w, k, polygon, terms, in.conditioned ? &clipped : nullptr);
        w.lobeProbabilitySum[k] += scalar.mis->LobeProbability();
        w.weightSum[k] += 1;
        const float uStrategy = w.groupedNumbers[0][c];
        const Vec2f u{w.groupedNumbers[1][c], w.groupedNumbers[2][c]};
        const auto sample =
            scalar.mis->Sample(uStrategy, u, HashKey(options.seed, w.pixel[k], (uint64_t(l) << 32) | index));
        if (sample && sample->hitsLight)
          addSample(k, w.groupedProbability[c], sample->value, sample->pdf, sample->wi, sample->distance);
      }
    }
  }
}

// Visibility of the batch's rays w.rays (made with their owner, value and weight, by the
// scalar sampling or the ray budget) and of the hard-shadow rays, and their S_N terms.
void TraceBatch(const EmbreeScene& accel, const LightingOptions& options, const Tile& tile, TileWork& w) {
  TraceRays(accel, options, tile, w.rays, w.occluded, w);
  TraceRays(accel, options, tile, w.hardRays, w.hardOccluded, w);
  const auto t0 = Clock::now();
  for (size_t r = 0; r < w.rays.size(); ++r) {
    if (w.occluded[r]) continue;
    const uint32_t k = w.rayOwner[r];
    for (int c = 0; c < 3; ++c) w.shadowedEstimate[c][k] += w.rayValue[r][c];
    w.visibleWeight[k] += w.rayWeight[r];
  }
  for (size_t r = 0; r < w.hardRays.size(); ++r)
    if (!w.hardOccluded[r]) w.hardVisibility[w.hardOwner[r]] = 1;
  w.compositeMs += MillisecondsSince(t0);
}

void ClearBatch(TileWork& w) {
  w.rays.clear();
  w.rayOwner.clear();
  w.rayValue.clear();
  w.rayWeight.clear();
  w.hardRays.clear();
  w.hardOwner.clear();
}

// U_l S_N,l / U_N,l per channel (RatioChannel).
Vec3f PerLightRatioTerm(Vec3f u, Vec3f sn, Vec3f un) {
  auto channel = [](float u, float s, float n) { return u * RatioChannel(s, n, u); };
  return {channel(u.x, sn.x, un.x), channel(u.y, sn.y, un.y), channel(u.z, sn.z, un.z)};
}

// The tile's shading points (its valid pixels), the light-independent part of the LTC (the SIMD
// set-up, or the scalar per-point state where a scalar path needs it) and zeroed sums.
void SetUpTile(const PassInputs& in, const Tile& tile, TileWork& w) {
  const GBuffer& g = in.g;
  const LightingOptions& options = in.options;
  const bool conditioned = in.conditioned;
  auto t0 = Clock::now();
  PrefetchShadingRecords(g, tile);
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
  w.points.Gather(g, w.pixel);
  if (options.isa != SimdIsa::Scalar) {
    SetupAnalyticSimd(options.isa, w.points, w.simdPoints);
    w.samplingPointsSet = false;
  }
  w.surface.clear();
  w.woLocal.clear();
  w.shader.clear();
  w.bsdf.clear();
  if (in.scalarPoints)
    for (size_t k = 0; k < n; ++k) {
      w.surface.push_back(g.Surface(w.pixel[k]));
      const SurfacePoint& s = w.surface.back();
      w.woLocal.push_back(s.shading.ToLocal(s.wo));
      w.shader.emplace_back(s);
      w.bsdf.emplace_back(s.bsdf);
    }
  w.terms.resize(n);
  if (conditioned) w.clipped.resize(n);
  w.hitWeight.resize(n);
  w.visibleWeight.resize(n);
  w.hardVisibility.resize(n);
  // The sums hold one more, zero, entry: what WriteTile writes where a pixel is not valid.
  for (int o : {U, UN, SN}) AssignPlanes(w.sums[o], n + 1);
  if (in.perLightOutputs)
    for (int o : {PerLightRatio, AverageVisibility, HardShadow}) AssignPlanes(w.sums[o], n + 1);
  w.lobeProbabilitySum.assign(n, 0);
  w.weightSum.assign(n, 0);
  w.raysCast.assign(n, 0);
  w.raysHit.assign(n, 0);
  w.analyticMs += MillisecondsSince(t0);
}

// The ray budget's sampling of the tile: K rays per pixel over all lights.
void SampleTileWithBudget(const PassInputs& in, const std::vector<uint32_t>& lights, const Tile& tile, TileWork& w) {
  const LightingOptions& options = in.options;
  const size_t n = w.pixel.size();
  AssignPlanes(w.unshadowedEstimate, n);
  AssignPlanes(w.shadowedEstimate, n);
  w.hitWeight.assign(n, 0.0f);
  w.visibleWeight.assign(n, 0.0f);
  auto t0 = Clock::now();
  ShadeBudgetLights(in, lights, w);
  w.analyticMs += MillisecondsSince(t0);
  for (int first = 0; first < options.rayBudget; first += SampleBatch) {
    t0 = Clock::now();
    ClearBatch(w);
    SampleBudgetBatch(in, first, std::min(options.rayBudget, first + SampleBatch), w);
    w.samplingMs += MillisecondsSince(t0);
    TraceBatch(in.accel, options, tile, w);
  }
  const float inverseBudget = 1.0f / float(options.rayBudget);
  for (int c = 0; c < 3; ++c)
    for (size_t k = 0; k < n; ++k) {
      w.sums[UN][c][k] = w.unshadowedEstimate[c][k] * inverseBudget;
      w.sums[SN][c][k] = w.shadowedEstimate[c][k] * inverseBudget;
    }
}

// Samples first..last-1 of light l at every pixel with U_l > 0, by the scalar reference
// (ShadowRayMis): lights the SIMD kernel does not handle, the conditioned variant, the scalar ISA.
void SampleBatchScalar(const PassInputs& in, uint32_t l, int first, int last, TileWork& w) {
  const AreaLight& light = in.scene.lights[l];
  const LightingOptions& options = in.options;
  for (size_t k = 0; k < w.pixel.size(); ++k) {
    const AnalyticLightTerms& t = w.terms[k];
    if (!(MaxComponent(t.unshadowed) > 0)) continue;
    const SurfacePoint& s = w.surface[k];
    const ScalarMis scalar(w, k, light, t, in.conditioned ? &w.clipped[k] : nullptr);
    const ShadowRayMis& mis = *scalar.mis;
    if (first == 0) {
      const float weight = Luminance(t.unshadowed);
      w.lobeProbabilitySum[k] += weight * mis.LobeProbability();
      w.weightSum[k] += weight;
    }
    for (int j = first; j < last; ++j) {
      const uint32_t index = options.firstSample + uint32_t(j);
      const float uStrategy = in.sampler.Get1D(w.pixelX[k], w.pixelY[k], l, index, 0);
      const Vec2f u = in.sampler.Get2D(w.pixelX[k], w.pixelY[k], l, index, 1);
      ++w.raysCast[k];
      const auto sample = mis.Sample(uStrategy, u, HashKey(options.seed, w.pixel[k], (uint64_t(l) << 32) | index));
      if (!sample || !sample->hitsLight) continue;
      ++w.raysHit[k];
      for (int c = 0; c < 3; ++c) w.unshadowedEstimate[c][k] += sample->value[c];
      w.hitWeight[k] += 1 / sample->pdf;
      w.rays.push_back(ShadowRay(s.position, s.ng, sample->wi, sample->distance));
      w.rayOwner.push_back(uint32_t(k));
      w.rayValue.push_back(sample->value);
      w.rayWeight.push_back(1 / sample->pdf);
    }
  }
}

// One ray per pixel towards light l's centroid, a sphere's nearest point (the hard-shadow method).
void AddHardShadowRays(const AreaLight& light, TileWork& w) {
  for (size_t k = 0; k < w.pixel.size(); ++k) {
    if (!(w.lit[k] > 0)) continue;
    const Vec3f position = w.points.Position(k), ng = w.points.GeometricNormal(k);
    const Vec3f d = light.PointSeenFrom(position) - position;
    const float distance = Length(d);
    if (distance > 0 && Dot(d, ng) > 0) {
      w.hardRays.push_back(ShadowRay(position, ng, d / distance, distance));
      w.hardOwner.push_back(uint32_t(k));
    }
  }
}

// This light's share of every method's image, at the pixels it lights: U_l, U_N and S_N (the
// estimates over spp), and the per-light outputs where they are written.
void AddLightShare(const PassInputs& in, TileWork& w) {
  const size_t n = w.pixel.size();
  const float inverseSpp = 1.0f / float(in.spp);
  const float* lit = w.lit.data();
  for (int c = 0; c < 3; ++c)
    AddShare(n, lit, w.simdTerms.unshadowed[c].data(), w.unshadowedEstimate[c].data(), w.shadowedEstimate[c].data(),
             inverseSpp, w.sums[U][c].data(), w.sums[UN][c].data(), w.sums[SN][c].data());
  if (!in.perLightOutputs) return;
  auto at = [](const auto& planes, size_t k) { return Vec3f{planes[0][k], planes[1][k], planes[2][k]}; };
  auto add = [](Planes& planes, size_t k, Vec3f v) {
    for (int c = 0; c < 3; ++c) planes[c][k] += v[c];
  };
  for (size_t k = 0; k < n; ++k) {
    if (!(lit[k] > 0)) continue;
    const Vec3f u = at(w.simdTerms.unshadowed, k);
    const Vec3f un = at(w.unshadowedEstimate, k) * inverseSpp, sn = at(w.shadowedEstimate, k) * inverseSpp;
    add(w.sums[PerLightRatio], k, PerLightRatioTerm(u, sn, un));
    const float visibility = w.hitWeight[k] > 0 ? w.visibleWeight[k] / w.hitWeight[k] : 1;
    add(w.sums[AverageVisibility], k, u * visibility);
    add(w.sums[HardShadow], k, u * w.hardVisibility[k]);
  }
}

// The paper's sampling of one light over the tile: U_l, N = spp rays per pixel (in batches of
// at most SampleBatch samples, so that the tile's rays take bounded memory for any N; the same
// samples, keyed by index, in any batching), their visibility, and the light's share of every
// method's image.
void SampleTileLight(const PassInputs& in, uint32_t l, const Tile& tile, TileWork& w) {
  const AreaLight& light = in.scene.lights[l];
  const LightingOptions& options = in.options;
  const size_t n = w.pixel.size();
  ++w.tileLights;
  // Tile light culling: a light that cannot reach any pixel of the tile has U = 0 there.
  if (options.tileCulling) {
    bool reaches = false;
    for (size_t k = 0; k < n && !reaches; ++k)
      reaches = LightCanReach(light, w.points.Position(k), w.points.GeometricNormal(k));
    if (!reaches) {
      ++w.culledTileLights;
      return;
    }
  }
  // The paper's mixture on a rectangle runs in the SIMD kernel; other lights, the conditioned
  // variant and the scalar ISA in ShadowRayMis.
  const bool simdSampling = !in.samplingLights.empty() && SimdSamplingSupports(light);
  auto t0 = Clock::now();
  ShadeTile(options.isa, light, in.geometry.empty() ? nullptr : &in.geometry[l], in.conditioned,
            !simdSampling || in.conditioned, w);
  w.analyticMs += MillisecondsSince(t0);

  AssignPlanes(w.unshadowedEstimate, n);
  AssignPlanes(w.shadowedEstimate, n);
  w.hitWeight.assign(n, 0.0f);
  w.visibleWeight.assign(n, 0.0f);
  w.hardVisibility.assign(n, 0.0f);
  for (int first = 0; first < in.spp; first += SampleBatch) {
    const int last = std::min(in.spp, first + SampleBatch);
    if (simdSampling) SampleLightSimd(in, in.samplingLights[l], l, first, last, tile, w);
    t0 = Clock::now();
    ClearBatch(w);
    if (!simdSampling) SampleBatchScalar(in, l, first, last, w);
    if (options.hardShadows && first == 0) AddHardShadowRays(light, w);
    w.samplingMs += MillisecondsSince(t0);
    TraceBatch(in.accel, options, tile, w);
  }
  t0 = Clock::now();
  AddLightShare(in, w);
  w.compositeMs += MillisecondsSince(t0);
}

// The probabilities AOV, then the tile's outputs written once: its valid pixels (in row order,
// like w.pixel) and zeros elsewhere.
void WriteTile(const PassInputs& in, const Tile& tile, Image* const* images, const bool* written, TileWork& w) {
  const size_t n = w.pixel.size();
  const bool scalar = in.options.isa == SimdIsa::Scalar;
  auto t0 = Clock::now();
  if (written[Probabilities]) {
    Planes& probabilities = w.sums[Probabilities];
    AssignPlanes(probabilities, n + 1);
    for (size_t k = 0; k < n; ++k) {
      const float diffuse = Luminance(scalar ? w.shader[k].DiffuseAlbedo() : w.simdPoints.DiffuseAlbedo(k));
      const float specular = Luminance(scalar ? w.shader[k].SpecularAlbedo() : w.simdPoints.SpecularAlbedo(k));
      probabilities[0][k] = w.weightSum[k] > 0 ? w.lobeProbabilitySum[k] / w.weightSum[k] : 0;
      probabilities[1][k] = diffuse + specular > 0 ? diffuse / (diffuse + specular) : 1;
      probabilities[2][k] = w.raysCast[k] > 0 ? float(w.raysHit[k]) / float(w.raysCast[k]) : 0;
    }
  }
  // Row by row: each output's row made here, then streamed to the image (util/stream_store.h).
  const size_t tileWidth = size_t(tile.x1 - tile.x0);
  w.outputRow.resize(tileWidth);
  w.rowSource.resize(tileWidth);
  uint32_t* __restrict source = w.rowSource.data();
  size_t next = 0;
  for (int y = tile.y0; y < tile.y1; ++y) {
    const size_t first = in.g.Index(tile.x0, y);
    // Each column's entry in the sums: its valid pixel's, or n (zero).
    for (size_t j = 0; j < tileWidth; ++j) {
      const bool valid = next < n && w.pixel[next] == first + j;
      source[j] = valid ? uint32_t(next) : uint32_t(n);
      next += valid;
    }
    for (int o = 0; o < OutputCount; ++o) {
      if (!written[o]) continue;
      const float* __restrict r = w.sums[o][0].data();
      const float* __restrict g = w.sums[o][1].data();
      const float* __restrict b = w.sums[o][2].data();
      float* __restrict row = &w.outputRow[0].x;
      for (size_t j = 0; j < tileWidth; ++j) {
        row[3 * j] = r[source[j]];
        row[3 * j + 1] = g[source[j]];
        row[3 * j + 2] = b[source[j]];
      }
      StreamBytes(images[o]->Data() + first * 3, w.outputRow.data(), tileWidth * sizeof(Vec3f));
    }
  }
  StreamFence();
  w.compositeMs += MillisecondsSince(t0);
}

}  // namespace

ShadowSampling ParseShadowSampling(const std::string& name) {
  if (name == "paper") return ShadowSampling::Paper;
  if (name == "conditioned") return ShadowSampling::Conditioned;
  throw std::invalid_argument("unknown shadow sampling '" + name + "' (paper or conditioned)");
}

bool LightCanReach(const AreaLight& light, Vec3f p, Vec3f ng) { return light.Faces(p) && light.ReachesAbove(p, ng); }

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
  Image* const images[OutputCount] = {&out.unshadowed,    &out.unshadowedEstimate, &out.shadowedEstimate,
                                      &out.perLightRatio, &out.averageVisibility,  &out.hardShadow,
                                      &out.probabilities};
  if (options.rayBudget > 0 && (options.spp != 1 || options.hardShadows))
    throw std::invalid_argument("the ray budget takes spp 1 and no hard shadows");
  // U, U_N and S_N always; the others only when asked for (LightingOptions::allOutputs) and,
  // under a ray budget, the probabilities only (the other three are per-light terms).
  bool written[OutputCount];
  for (int o = 0; o < OutputCount; ++o)
    written[o] = o <= SN || (options.allOutputs && (options.rayBudget == 0 || o == Probabilities));
  for (int o = 0; o < OutputCount; ++o) {
    Image& image = *images[o];
    if (!written[o]) image = Image();
    else if (image.Width() != width || image.Height() != height || image.Channels() != 3)
      image = Image(width, height, 3);
  }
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
  std::vector<LightGeometry> geometry;        // per scene light, for the SIMD kernels
  std::vector<SamplingLight> samplingLights;  // per scene light, for the SIMD sampling
  if (options.isa != SimdIsa::Scalar)
    for (const AreaLight& light : scene.lights) geometry.emplace_back(light);
  if (options.isa != SimdIsa::Scalar && !conditioned)
    for (const AreaLight& light : scene.lights) samplingLights.emplace_back(light);
  // The scalar per-point state is built only where something needs it.
  bool scalarPoints = options.isa == SimdIsa::Scalar || conditioned;
  for (const uint32_t l : lights) scalarPoints = scalarPoints || !SimdSamplingSupports(scene.lights[l]);
  ProgressBar progress("lighting", uint64_t(TileCount(width, height, TileSize)), options.progressBar);
  const PassInputs inputs{scene,
                          accel,
                          g,
                          options,
                          sampler,
                          geometry,
                          samplingLights,
                          conditioned,
                          scalarPoints,
                          spp,
                          written[PerLightRatio]};

  ParallelForTiles(width, height, TileSize, [&](const Tile& tile) {
    const FlushToZeroScope ftz;
    TileWork& w = workers.local();
    SetUpTile(inputs, tile, w);
    if (options.rayBudget > 0) SampleTileWithBudget(inputs, lights, tile, w);
    else
      for (const uint32_t l : lights) SampleTileLight(inputs, l, tile, w);
    WriteTile(inputs, tile, images, written, w);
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
