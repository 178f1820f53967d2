// Shadow-ray throughput: penumbra's packet wrapper against Embree's own entry points on
// the same rays (one light sample per pixel of the Cornell box at 1920x1080).
//   build/penumbra_bench --benchmark_filter=Shadow
// Reports rays/s; compare the ratios, measured in one run on one machine.

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <vector>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/math/sampler.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/flush_to_zero.h"

namespace penumbra {
namespace {

struct ShadowRayFixture {
  Scene scene;
  EmbreeDevice device;
  std::unique_ptr<EmbreeScene> accel;
  RTCScene raw = nullptr;
  std::vector<Ray> rays;

  ShadowRayFixture() {
    scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf");
    accel = std::make_unique<EmbreeScene>(device, scene);
    RenderStats stats;
    const GBuffer g = RenderGBuffer(scene, *accel, SelectCamera(scene, -1), 1920, 1080, stats);
    for (size_t i = 0; i < g.valid.size(); ++i) {
      if (!g.valid[i]) continue;
      PixelSampler sampler(HashKey(1, i, 0), 0);
      const auto ls = scene.lights[0].Sample(g.position[i], sampler.Get2D());
      if (!ls || Dot(ls->wi, g.geometricNormal[i]) <= 0) continue;
      Ray r;
      r.origin = OffsetRayOrigin(g.position[i], g.geometricNormal[i], ls->wi);
      r.direction = ls->wi;
      r.tfar = ls->distance * (1 - 1e-4f);
      rays.push_back(r);
    }
    // A second, plain Embree scene of the same triangles for the raw entry points.
    raw = rtcNewScene(device.Handle());
    rtcSetSceneBuildQuality(raw, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry geom = rtcNewGeometry(device.Handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
    float* v = (float*)rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12,
                                               scene.mesh.VertexCount());
    for (size_t i = 0; i < scene.mesh.VertexCount(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = scene.mesh.positions[i][k];
    uint32_t* idx = (uint32_t*)rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12,
                                                       scene.mesh.TriangleCount());
    std::copy(scene.mesh.indices.begin(), scene.mesh.indices.end(), idx);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(raw, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(raw);
  }
  ~ShadowRayFixture() { rtcReleaseScene(raw); }
  static ShadowRayFixture& Get() {
    static ShadowRayFixture f;
    return f;
  }
};

RTCRay ToRtc(const Ray& r) {
  RTCRay out;
  out.org_x = r.origin.x;
  out.org_y = r.origin.y;
  out.org_z = r.origin.z;
  out.tnear = r.tnear;
  out.dir_x = r.direction.x;
  out.dir_y = r.direction.y;
  out.dir_z = r.direction.z;
  out.time = 0;
  out.tfar = r.tfar;
  out.mask = 0xFFFFFFFFu;
  out.id = 0;
  out.flags = 0;
  return out;
}

void SetRate(benchmark::State& state, size_t rays) {
  state.counters["rays/s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ShadowPenumbraPackets16(benchmark::State& state) {
  const FlushToZeroScope ftz;
  auto& f = ShadowRayFixture::Get();
  std::vector<uint8_t> occluded(f.rays.size());
  for (auto _ : state) {
    f.accel->Occluded(f.rays, occluded);
    benchmark::DoNotOptimize(occluded.data());
  }
  SetRate(state, f.rays.size());
}

void BM_ShadowEmbreeOccluded1M(benchmark::State& state) {
  const FlushToZeroScope ftz;
  auto& f = ShadowRayFixture::Get();
  std::vector<RTCRay> rays(f.rays.size());
  for (auto _ : state) {
    state.PauseTiming();
    for (size_t i = 0; i < rays.size(); ++i) rays[i] = ToRtc(f.rays[i]);
    state.ResumeTiming();
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    for (size_t base = 0; base < rays.size(); base += 256)
      rtcOccluded1M(f.raw, &context, &rays[base], unsigned(std::min<size_t>(256, rays.size() - base)), sizeof(RTCRay));
    benchmark::DoNotOptimize(rays.data());
  }
  SetRate(state, f.rays.size());
}

void BM_ShadowEmbreeOccluded1(benchmark::State& state) {
  const FlushToZeroScope ftz;
  auto& f = ShadowRayFixture::Get();
  for (auto _ : state) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    size_t hits = 0;
    for (const Ray& r : f.rays) {
      RTCRay ray = ToRtc(r);
      rtcOccluded1(f.raw, &context, &ray);
      hits += ray.tfar < 0;
    }
    benchmark::DoNotOptimize(hits);
  }
  SetRate(state, f.rays.size());
}

BENCHMARK(BM_ShadowPenumbraPackets16)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_ShadowEmbreeOccluded1M)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_ShadowEmbreeOccluded1)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace penumbra
