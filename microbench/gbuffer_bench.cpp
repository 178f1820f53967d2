// The G-buffer pass and the edge pass's search for edge pixels at 1920x1080 on the glossy
// scene, on all cores (TBB's default), against the camera rays alone: what the frame pays
// for its surface records beyond the rays.
//   build/penumbra_bench --benchmark_filter='GBuffer|EdgePixels'

#include <benchmark/benchmark.h>

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <optional>
#include <vector>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/edge_antialias.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/parallel.h"

namespace penumbra {
namespace {

constexpr int Width = 1920, Height = 1080;

struct GBufferFixture {
  Scene scene;
  EmbreeDevice device;
  std::optional<EmbreeScene> accel;
  Camera camera;
  GBuffer g;
  GBufferFixture() {
    scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/glossy/glossy.gltf");
    accel.emplace(device, scene);
    camera = SelectCamera(scene, -1);
    RenderStats stats;
    RenderGBuffer(scene, *accel, camera, Width, Height, g, stats);
  }
  static GBufferFixture& Get() {
    static GBufferFixture f;
    return f;
  }
};

const auto MinOfRepetitions = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };

// The whole pass into a reused G-buffer (what a frame loop pays).
void BM_GBuffer1080p(benchmark::State& state) {
  GBufferFixture& f = GBufferFixture::Get();
  RenderStats stats;
  for (auto _ : state) {
    RenderGBuffer(f.scene, *f.accel, f.camera, Width, Height, f.g, stats);
    benchmark::DoNotOptimize(f.g.position.data());
  }
}
BENCHMARK(BM_GBuffer1080p)->Unit(benchmark::kMillisecond)->Repetitions(5)->ComputeStatistics("min", MinOfRepetitions);

// The same at width x height (a G-buffer that fits in the caches, or not).
void BM_GBufferAt(benchmark::State& state) {
  GBufferFixture& f = GBufferFixture::Get();
  const int width = int(state.range(0)), height = int(state.range(1));
  GBuffer g;
  RenderStats stats;
  RenderGBuffer(f.scene, *f.accel, f.camera, width, height, g, stats);
  for (auto _ : state) {
    RenderGBuffer(f.scene, *f.accel, f.camera, width, height, g, stats);
    benchmark::DoNotOptimize(g.position.data());
  }
}
BENCHMARK(BM_GBufferAt)
    ->Args({256, 256})
    ->Args({640, 360})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ComputeStatistics("min", MinOfRepetitions);

// Its camera rays alone, in the same tiles and packets.
void BM_GBufferCameraRays1080p(benchmark::State& state) {
  GBufferFixture& f = GBufferFixture::Get();
  const CameraRays cameraRays(f.camera, Width, Height);
  struct TileRays {
    std::vector<RayPacket16> packets;
    std::vector<RayHit> hits;
  };
  tbb::enumerable_thread_specific<TileRays> workers;
  for (auto _ : state) {
    ParallelForTiles(Width, Height, 16, [&](const Tile& tile) {
      TileRays& w = workers.local();
      TileCameraPackets(cameraRays, tile, w.packets);
      w.hits.resize(w.packets.size() * RayPacket16::Lanes);
      f.accel->IntersectCamera(w.packets, w.hits);
      benchmark::DoNotOptimize(w.hits.data());
    });
  }
}
BENCHMARK(BM_GBufferCameraRays1080p)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ComputeStatistics("min", MinOfRepetitions);

// The edge pass's scan of every pixel (geometric tests; contrast against the analytic-free
// image skipped: no image).
void BM_FindEdgePixels1080p(benchmark::State& state) {
  GBufferFixture& f = GBufferFixture::Get();
  size_t edges = 0;
  for (auto _ : state) {
    const std::vector<uint32_t> pixels = FindEdgePixels(f.g);
    edges = pixels.size();
    benchmark::DoNotOptimize(pixels.data());
  }
  state.counters["edge_pixels"] = double(edges);
}
BENCHMARK(BM_FindEdgePixels1080p)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ComputeStatistics("min", MinOfRepetitions);

}  // namespace
}  // namespace penumbra
