#include "penumbra/study/temporal_study.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/temporal/camera_path.h"

namespace penumbra {

AccumulatedStill RenderAccumulatedStill(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width,
                                        int height, const TemporalOptions& options, int frames) {
  AccumulatedStill still;
  std::vector<double> ms;
  for (int run = 0; run < 3; ++run) {
    // A fresh renderer per run: its first frame allocates, as a `render --frames K` does.
    TemporalRenderer renderer(options);
    RenderStats stats;
    for (int f = 0; f < frames; ++f) {
      const Image& image = renderer.Render(scene, accel, camera, width, height, stats);
      if (f + 1 == frames) still.image = image;  // every run renders the same frames
    }
    ms.push_back(stats.TotalMs());
    if (ms[0] >= 1000) break;
  }
  std::sort(ms.begin(), ms.end());
  still.milliseconds = ms[ms.size() / 2];
  return still;
}

std::vector<Camera> SidewaysDolly(const Camera& camera, float step, int frames) {
  std::vector<Camera> path;
  for (int f = 0; f < frames; ++f) {
    const Vec3f eye = camera.position + camera.right * (step * float(f));
    Camera c = LookAt(eye, eye + camera.forward, camera.up, camera.yfov);
    c.name = camera.name + " (dolly)";
    c.aspect = camera.aspect;
    path.push_back(c);
  }
  return path;
}

float DollyStep(const Camera& camera, int height, float depth, float pixels) {
  const float focal = 0.5f * float(height) / std::tan(0.5f * camera.yfov);
  return pixels * depth / focal;
}

std::vector<uint8_t> EmitterMask(const GBuffer& g) {
  std::vector<uint8_t> emitter(g.valid.size(), 0);
  for (size_t i = 0; i < emitter.size(); ++i) emitter[i] = g.valid[i] && MaxComponent(g.emitted[i]) > 0;
  return emitter;
}

void TemporalDeviation::Add(const Image& frame, const std::vector<uint8_t>& emitter) {
  const size_t n = frame.PixelCount();
  if (frames_ == 0) mean_.assign(n, 0.0), m2_.assign(n, 0.0), emitter_.assign(n, 0);
  if (mean_.size() != n || !(emitter.empty() || emitter.size() == n))
    throw std::invalid_argument("TemporalDeviation: the frames differ in size");
  ++frames_;
  for (size_t i = 0; i < emitter.size(); ++i) emitter_[i] |= emitter[i];
  // Welford (1962): running mean and sum of squared deviations, per pixel.
  for (int y = 0; y < frame.Height(); ++y)
    for (int x = 0; x < frame.Width(); ++x) {
      const size_t i = size_t(y) * frame.Width() + x;
      const double v = Luminance(frame.Rgb(x, y));
      const double delta = v - mean_[i];
      mean_[i] += delta / frames_;
      m2_[i] += delta * (v - mean_[i]);
    }
}

double TemporalDeviation::MeanStd() const {
  if (frames_ < 2) return 0;
  double sum = 0;
  size_t kept = 0;
  for (size_t i = 0; i < m2_.size(); ++i)
    if (!emitter_[i]) sum += std::sqrt(std::max(0.0, m2_[i] / frames_)), ++kept;
  return kept ? sum / double(kept) : 0;
}

double TemporalDeviation::MeanLuminance() const {
  double sum = 0;
  size_t kept = 0;
  for (size_t i = 0; i < mean_.size(); ++i)
    if (!emitter_[i]) sum += mean_[i], ++kept;
  return kept ? sum / double(kept) : 0;
}

TemporalStability MeasureTemporalStability(const Scene& scene, const EmbreeScene& accel,
                                           const std::vector<Camera>& path, int width, int height,
                                           const TemporalOptions& options, int skip) {
  TemporalRenderer renderer(options);
  TemporalDeviation deviation;
  RenderStats stats;
  for (size_t f = 0; f < path.size(); ++f) {
    const Image& image = renderer.Render(scene, accel, path[f], width, height, stats);
    if (int(f) >= skip) deviation.Add(image, EmitterMask(renderer.CurrentGBuffer()));
  }
  return {deviation.MeanStd(), deviation.MeanLuminance()};
}

TemporalStability MeasureAnalyticStability(const Scene& scene, const EmbreeScene& accel,
                                           const std::vector<Camera>& path, int width, int height, int skip) {
  TemporalDeviation deviation;
  RenderStats stats;
  GBuffer gbuffer;
  for (size_t f = size_t(std::max(skip, 0)); f < path.size(); ++f) {
    RenderGBuffer(scene, accel, path[f], width, height, gbuffer, stats);
    deviation.Add(RenderAnalytic(scene, gbuffer, stats), EmitterMask(gbuffer));
  }
  return {deviation.MeanStd(), deviation.MeanLuminance()};
}

}  // namespace penumbra
