#include "penumbra/render/edge_antialias.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/math/rng.h"
#include "penumbra/math/sampler.h"
#include "penumbra/render/analytic_simd.h"
#include "penumbra/render/camera.h"
#include "penumbra/util/flush_to_zero.h"
#include "penumbra/util/timer.h"

namespace penumbra {
namespace {

constexpr float MatchNormalCos = 0.9f;  // ~25 degrees
constexpr float EdgeContrast = 0.05f;   // relative luminance difference worth resolving
constexpr int EmitterEdgeFactor = 16;   // sub-samples of a light's silhouette, in units of K

// The covered pixels of a 3x3 neighbourhood, with their shading factors
//   F_q = (I_q - emitted_q) / U_q   (per channel; 1 where U_q = 0 or without U).
struct Neighbourhood {
  struct Pixel {
    Vec3f position, normal, factor;
    uint32_t object, material;
  };
  Pixel pixels[9];
  int count = 0;

  Neighbourhood(const GBuffer& g, const Image& image, const Image* unshadowed, int x, int y) {
    for (int qy = std::max(0, y - 1); qy <= std::min(g.height - 1, y + 1); ++qy)
      for (int qx = std::max(0, x - 1); qx <= std::min(g.width - 1, x + 1); ++qx) {
        const size_t q = g.Index(qx, qy);
        if (!g.valid[q]) continue;
        Pixel& p = pixels[count++];
        p.position = g.position[q];
        p.normal = g.shadingNormal[q];
        p.object = g.object[q];
        p.material = g.material[q];
        p.factor = Vec3f{1};
        if (!unshadowed) continue;
        const Vec3f lit = image.Rgb(qx, qy) - g.emitted[q], u = unshadowed->Rgb(qx, qy);
        for (int c = 0; c < 3; ++c)
          if (u[c] > 0) p.factor[c] = lit[c] / u[c];
      }
  }

  // The factor of the pixel whose surface s lies on: the same object and material, normals
  // within MatchNormalCos, the nearest point; else the nearest point of any surface.
  Vec3f FactorAt(const SurfacePoint& s) const {
    int same = -1, any = -1;
    float sameDistance = std::numeric_limits<float>::infinity(), anyDistance = sameDistance;
    for (int k = 0; k < count; ++k) {
      const Pixel& p = pixels[k];
      const Vec3f d = s.position - p.position;
      const float distance = Dot(d, d);
      if (distance < anyDistance) anyDistance = distance, any = k;
      if (p.object == s.object && p.material == s.material && Dot(p.normal, s.shading.z) > MatchNormalCos &&
          distance < sameDistance)
        sameDistance = distance, same = k;
    }
    const int k = same >= 0 ? same : any;
    return k >= 0 ? pixels[k].factor : Vec3f{1};
  }
};

// Per thread, reused from batch to batch.
struct EdgeWork {
  std::vector<Ray> rays;
  std::vector<RayHit> hits;
  std::vector<int32_t> surfaceOf;  // per ray: index into 'surfaces', -1 on a miss
  std::vector<SurfacePoint> surfaces;
  std::vector<Vec3f> shaded;      // U + emission per surface
  std::vector<SurfacePoint> lit;  // the surfaces that reflect light, and their U + emission
  std::vector<uint32_t> litIndex;
  std::vector<Vec3f> litShaded;
  AnalyticScratch scratch;
};

// Sub-samples [first, first + count) of the Sobol sequence for each pixel of 'pixels' (indices
// into 'edges'): their sum into sum[e], and whether the pixel lies on a light's silhouette (its
// 3x3 pixels' centres see an emitter and something else).
void SubSample(const Scene& scene, const EmbreeScene& accel, const GBuffer& g, const Image& image,
               const Image* unshadowed, const EdgeAntialiasOptions& options, const CameraRays& cameraRays,
               std::span<const LightGeometry> geometry, std::span<const uint32_t> edges,
               std::span<const uint32_t> pixels, int first, int count, std::vector<Vec3f>& sum,
               std::vector<uint8_t>& mixed, tbb::enumerable_thread_specific<EdgeWork>& workers) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels.size(), 16), [&](const tbb::blocked_range<size_t>& batch) {
    const FlushToZeroScope ftz;
    EdgeWork& w = workers.local();
    // 'count' rays per pixel through its scrambled Sobol points (coherent packets of neighbouring rays).
    w.rays.clear();
    for (size_t b = batch.begin(); b < batch.end(); ++b) {
      const uint32_t p = edges[pixels[b]];
      const uint64_t h = HashKey(options.seed, p, 0xED6E);
      for (int k = first; k < first + count; ++k) {
        const Point2u r = ScrambledSobol2D(h, uint32_t(k));
        w.rays.push_back(cameraRays.Generate(float(p % uint32_t(g.width)) + BitsToUnitFloat(r.x),
                                             float(p / uint32_t(g.width)) + BitsToUnitFloat(r.y)));
      }
    }
    w.hits.resize(w.rays.size());
    accel.IntersectCamera(w.rays, w.hits);
    w.surfaces.clear();
    w.surfaceOf.assign(w.rays.size(), -1);
    for (size_t r = 0; r < w.rays.size(); ++r)
      if (w.hits[r].triangle != NoHit) {
        w.surfaceOf[r] = int32_t(w.surfaces.size());
        w.surfaces.push_back(ResolveSurface(scene, w.rays[r], w.hits[r]));
      }
    // Black surfaces (lights' own) reflect nothing: only the others are shaded, so that a
    // light's silhouette costs its rays and not its U.
    w.lit.clear();
    w.litIndex.clear();
    w.shaded.resize(w.surfaces.size());
    for (size_t k = 0; k < w.surfaces.size(); ++k) {
      const BsdfParams& b = w.surfaces[k].bsdf;
      w.shaded[k] = w.surfaces[k].emitted;
      if (MaxComponent(b.diffuse) > 0 || MaxComponent(b.f0) > 0 || MaxComponent(b.f90) > 0) {
        w.litIndex.push_back(uint32_t(k));
        w.lit.push_back(w.surfaces[k]);
      }
    }
    w.litShaded.resize(w.lit.size());
    ShadePoints(scene, geometry, options.isa, w.lit, w.litShaded, w.scratch);
    for (size_t k = 0; k < w.lit.size(); ++k) w.shaded[w.litIndex[k]] = w.litShaded[k];
    for (size_t b = batch.begin(); b < batch.end(); ++b) {
      const uint32_t e = pixels[b];
      const int x = int(edges[e] % uint32_t(g.width)), y = int(edges[e] / uint32_t(g.width));
      const Neighbourhood around(g, image, unshadowed, x, y);
      for (int k = 0; k < count; ++k) {
        const int32_t si = w.surfaceOf[(b - batch.begin()) * size_t(count) + size_t(k)];
        if (si < 0) continue;  // the background is black
        const SurfacePoint& s = w.surfaces[size_t(si)];
        sum[e] += s.emitted + (w.shaded[size_t(si)] - s.emitted) * around.FactorAt(s);
      }
      // Whether the 3x3 pixels' centres see both an emitter and something else: decided from
      // the G-buffer alone, not from the sub-samples (refining where they happened to disagree
      // would bias the mean: pixels left alone keep their error).
      int emitting = 0, others = 0;
      for (int qy = std::max(0, y - 1); qy <= std::min(g.height - 1, y + 1); ++qy)
        for (int qx = std::max(0, x - 1); qx <= std::min(g.width - 1, x + 1); ++qx) {
          const size_t q = g.Index(qx, qy);
          if (g.valid[q] && MaxComponent(g.emitted[q]) > 0) ++emitting;
          else ++others;
        }
      mixed[e] = emitting > 0 && others > 0;
    }
  });
}

}  // namespace

