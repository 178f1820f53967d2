#pragma once
// The Monte Carlo reference: shadowed direct illumination from the area lights, no
// indirect bounces. Per sample: one camera ray (jittered over the pixel: a box filter,
// or through its centre), one light chosen by SelectLight, and multiple importance
// sampling (Veach 1997) of that light by solid angle and of the BSDF, each strategy
// with its own shadow ray. Unbiased for any sample count; deterministic for a seed.

#include <cstdint>
#include <functional>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/image.h"
#include "penumbra/render/stats.h"
#include "penumbra/scene/scene.h"

namespace penumbra {

enum class MisHeuristic { Balance, Power };

struct ReferenceOptions {
  int spp = 64;
  uint64_t seed = 0;
  bool pixelCenter = false;  // all samples through the pixel centre (no edge antialiasing)
  bool shadows = true;       // false: visibility = 1, the unshadowed truth U
  MisHeuristic heuristic = MisHeuristic::Power;
  bool progressBar = true;
};

// Called after each progressive pass with the samples per pixel done so far and the
// running mean image.
using ProgressCallback = std::function<void(int samplesDone, const Image& mean)>;

Image RenderReference(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                      const ReferenceOptions& options, RenderStats& stats, const ProgressCallback& onPass = {});

}  // namespace penumbra
