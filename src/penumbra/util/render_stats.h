#pragma once
// Timings and ray counts of a render, for the summary line and --stats JSON.

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra {

struct PassTiming {
  std::string name;
  double milliseconds = 0;
};

struct RenderStats {
  std::string method;
  int width = 0, height = 0, spp = 0, threads = 0;
  int frames = 1;  // frames rendered (--frames); the passes and rays are their sums
  uint64_t cameraRays = 0, shadowRays = 0;
  // Sum over threads of the time spent inside Embree's occlusion calls.
  double shadowTraceThreadMs = 0;
  double bvhBuildMs = 0;
  // Tile light culling: (tile, light) pairs considered, and those skipped.
  uint64_t tileLights = 0, culledTileLights = 0;
  std::vector<PassTiming> passes;

  // Adds a pass's milliseconds, to the pass of that name if there is one (a pass run
  // several times, e.g. once per light, is reported once, summed).
  void AddPass(const std::string& name, double milliseconds);
  double TotalMs() const;
  // Milliseconds of the pass named 'name', 0 if absent.
  double PassMs(const std::string& name) const;
  std::string ToJson() const;
  std::string Summary() const;
};

}  // namespace penumbra
