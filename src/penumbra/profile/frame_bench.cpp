#include "penumbra/profile/frame_bench.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/lighting.h"
#include "penumbra/render/methods.h"
#include "penumbra/util/flush_to_zero.h"
#include "penumbra/util/parallel.h"
#include "penumbra/util/progress.h"
#include "penumbra/util/simd_isa.h"
#include "penumbra/util/timer.h"

namespace penumbra {

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Wall time of casting every tile's rays, tile-parallel as the passes do.
template <class Rays, class Cast>
double TimeTiles(const std::vector<Rays>& tiles, Cast cast) {
  const auto t0 = Clock::now();
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, tiles.size(), 1),
      [&](const tbb::blocked_range<size_t>& range) {
        const FlushToZeroScope ftz;
        thread_local std::vector<uint8_t> occluded;
        thread_local std::vector<RayHit> hits;
        for (size_t t = range.begin(); t != range.end(); ++t) cast(tiles[t], occluded, hits);
      },
      tbb::simple_partitioner());
  return MillisecondsSince(t0);
}

// The rows of one resolution: every light count, each with every ray budget.
std::vector<std::pair<int, int>> RowsOf(const std::vector<int>& lightCounts, const std::vector<int>& rayBudgets) {
  std::vector<std::pair<int, int>> rows;
  for (const int lights : lightCounts)
    for (const int budget : rayBudgets) rows.emplace_back(lights, budget);
  return rows;
}

}  // namespace

double BenchRow::PassMs(const std::string& name) const {
  for (const PassTiming& p : passes)
    if (p.name == name) return p.milliseconds;
  return 0;
}

std::vector<BenchRow> RunFrameBench(const Scene& scene, const EmbreeScene& accel, const BenchOptions& options,
                                    bool progressBar) {
  std::vector<int> lightCounts;
  for (int k : options.lightCounts)
    if (k >= 1 && k <= int(scene.lights.size())) lightCounts.push_back(k);
  const int frames = options.warmup + options.repeats;
  ProgressBar progress("bench", uint64_t(options.resolutions.size() * lightCounts.size() * (frames + options.repeats)),
                       progressBar);

  std::vector<BenchRow> rows;
  GBuffer g;
  std::vector<std::vector<Ray>> shadowRays;
  std::vector<std::vector<RayPacket16>> cameraRays;
  for (const std::pair<int, int>& size : options.resolutions) {
    // Plain variables: clang 14 cannot capture structured bindings in the lambdas below.
    const int width = size.first, height = size.second;
    // The G-buffer's camera rays, tile by tile, as RenderGBuffer casts them.
    const CameraRays camera(options.camera, width, height);
    cameraRays.assign(size_t(TileCount(width, height, 16)), {});
    ParallelForTiles(width, height, 16,
                     [&](const Tile& tile) { TileCameraPackets(camera, tile, cameraRays[size_t(tile.index)]); });

    for (const std::pair<int, int>& key : RowsOf(lightCounts, options.rayBudgets)) {
      const int lights = key.first, rayBudget = key.second;  // plain variables, as above
      FrameOptions frame;
      frame.method = Method::Ratio;
      frame.denoise = options.denoise;
      frame.denoiser = options.denoiser;
      frame.edgeSamples = options.edgeSamples;
      LightingOptions& lighting = frame.lighting;
      lighting.spp = options.spp;
      lighting.rayBudget = rayBudget;
      lighting.seed = options.seed;
      lighting.sampler = options.sampler;
      lighting.shadowSampling = options.shadowSampling;
      // The scene lit by its first k lights: every pass (the edge pass's U included) sees k.
      const Scene lit = WithFirstLights(scene, lights);

      BenchRow row;
      row.width = width;
      row.height = height;
      row.lights = lights;
      row.spp = options.spp;
      row.rayBudget = rayBudget;
      std::map<std::string, std::vector<double>> samples;
      std::vector<std::string> order;
      FrameRenderer renderer(frame);  // reused: frames after the first allocate nothing
      {
        // One untimed frame logs its shadow rays, for the raw timing below (every frame casts the
        // same rays: the seed and sample indices do not change); the timed frames copy nothing.
        FrameOptions logging = frame;
        logging.lighting.rayLog = &shadowRays;
        RenderStats stats;
        RenderGBuffer(lit, accel, options.camera, width, height, g, stats);
        FrameRenderer(logging).Render(lit, accel, g, stats);
      }
      for (int f = 0; f < frames; ++f) {
        RenderStats stats;
        RenderGBuffer(lit, accel, options.camera, width, height, g, stats);
        renderer.Render(lit, accel, g, stats);
        if (f >= options.warmup) {
          for (const PassTiming& p : stats.passes) {
            if (!samples.count(p.name)) order.push_back(p.name);
            samples[p.name].push_back(p.milliseconds);
          }
        }
        row.cameraRays = stats.cameraRays;
        row.shadowRays = stats.shadowRays;
        progress.Advance(1);
      }
      for (const std::string& name : order) {
        row.passes.push_back({name, Median(samples[name])});
        row.totalMs += row.passes.back().milliseconds;
      }

      // The same rays, bare.
      std::vector<double> rawCamera, rawPackets, rawStreams;
      for (int r = 0; r < options.repeats; ++r) {
        rawCamera.push_back(
            TimeTiles(cameraRays, [&](const std::vector<RayPacket16>& packets, auto&, std::vector<RayHit>& hits) {
              hits.resize(packets.size() * RayPacket16::Lanes);
              accel.IntersectCamera(packets, hits);
            }));
        rawPackets.push_back(
            TimeTiles(shadowRays, [&](const std::vector<Ray>& rays, std::vector<uint8_t>& occluded, auto&) {
              occluded.resize(rays.size());
              accel.Occluded(rays, occluded);
            }));
        rawStreams.push_back(
            TimeTiles(shadowRays, [&](const std::vector<Ray>& rays, std::vector<uint8_t>& occluded, auto&) {
              occluded.resize(rays.size());
              accel.OccludedStream(rays, occluded);
            }));
        progress.Advance(1);
      }
      row.rawCameraMs = Median(rawCamera);
      row.rawShadowPacketMs = Median(rawPackets);
      row.rawShadowStreamMs = Median(rawStreams);
      rows.push_back(row);
    }
  }
  progress.Done();
  return rows;
}

