#pragma once
// The study's light-count sweep (`penumbra study SCENE --lights 1,4,16,64`; docs/study.md,
// "Light-count sweep"): for each count k, the scene lit by its first k lights (the others stay
// as dark geometry), rendered by the denoised ratio with one shadow ray per light and pixel, by
// the ratio with each ray budget (--ray-budget), and by plain Monte Carlo at each --mc-spp, each
// timed and measured against a box-filtered reference of the same k lights: how both strategies
// of the ratio scale with the light count, at what error.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/math/ray.h"
#include "penumbra/render/camera.h"
#include "penumbra/scene/scene.h"

namespace penumbra {

struct LightSweepOptions {
  std::vector<int> lightCounts;              // each in [1, the scene's lights]
  std::vector<int> rayBudgets = {8};         // shadow rays per pixel over all lights
  std::vector<int> monteCarloSpp = {4, 16};  // the plain Monte Carlo points
  int referenceSpp = 1024;
  uint64_t seed = 0;
};

struct LightSweepRun {
  int lights = 0;
  std::string method;  // ratio, ratio-budget, monte-carlo
  std::string label;   // as a user would type it
  int rays = 0;        // ratio: shadow rays per pixel (k, or the budget); monte-carlo: spp
  double milliseconds = 0;
  double relMse = 0, flipMean = 0;
};

// Runs the sweep; 'advance' is called with each render's share of the work (samples per pixel
// rendered; may be empty).
std::vector<LightSweepRun> RunLightSweep(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width,
                                         int height, const LightSweepOptions& options,
                                         const std::function<void(uint64_t)>& advance = {});

// lights.csv: one line per run.
std::string LightSweepCsv(const std::vector<LightSweepRun>& runs);

}  // namespace penumbra
