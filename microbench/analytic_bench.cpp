// Analytic (LTC) shading cost: one (pixel, quad light) evaluation on one core, with the
// exact and the rational edge form, and U alone (shading points set up beforehand) on the
// scalar reference and on the SIMD kernels of every ISA this CPU runs; and the shadow-ray
// sampling per (pixel, light), scalar and per ISA, and its random numbers; and the per-pixel
// set-up of both; and U and the sampling for each light type. Surfaces are the G-buffer pixels of
// the glossy scene.
//   build/penumbra_bench --benchmark_filter='Analytic|PointSetup|ShadowRaySampling|ScreenSampler'

#include <benchmark/benchmark.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/math/rng.h"
#include "penumbra/math/screen_sampler.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/analytic_simd.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/sampling_simd.h"
#include "penumbra/render/shadow_ray_mis.h"
#include "penumbra/scene/loaders.h"

namespace penumbra {
namespace {

struct AnalyticFixture {
  Scene scene;
  GBuffer gbuffer;
  std::vector<uint32_t> pixels;  // the valid ones
  std::vector<SurfacePoint> surfaces;
  AnalyticFixture() {
    scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/glossy/glossy.gltf");
    EmbreeDevice device;
    const EmbreeScene accel(device, scene);
    RenderStats stats;
    gbuffer = RenderGBuffer(scene, accel, SelectCamera(scene, -1), 320, 180, stats);
    for (size_t i = 0; i < gbuffer.valid.size(); ++i)
      if (gbuffer.valid[i]) {
        pixels.push_back(uint32_t(i));
        surfaces.push_back(gbuffer.Surface(i));
      }
  }
  static AnalyticFixture& Get() {
    static AnalyticFixture f;
    return f;
  }
};

void BM_AnalyticPixelQuad(benchmark::State& state) {
  auto& f = AnalyticFixture::Get();
  const EdgeForm form = state.range(0) ? EdgeForm::Fast : EdgeForm::Exact;
  const AreaLight& light = f.scene.lights[0];
  Vec3f sum{0};
  for (auto _ : state) {
    for (const SurfacePoint& s : f.surfaces) sum += AnalyticShader(s, form).Shade(light).unshadowed;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns/eval"] =
      benchmark::Counter(double(f.surfaces.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(form == EdgeForm::Fast ? "fast edges" : "exact edges");
}

BENCHMARK(BM_AnalyticPixelQuad)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The ISA benchmarks' arguments: every instruction set (unsupported ones skip), medians of 5.
// The ISA of an EveryIsa run, or nothing (the run skipped) where this CPU or build lacks it.
std::optional<SimdIsa> BenchmarkedIsa(benchmark::State& state) {
  const SimdIsa isa = SimdIsa(state.range(0));
  if (IsSimdIsaSupported(isa)) return isa;
  state.SkipWithError("ISA not supported by this CPU or build");
  return std::nullopt;
}

void EveryIsa(benchmark::internal::Benchmark* b) {
  for (const SimdIsa isa : {SimdIsa::Scalar, SimdIsa::Sse4, SimdIsa::Avx2, SimdIsa::Avx512}) b->Arg(int(isa));
  b->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
}

// U of one light at every surface, shaders (and their SoA form) built beforehand: the part of
// the lighting pass's "analytic" phase that runs once per (pixel, light).
void ShadeLight(benchmark::State& state, const AreaLight& light, SimdIsa isa) {
  auto& f = AnalyticFixture::Get();
  std::vector<AnalyticShader> shaders;
  for (const SurfacePoint& s : f.surfaces) shaders.emplace_back(s);
  AnalyticPoints points;
  points.Resize(shaders.size());
  for (size_t i = 0; i < shaders.size(); ++i) points.Set(i, shaders[i]);
  points.Pad();
  const LightGeometry geometry(light);
  AnalyticTermsSoA terms;
  float sum = 0;
  for (auto _ : state) {
    if (isa == SimdIsa::Scalar) {
      for (const AnalyticShader& shader : shaders) sum += shader.Shade(light).unshadowed.x;
    } else {
      ShadeAnalyticSimd(isa, points, geometry, terms);
      sum += terms.unshadowed[0][0];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns/eval"] =
      benchmark::Counter(double(f.surfaces.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_AnalyticShadeIsa(benchmark::State& state) {
  const std::optional<SimdIsa> isa = BenchmarkedIsa(state);
  if (!isa) return;
  ShadeLight(state, AnalyticFixture::Get().scene.lights[0], *isa);
  state.SetLabel(SimdIsaName(*isa));
}

BENCHMARK(BM_AnalyticShadeIsa)->Apply(EveryIsa);

// The lighting pass's per-pixel set-up, once per pixel whatever the light count: from the
// G-buffer to the SoA inputs of the U and sampling kernels. Scalar: the surface point, the
// AnalyticShader (frames, LTC lookup) and both SoA Sets; SIMD: Gather, SetupAnalyticSimd and
// SetSamplingPointsSimd (bit-identical results).
void BM_PointSetupIsa(benchmark::State& state) {
  auto& f = AnalyticFixture::Get();
  const std::optional<SimdIsa> found = BenchmarkedIsa(state);
  if (!found) return;
  const SimdIsa isa = *found;
  const size_t n = f.pixels.size();
  SurfacePoints in;
  AnalyticPoints analytic;
  SamplingPoints sampling;
  analytic.Resize(n);
  sampling.Resize(n);
  for (auto _ : state) {
    if (isa == SimdIsa::Scalar) {
      for (size_t k = 0; k < n; ++k) {
        const SurfacePoint s = f.gbuffer.Surface(f.pixels[k]);
        const AnalyticShader shader(s);
        analytic.Set(k, shader);
        sampling.Set(k, s, s.shading.ToLocal(s.wo), shader.DiffuseAlbedo(), shader.SpecularAlbedo());
      }
    } else {
      in.Gather(f.gbuffer, f.pixels);
      SetupAnalyticSimd(isa, in, analytic);
      SetSamplingPointsSimd(isa, in, analytic, sampling);
    }
    benchmark::DoNotOptimize(analytic.field[0].data());
    benchmark::DoNotOptimize(sampling.field[0].data());
  }
  state.counters["ns/pixel"] =
      benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(SimdIsaName(isa));
}

BENCHMARK(BM_PointSetupIsa)->Apply(EveryIsa);

// The lighting pass's sampling work per (pixel, light) at 1 spp on the scalar reference: the
// light seen from the point (spherical rectangle), the MIS set-up and one sample with its pdfs
// and BSDF value (the paper's lobes), U given.
void SampleLightScalar(benchmark::State& state, const AreaLight& light) {
  auto& f = AnalyticFixture::Get();
  std::vector<AnalyticLightTerms> terms;
  std::vector<Bsdf> bsdfs;
  std::vector<Vec3f> woLocal;
  for (const SurfacePoint& s : f.surfaces) {
    terms.push_back(AnalyticShader(s).Shade(light));
    bsdfs.emplace_back(s.bsdf);
    woLocal.push_back(s.shading.ToLocal(s.wo));
  }
  Rng rng(1);
  float sum = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < f.surfaces.size(); ++i) {
      const SurfacePoint& s = f.surfaces[i];
      const LightFromPoint view(light, s.position);
      const ShadowRayMis mis(s, bsdfs[i], woLocal[i], light, view, terms[i]);
      const float uStrategy = rng.Uniform();
      const Vec2f u{rng.Uniform(), rng.Uniform()};
      if (const auto sample = mis.Sample(uStrategy, u)) sum += sample->pdf;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns/eval"] =
      benchmark::Counter(double(f.surfaces.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ShadowRaySampling(benchmark::State& state) {
  SampleLightScalar(state, AnalyticFixture::Get().scene.lights[0]);
  state.SetLabel("scalar");
}

BENCHMARK(BM_ShadowRaySampling)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The same work per ISA: the scalar reference (as BM_ShadowRaySampling), or the SIMD kernels'
// set-up (SetupSamplingSimd) and one sample (SampleShadowRaysSimd), the per-point SoA inputs
// and I_D, I_S given (the lighting pass builds them once per tile), the numbers drawn per sample.
void BM_ShadowRaySamplingIsa(benchmark::State& state) {
  auto& f = AnalyticFixture::Get();
  const std::optional<SimdIsa> found = BenchmarkedIsa(state);
  if (!found) return;
  const SimdIsa isa = *found;
  const AreaLight& light = f.scene.lights[0];
  const size_t n = f.surfaces.size(), padded = PaddedSimdCount(n);
  std::vector<AnalyticLightTerms> terms;
  std::vector<Bsdf> bsdfs;
  std::vector<Vec3f> woLocal;
  SamplingPoints points;
  points.Resize(n);
  std::vector<float> iD(padded), iS(padded);
  for (size_t i = 0; i < n; ++i) {
    const SurfacePoint& s = f.surfaces[i];
    const AnalyticShader shader(s);
    terms.push_back(shader.Shade(light));
    bsdfs.emplace_back(s.bsdf);
    woLocal.push_back(s.shading.ToLocal(s.wo));
    points.Set(i, s, woLocal.back(), shader.DiffuseAlbedo(), shader.SpecularAlbedo());
    iD[i] = terms[i].diffuseIntegral;
    iS[i] = terms[i].specularIntegral;
  }
  points.Pad();
  const SamplingLight geometry(light);
  SamplingSetup setup;
  SamplingNumbers numbers;
  numbers.Resize(padded);
  SamplingResults results;
  Rng rng(1);
  float sum = 0;
  for (auto _ : state) {
    if (isa == SimdIsa::Scalar) {
      for (size_t i = 0; i < n; ++i) {
        const SurfacePoint& s = f.surfaces[i];
        const LightFromPoint view(light, s.position);
        const ShadowRayMis mis(s, bsdfs[i], woLocal[i], light, view, terms[i]);
        const float uStrategy = rng.Uniform();
        const Vec2f u{rng.Uniform(), rng.Uniform()};
        if (const auto sample = mis.Sample(uStrategy, u)) sum += sample->pdf;
      }
    } else {
      for (size_t i = 0; i < n; ++i) {
        numbers.strategy[i] = rng.Uniform();
        numbers.u0[i] = rng.Uniform();
        numbers.u1[i] = rng.Uniform();
      }
      SetupSamplingSimd(isa, points, geometry, iD.data(), iS.data(), setup);
      SampleShadowRaysSimd(isa, points, geometry, setup, numbers, results);
      sum += results.pdf[0];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns/eval"] =
      benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(SimdIsaName(isa));
}

BENCHMARK(BM_ShadowRaySamplingIsa)->Apply(EveryIsa);

// One light of each type over the glossy scene's geometry (scenes/round-lights): its quad
// untextured, the same quad with its stained-glass texture, the disk, the sphere and the tube.
const std::vector<AreaLight>& ShapeLights() {
  static const std::vector<AreaLight> lights = [] {
    const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/round-lights/round_lights.json");
    AreaLight plain = scene.lights[0];
    plain.SetTexture(nullptr);
    return std::vector<AreaLight>{plain, scene.lights[0], scene.lights[1], scene.lights[2], scene.lights[3]};
  }();
  return lights;
}
const char* const ShapeNames[] = {"quad", "textured quad", "disk", "sphere", "tube"};

void EveryShape(benchmark::internal::Benchmark* b) {
  for (int shape = 0; shape < 5; ++shape)
    for (const SimdIsa isa : {SimdIsa::Scalar, SimdIsa::Avx512}) b->Args({shape, int(isa)});
  b->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
}

// U per (pixel, light) for each light type, on the scalar reference and on AVX-512 (as
// BM_AnalyticShadeIsa).
void BM_AnalyticShapeIsa(benchmark::State& state) {
  const SimdIsa isa = SimdIsa(state.range(1));
  if (!IsSimdIsaSupported(isa)) {
    state.SkipWithError("ISA not supported by this CPU or build");
    return;
  }
  ShadeLight(state, ShapeLights()[size_t(state.range(0))], isa);
  state.SetLabel(std::string(ShapeNames[state.range(0)]) + ", " + SimdIsaName(isa));
}

BENCHMARK(BM_AnalyticShapeIsa)->Apply(EveryShape);

// The sampling per (pixel, light) at 1 spp for each light type on the scalar path (as
// BM_ShadowRaySampling); the lighting pass samples all but textured rectangles by the SIMD
// kernel (BM_ShadowRaySamplingIsa has the quad's).
void BM_ShadowRaySamplingShape(benchmark::State& state) {
  SampleLightScalar(state, ShapeLights()[size_t(state.range(0))]);
  state.SetLabel(ShapeNames[state.range(0)]);
}

BENCHMARK(BM_ShadowRaySamplingShape)
    ->DenseRange(0, 4)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The lighting pass's random numbers per (pixel, light, sample): ScreenSampler's Get1D and
// Get2D (blue noise, the default) per pixel (Arg 0: the scalar path), or per 16x16 tile through
// the batch calls (Arg 1: the SIMD path).
void BM_ScreenSamplerNumbers(benchmark::State& state) {
  const ScreenSampler sampler(SamplerKind::BlueNoise, 0);
  const bool batch = state.range(0) != 0;
  std::vector<int> xs, ys;
  std::vector<float> a(256), b(256), c(256);
  float sum = 0;
  uint32_t index = 0;
  for (auto _ : state) {
    for (int ty = 0; ty < 180; ty += 16)
      for (int tx = 0; tx < 320; tx += 16) {
        if (batch) {
          xs.clear();
          ys.clear();
          for (int y = ty; y < std::min(ty + 16, 180); ++y)
            for (int x = tx; x < tx + 16; ++x) {
              xs.push_back(x);
              ys.push_back(y);
            }
          sampler.Get1D(xs.data(), ys.data(), xs.size(), 0, index, 0, c.data());
          sampler.Get2D(xs.data(), ys.data(), xs.size(), 0, index, 1, a.data(), b.data());
          sum += a[0] + b[1] + c[2];
          continue;
        }
        for (int y = ty; y < std::min(ty + 16, 180); ++y)
          for (int x = tx; x < tx + 16; ++x) {
            sum += sampler.Get1D(x, y, 0, index, 0);
            const Vec2f u = sampler.Get2D(x, y, 0, index, 1);
            sum += u.x + u.y;
          }
      }
    ++index;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns/eval"] =
      benchmark::Counter(320.0 * 180.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(batch ? "per tile" : "per pixel");
}

BENCHMARK(BM_ScreenSamplerNumbers)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace penumbra