double BenchRow::DenoiseMs() const {
  double sum = 0;
  for (const PassTiming& p : passes)
    if (p.name.rfind("denoise_", 0) == 0) sum += p.milliseconds;
  return sum;
}

std::string BenchTable(const std::vector<BenchRow>& rows) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-10s %6s %6s %9s %9s %9s %9s %9s %9s %9s %9s | %9s %9s %9s %7s\n", "resolution",
                "lights", "budget", "gbuffer", "analytic", "sampling", "shadow", "composite", "denoise", "edges",
                "total", "raw cam", "raw shad", "(stream)", "x raw");
  out += line;
  for (const BenchRow& r : rows) {
    char resolution[32];
    std::snprintf(resolution, sizeof resolution, "%dx%d", r.width, r.height);
    const std::string budget = r.rayBudget > 0 ? std::to_string(r.rayBudget) : "-";
    std::snprintf(line, sizeof line,
                  "%-10s %6d %6s %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f | %9.1f %9.1f %9.1f %7.2f\n",
                  resolution, r.lights, budget.c_str(), r.PassMs("gbuffer"), r.PassMs("analytic"), r.PassMs("sampling"),
                  r.PassMs("shadow_rays"), r.PassMs("composite"), r.DenoiseMs(), r.PassMs("edge_aa"), r.totalMs,
                  r.rawCameraMs, r.rawShadowPacketMs, r.rawShadowStreamMs,
                  r.EmbreeRawMs() > 0 ? r.totalMs / r.EmbreeRawMs() : 0.0);
    out += line;
  }
  out +=
      "milliseconds, medians over frames; denoise = the sum of the denoise_* passes (JSON has each);\n"
      "edges = the edge anti-aliasing pass (its sub-pixel rays are not in raw cam);\n"
      "budget = --ray-budget's rays per pixel over all lights (-: --spp rays per light);\n"
      "x raw = total / (raw camera + raw shadow packets): the same rays cast bare\n";
  return out;
}

std::string BenchJson(const std::vector<BenchRow>& rows, const std::string& scene, int threads) {
  nlohmann::json j;
  j["scene"] = scene;
  j["threads"] = threads;
  j["isa"] = SimdIsaName(DefaultSimdIsa());  // of the SIMD kernels (PENUMBRA_ISA forces one)
  nlohmann::json list = nlohmann::json::array();
  for (const BenchRow& r : rows) {
    nlohmann::json row;
    row["resolution"] = {r.width, r.height};
    row["lights"] = r.lights;
    row["spp"] = r.spp;
    row["ray_budget"] = r.rayBudget;
    nlohmann::json passes = nlohmann::json::object();
    for (const PassTiming& p : r.passes) passes[p.name] = p.milliseconds;
    row["passes"] = passes;
    row["total_ms"] = r.totalMs;
    row["embree_raw_ms"] = r.EmbreeRawMs();
    row["embree_raw"] = {{"camera_ms", r.rawCameraMs},
                         {"shadow_packets_ms", r.rawShadowPacketMs},
                         {"shadow_stream_ms", r.rawShadowStreamMs}};
    row["rays"] = {{"camera", r.cameraRays}, {"shadow", r.shadowRays}};
    row["total_over_raw"] = r.EmbreeRawMs() > 0 ? r.totalMs / r.EmbreeRawMs() : 0.0;
    list.push_back(row);
  }
  j["rows"] = list;
  return j.dump(2) + "\n";
}

}  // namespace penumbra