void AntialiasEdges(const Scene& scene, const EmbreeScene& accel, const GBuffer& g, const Image* unshadowed,
                    const EdgeAntialiasOptions& options, Image& image, RenderStats& stats) {
  const auto start = Clock::now();
  const int samples = options.samples;
  const std::vector<uint32_t> edges =
      samples > 0 ? FindEdgePixels(g, &image, EdgeContrast, options.isa) : std::vector<uint32_t>{};
  const CameraRays cameraRays(g.camera, g.width, g.height);
  const std::vector<LightGeometry> geometry =
      options.isa == SimdIsa::Scalar ? std::vector<LightGeometry>{} : SceneLightGeometry(scene);
  std::vector<Vec3f> sum(edges.size(), Vec3f{0});
  std::vector<uint8_t> mixed(edges.size(), 0);
  tbb::enumerable_thread_specific<EdgeWork> workers;
  std::vector<uint32_t> pixels(edges.size());
  for (size_t e = 0; e < edges.size(); ++e) pixels[e] = uint32_t(e);
  SubSample(scene, accel, g, image, unshadowed, options, cameraRays, geometry, edges, pixels, 0, samples, sum, mixed,
            workers);
  // A light's silhouette is the brightest edge there is: there, EmitterEdgeFactor times as many.
  std::vector<uint32_t> refine;
  for (size_t e = 0; e < edges.size(); ++e)
    if (mixed[e]) refine.push_back(uint32_t(e));
  const int more = samples * (EmitterEdgeFactor - 1);
  SubSample(scene, accel, g, image, unshadowed, options, cameraRays, geometry, edges, refine, samples, more, sum, mixed,
            workers);
  for (size_t e = 0; e < edges.size(); ++e) {
    const int count = samples + (std::binary_search(refine.begin(), refine.end(), uint32_t(e)) ? more : 0);
    image.SetRgb(int(edges[e] % uint32_t(g.width)), int(edges[e] / uint32_t(g.width)), sum[e] / float(count));
  }
  stats.cameraRays += edges.size() * size_t(samples) + refine.size() * size_t(more);
  stats.AddPass("edge_aa", MillisecondsSince(start));
}

}  // namespace penumbra
