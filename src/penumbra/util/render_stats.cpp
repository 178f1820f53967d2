#include "penumbra/util/render_stats.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace penumbra {

void RenderStats::AddPass(const std::string& name, double milliseconds) {
  for (PassTiming& p : passes)
    if (p.name == name) {
      p.milliseconds += milliseconds;
      return;
    }
  passes.push_back({name, milliseconds});
}

double RenderStats::TotalMs() const {
  double sum = 0;
  for (const auto& p : passes) sum += p.milliseconds;
  return sum;
}

double RenderStats::PassMs(const std::string& name) const {
  for (const auto& p : passes)
    if (p.name == name) return p.milliseconds;
  return 0;
}

std::string RenderStats::ToJson() const {
  nlohmann::json j;
  j["method"] = method;
  j["width"] = width;
  j["height"] = height;
  j["spp"] = spp;
  j["threads"] = threads;
  j["frames"] = frames;
  nlohmann::json passesJson = nlohmann::json::object();
  for (const auto& p : passes) passesJson[p.name + "_ms"] = p.milliseconds;
  j["passes"] = passesJson;
  j["total_ms"] = TotalMs();
  j["bvh_build_ms"] = bvhBuildMs;
  const double seconds = TotalMs() / 1000;
  j["rays"] = {{"camera", cameraRays},
               {"shadow", shadowRays},
               {"total", cameraRays + shadowRays},
               {"per_second", seconds > 0 ? double(cameraRays + shadowRays) / seconds : 0.0},
               {"shadow_per_second_in_embree",
                shadowTraceThreadMs > 0 ? double(shadowRays) / (shadowTraceThreadMs / 1000) * std::max(threads, 1)
                                        : 0.0}};
  j["shadow_trace_thread_ms"] = shadowTraceThreadMs;
  if (tileLights > 0) j["tile_light_culling"] = {{"tile_lights", tileLights}, {"culled", culledTileLights}};
  return j.dump(2) + "\n";
}

std::string RenderStats::Summary() const {
  const double seconds = TotalMs() / 1000;
  const double rays = double(cameraRays + shadowRays);
  char buf[256];
  std::string samples = spp > 0 ? ", " + std::to_string(spp) + " spp" : "";
  if (frames > 1) samples += " x " + std::to_string(frames) + " frames";
  std::snprintf(buf, sizeof buf, "%s %dx%d%s: %.3f s, %.1f M rays (%.1f M shadow), %.1f M rays/s", method.c_str(),
                width, height, samples.c_str(), seconds, rays / 1e6, double(shadowRays) / 1e6,
                seconds > 0 ? rays / seconds / 1e6 : 0);
  return buf;
}

}  // namespace penumbra
