// Analytic (LTC) shading cost: one (pixel, quad light) evaluation on one core, with the
// exact and the rational edge form. Surfaces are the G-buffer pixels of the glossy scene.
//   build/penumbra_bench --benchmark_filter=Analytic

#include <benchmark/benchmark.h>

#include <vector>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/analytic.h"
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

}  // namespace
}  // namespace penumbra
