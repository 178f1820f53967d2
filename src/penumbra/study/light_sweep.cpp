#include "penumbra/study/light_sweep.h"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/comparison.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/reference.h"
#include "penumbra/study/median_time.h"
#include "penumbra/util/render_stats.h"

namespace penumbra {

std::vector<LightSweepRun> RunLightSweep(const Scene& fullScene, const EmbreeScene& accel, const Camera& camera,
                                         int width, int height, const LightSweepOptions& options,
                                         const std::function<void(uint64_t)>& advance) {
  std::vector<LightSweepRun> runs;
  RenderStats stats;
  GBuffer gbuffer;
  for (const int k : options.lightCounts) {
    const Scene scene = WithFirstLights(fullScene, k);
    ReferenceOptions truth;
    truth.spp = options.referenceSpp;
    truth.seed = options.seed ^ 0x9e3779b97f4a7c15ull;  // apart from Monte Carlo's samples
    truth.progressBar = false;
    const Image reference = RenderReference(scene, accel, camera, width, height, truth, stats);
    if (advance) advance(uint64_t(options.referenceSpp));

    auto record = [&](const std::string& method, const std::string& label, int rays, double ms, const Image& image) {
      const ComparisonReport c = CompareImages(image, reference, {}, {});
      runs.push_back({k, method, label, rays, ms, c.errors.relMse.overall, c.flip.mean});
    };
    // The ratio with one ray per light, then with each budget; G-buffer included in the time,
    // after one untimed frame (as the study's other lighting-pass methods).
    std::vector<int> budgets = {0};
    budgets.insert(budgets.end(), options.rayBudgets.begin(), options.rayBudgets.end());
    for (const int budget : budgets) {
      FrameOptions frame;
      frame.lighting.seed = options.seed;
      frame.lighting.rayBudget = budget;
      FrameRenderer renderer(frame);
      RenderGBuffer(scene, accel, camera, width, height, gbuffer, stats);
      renderer.Render(scene, accel, gbuffer, stats);
      const Image* image = nullptr;
      const double ms = MedianMs([&] {
        RenderGBuffer(scene, accel, camera, width, height, gbuffer, stats);
        image = &renderer.Render(scene, accel, gbuffer, stats);
      });
      if (budget == 0) record("ratio", "ratio", k, ms, *image);
      else record("ratio-budget", "ratio --ray-budget " + std::to_string(budget), budget, ms, *image);
      if (advance) advance(4);
    }
    for (const int spp : options.monteCarloSpp) {
      ReferenceOptions mc;
      mc.spp = spp;
      mc.seed = options.seed;
      mc.progressBar = false;
      Image image;
      const double ms = MedianMs([&] { image = RenderReference(scene, accel, camera, width, height, mc, stats); });
      record("monte-carlo", "plain Monte Carlo", spp, ms, image);
      if (advance) advance(uint64_t(spp));
    }
  }
  return runs;
}

std::string LightSweepCsv(const std::vector<LightSweepRun>& runs) {
  std::ostringstream csv;
  csv << "lights,method,label,rays,time_ms,relmse,flip_mean\n" << std::setprecision(8);
  for (const LightSweepRun& r : runs)
    csv << r.lights << ',' << r.method << ',' << r.label << ',' << r.rays << ',' << r.milliseconds << ',' << r.relMse
        << ',' << r.flipMean << '\n';
  return csv.str();
}

}  // namespace penumbra
