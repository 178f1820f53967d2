#include "penumbra/render/frame.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/edge_antialias.h"
#include "penumbra/util/timer.h"

namespace penumbra {

namespace {

void Resize(Image& image, int width, int height, int channels = 3) {
  if (image.Width() != width || image.Height() != height || image.Channels() != channels)
    image = Image(width, height, channels);
}

void Accumulate(Image& sum, const Image& add) {
  float* s = sum.Data();
  const float* a = add.Data();
  for (size_t i = 0; i < sum.PixelCount() * size_t(sum.Channels()); ++i) s[i] += a[i];
}

}  // namespace

FrameRenderer::FrameRenderer(const FrameOptions& options) : options_(options), denoiser_(options.denoiser) {
  if (!UsesLightingPass(options.method))
    throw std::invalid_argument("method '" + MethodName(options.method) + "' does not use the lighting pass");
  CheckRayBudget(options.method, options.lightRatio, options.lighting.rayBudget);
  // A denoised frame reads U, U_N and S_N only; the other buffers are AOVs.
  if (Denoised() && !options_.aovs) options_.lighting.allOutputs = false;
}

const Image& FrameRenderer::Lit() const {
  return options_.method == Method::Ratio && options_.lightRatio == LightRatio::PerLight ? light_ : denoised_.composite;
}

bool FrameRenderer::Denoised() const {
  return options_.denoise && (options_.method == Method::Ratio || options_.method == Method::Stochastic);
}

const Image& FrameRenderer::Render(const Scene& scene, const EmbreeScene& accel, const GBuffer& g, RenderStats& stats) {
  const int width = g.width, height = g.height;
  Resize(image_, width, height);
  DenoiseOutputs wanted;
  wanted.noise = wanted.radius = options_.aovs;

  if (!Denoised()) {
    RenderLighting(scene, accel, g, options_.lighting, lighting_, stats);
    const auto t0 = Clock::now();
    image_ = ComposeMethod(options_.method, options_.lightRatio, lighting_, g);
    stats.AddPass(MethodName(options_.method), MillisecondsSince(t0));
    AntialiasFrameEdges(scene, accel, g, stats);
    return image_;
  }

  auto denoise = [&](const LightingBuffers& b, uint64_t seed) {
    if (options_.method == Method::Ratio)
      denoiser_.Denoise(g.Guides(), b.unshadowed, b.shadowedEstimate, b.unshadowedEstimate, seed, denoised_, wanted);
    else
      denoiser_.DenoiseShadowedOnly(g.Guides(), b.unshadowed, b.shadowedEstimate, b.unshadowedEstimate, seed, denoised_,
                                    wanted);
    for (const PassTiming& p : denoised_.timings.Passes("denoise_")) stats.AddPass(p.name, p.milliseconds);
  };

  if (options_.method == Method::Ratio && options_.lightRatio == LightRatio::PerLight) {
    Resize(light_, width, height);
    // One lighting pass and one denoiser run per light; U, U_N, S_N summed for the AOVs.
    std::vector<uint32_t> lights = options_.lighting.lights;
    if (lights.empty())
      for (uint32_t l = 0; l < scene.lights.size(); ++l) lights.push_back(l);
    std::fill(light_.Data(), light_.Data() + light_.PixelCount() * 3, 0.0f);
    // A scene without lights: one (empty) pass, so that the buffers are this frame's.
    if (lights.empty()) RenderLighting(scene, accel, g, options_.lighting, lighting_, stats);
    LightingOptions one = options_.lighting;
    for (size_t k = 0; k < lights.size(); ++k) {
      one.lights = {lights[k]};
      RenderLighting(scene, accel, g, one, k == 0 ? lighting_ : lightBuffers_, stats);
      const LightingBuffers& b = k == 0 ? lighting_ : lightBuffers_;
      denoise(b, options_.lighting.seed ^ (0x9e3779b97f4a7c15ull * (lights[k] + 1)));
      Accumulate(light_, denoised_.composite);
      if (k > 0) {
        Accumulate(lighting_.unshadowed, b.unshadowed);
        Accumulate(lighting_.unshadowedEstimate, b.unshadowedEstimate);
        Accumulate(lighting_.shadowedEstimate, b.shadowedEstimate);
      }
    }
  } else {
    RenderLighting(scene, accel, g, options_.lighting, lighting_, stats);
    denoise(lighting_, options_.lighting.seed);
  }

  const auto t0 = Clock::now();
  const float* lit = Lit().Data();
  for (size_t i = 0; i < image_.PixelCount(); ++i)
    for (int c = 0; c < 3; ++c) image_.Data()[i * 3 + c] = g.valid[i] ? lit[i * 3 + c] + g.emitted[i][c] : 0.0f;
  stats.AddPass("emission", MillisecondsSince(t0));
  AntialiasFrameEdges(scene, accel, g, stats);
  return image_;
}

void FrameRenderer::AntialiasFrameEdges(const Scene& scene, const EmbreeScene& accel, const GBuffer& g,
                                        RenderStats& stats) {
  if (options_.edgeSamples <= 0) return;
  EdgeAntialiasOptions edges;
  edges.samples = options_.edgeSamples;
  edges.seed = options_.lighting.seed;
  edges.isa = options_.lighting.isa;
  AntialiasEdges(scene, accel, g, &lighting_.unshadowed, edges, image_, stats);
}

std::vector<std::pair<std::string, Image>> FrameRenderer::Aovs() const {
  std::vector<std::pair<std::string, Image>> aovs;
  aovs.emplace_back("unshadowed", lighting_.unshadowed);
  aovs.emplace_back("unshadowed_estimate", lighting_.unshadowedEstimate);
  aovs.emplace_back("shadowed_estimate", lighting_.shadowedEstimate);
  aovs.emplace_back("shadow_ratio", ShadowRatio(lighting_));
  if (options_.lightRatio == LightRatio::Summed) aovs.emplace_back("probabilities", lighting_.probabilities);
  if (Denoised()) {
    // The "correct soft shadow" image of the talk: what the denoised estimator made of U.
    const Image& lit = Lit();
    Image ratio(lit.Width(), lit.Height(), 3);
    for (size_t k = 0; k < ratio.PixelCount() * 3; ++k) {
      const float u = lighting_.unshadowed.Data()[k];
      ratio.Data()[k] = u > 0 ? lit.Data()[k] / u : 1;
    }
    aovs.emplace_back("shadow_ratio_denoised", std::move(ratio));
    // Of the one denoiser run (of the last light's, per light: not kept).
    if (options_.lightRatio == LightRatio::Summed || options_.method != Method::Ratio) {
      if (denoised_.noise.PixelCount() > 0) aovs.emplace_back("noise", denoised_.noise);
      if (denoised_.radius.PixelCount() > 0) aovs.emplace_back("filter_radius", denoised_.radius);
    }
  }
  return aovs;
}

}  // namespace penumbra
