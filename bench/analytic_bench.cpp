// Analytic (LTC) shading cost: one (pixel, quad light) evaluation on one core, with the
// exact and the rational edge form, and U alone (shading points set up beforehand) on the
// scalar reference and on the SIMD kernels of every ISA this CPU runs. Surfaces are the
// G-buffer pixels of the glossy scene.
//   build/penumbra_bench --benchmark_filter=Analytic

#include <benchmark/benchmark.h>

#include <vector>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/analytic_simd.h"
#include "penumbra/render/camera.h"
#include "penumbra/scene/loaders.h"

namespace penumbra {
namespace {

struct AnalyticFixture {
  Scene scene;
  std::vector<SurfacePoint> surfaces;
  AnalyticFixture() {
    scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/glossy/glossy.gltf");
    EmbreeDevice device;
    const EmbreeScene accel(device, scene);
    RenderStats stats;
    const GBuffer g = RenderGBuffer(scene, accel, SelectCamera(scene, -1), 320, 180, stats);
    for (size_t i = 0; i < g.valid.size(); ++i)
      if (g.valid[i]) surfaces.push_back(g.Surface(i));
  }
  static AnalyticFixture& Get() {
    static AnalyticFixture f;
    return f;
  }
};

void BM_AnalyticPixelQuad(benchmark::State& state) {
  auto& f = AnalyticFixture::Get();
  const EdgeForm form = state.range(0) ? EdgeForm::Fast : EdgeForm::Exact;
  const PolygonLight& light = f.scene.lights[0];
  Vec3f sum{0};
  for (auto _ : state) {
    for (const SurfacePoint& s : f.surfaces) sum += AnalyticShader(s, form).Shade(light).unshadowed;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns/eval"] = benchmark::Counter(double(f.surfaces.size()),
                                                 benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(form == EdgeForm::Fast ? "fast edges" : "exact edges");
}

BENCHMARK(BM_AnalyticPixelQuad)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// U of one light at every surface, shaders (and their SoA form) built beforehand: the part of
// the lighting pass's "analytic" phase that runs once per (pixel, light).
void BM_AnalyticShadeIsa(benchmark::State& state) {
  auto& f = AnalyticFixture::Get();
  const SimdIsa isa = SimdIsa(state.range(0));
  if (!IsSimdIsaSupported(isa)) {
    state.SkipWithError("ISA not supported by this CPU or build");
    return;
  }
  const PolygonLight& light = f.scene.lights[0];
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
  state.counters["ns/eval"] = benchmark::Counter(double(f.surfaces.size()),
                                                 benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(SimdIsaName(isa));
}

BENCHMARK(BM_AnalyticShadeIsa)
    ->Arg(int(SimdIsa::Scalar))
    ->Arg(int(SimdIsa::Sse4))
    ->Arg(int(SimdIsa::Avx2))
    ->Arg(int(SimdIsa::Avx512))
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace penumbra
