#pragma once
// The Monte Carlo reference: shadowed direct illumination from the area lights, no
// indirect bounces. Per sample: one camera ray (jittered over the pixel: a box filter,
// or through its centre), then two strategies combined by multiple importance sampling
// (Veach 1997, Sec. 9.2: the multi-sample model, one sample per strategy), each with its own shadow ray:
//   light: one light l chosen from the pmf p_l (LightPmf: power; TileLightList: analytic), then a
//          direction on it by solid angle, pdf p_l q_l(wi);
//   BSDF:  a direction from the BSDF, pdf q_f(wi), which counts for the light l it sees (the
//          light strategy's pdf of that direction is p_l q_l(wi)): above 8 lights the
//          direction is traced to its closest hit, else every light's polygon is intersected
//          and each light met gets its own shadow ray (a nearer light occluding a farther one).
// The weights use the same p_l the light strategy draws with, so any pmf that is positive
// wherever a light contributes gives an unbiased image. Deterministic for a seed.

#include <cstdint>
#include <functional>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/image/image.h"
#include "penumbra/math/ray.h"
#include "penumbra/render/light_selection.h"
#include "penumbra/scene/scene.h"
#include "penumbra/util/render_stats.h"

namespace penumbra {

enum class MisHeuristic { Balance, Power };

struct ReferenceOptions {
  int spp = 64;
  uint64_t seed = 0;
  bool pixelCenter = false;  // all samples through the pixel centre (no edge antialiasing)
  bool shadows = true;       // false: visibility = 1, the unshadowed truth U
  MisHeuristic heuristic = MisHeuristic::Power;
  // The light-selection pmf (light_selection.h); 'analyticFloor' the power pmf's share e in
  // the analytic one.
  LightSelection lightSelection = LightSelection::Analytic;
  float analyticFloor = AnalyticSelectionFloor;
  // With the analytic selection: how many lights of each tile's list get their terms at every
  // point (TileLightList; the others share a tile-wide estimate).
  int exactLights = DefaultExactLights;
  // With the analytic selection: the BSDF strategy's lobe probability from the same terms
  // (AnalyticSpecularProbability), else from the lobes' albedos (Bsdf::SpecularProbability).
  bool analyticLobes = true;
  SimdIsa isa = DefaultSimdIsa();  // of the analytic terms U_l (Scalar: AnalyticShader)
  bool progressBar = true;
};

// Called after each progressive pass with the samples per pixel done so far and the
// running mean image.
using ProgressCallback = std::function<void(int samplesDone, const Image& mean)>;

Image RenderReference(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width, int height,
                      const ReferenceOptions& options, RenderStats& stats, const ProgressCallback& onPass = {});

}  // namespace penumbra
