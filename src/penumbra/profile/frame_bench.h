#pragma once
// `penumbra bench`: what each pass of a ratio-estimator frame costs, and what the same rays
// cost cast bare through Embree, measured in the same run on the same machine, so that every
// figure is also a ratio to the ray-casting limit (docs/design.md section 4).
//
// For each resolution, light count (the scene's first k lights) and ray budget, after warm-up frames,
// 'repeats' frames of the (denoised) ratio estimator are rendered into reused buffers (no
// allocation per frame) and each pass's median is kept. Then the frame's own rays are cast again with nothing else to
// do: the G-buffer's camera rays (coherent 16-packets), and every shadow ray the lighting pass traced, tile by tile in
// its order, in 16-packets (what the pass uses) and through rtcOccluded1M.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/denoise/denoise_options.h"
#include "penumbra/math/ray.h"
#include "penumbra/math/screen_sampler.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/lighting.h"
#include "penumbra/scene/scene.h"
#include "penumbra/util/render_stats.h"

namespace penumbra {

struct BenchOptions {
  std::vector<std::pair<int, int>> resolutions{{1920, 1080}};
  std::vector<int> lightCounts{1, 2, 4, 8, 16};
  int spp = 1;
  int repeats = 5;
  int warmup = 1;
  uint64_t seed = 0;
  SamplerKind sampler = SamplerKind::BlueNoise;
  ShadowSampling shadowSampling = ShadowSampling::Paper;
  bool denoise = true;                           // the ratio's shadow denoiser
  int edgeSamples = FrameOptions{}.edgeSamples;  // sub-pixel rays per edge pixel (0: off)
  // Rows per light count: LightingOptions::rayBudget (0: spp rays per light, the paper's).
  std::vector<int> rayBudgets{0};
  DenoiseOptions denoiser;
  Camera camera;
};

struct BenchRow {
  int width = 0, height = 0, lights = 0, spp = 0;
  int rayBudget = 0;               // 0: spp rays per light
  std::vector<PassTiming> passes;  // median milliseconds per pass, in frame order
  double totalMs = 0;              // sum of the pass medians
  uint64_t cameraRays = 0, shadowRays = 0;
  double rawCameraMs = 0;        // the camera rays cast bare (median)
  double rawShadowPacketMs = 0;  // the shadow rays cast bare, 16-packets (median)
  double rawShadowStreamMs = 0;  // the same through rtcOccluded1M (median)
  double EmbreeRawMs() const { return rawCameraMs + rawShadowPacketMs; }
  double PassMs(const std::string& name) const;
  double DenoiseMs() const;  // the denoiser's passes together
};

// Light counts above the scene's are skipped.
std::vector<BenchRow> RunFrameBench(const Scene& scene, const EmbreeScene& accel, const BenchOptions& options,
                                    bool progressBar);

// A table for the terminal, and JSON for scripts: {"scene", "threads", "rows": [{"resolution",
// "lights", "spp", "passes": {name: ms}, "total_ms", "embree_raw_ms", ...}]}.
std::string BenchTable(const std::vector<BenchRow>& rows);
std::string BenchJson(const std::vector<BenchRow>& rows, const std::string& scene, int threads);

}  // namespace penumbra
