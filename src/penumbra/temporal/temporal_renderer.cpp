#include "penumbra/temporal/temporal_renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/math/ratio.h"
#include "penumbra/render/methods.h"
#include "penumbra/temporal/filter_scale.h"
#include "penumbra/temporal/jitter.h"
#include "penumbra/util/timer.h"

namespace penumbra {

namespace {

void Resize(Image& image, int width, int height, int channels = 3) {
  if (image.Width() != width || image.Height() != height || image.Channels() != channels)
    image = Image(width, height, channels);
}

Vec3f PixelOf(const Image& image, size_t i) {
  const float* p = image.Data() + i * 3;
  return {p[0], p[1], p[2]};
}

// Parallel over rows; body(y).
template <typename F>
void ForEachRow(int height, F&& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, height, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) body(y);
  });
}

// The per-channel range of an RGB image over the 3x3 pixels around (x, y) (within the image).
struct Range {
  Vec3f lo{std::numeric_limits<float>::infinity()}, hi{-std::numeric_limits<float>::infinity()};
};
Range Neighbourhood(const Image& image, int x, int y) {
  Range r;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u < 0 || v < 0 || u >= image.Width() || v >= image.Height()) continue;
      const Vec3f p = PixelOf(image, size_t(v) * image.Width() + u);
      r.lo = Min(r.lo, p);
      r.hi = Max(r.hi, p);
    }
  return r;
}

Vec3f Clamp(Vec3f v, const Range& r) { return Min(Max(v, r.lo), r.hi); }

// Whether the previous frame's pixel j saw the surface the current pixel i sees (or both the
// background): the reprojection's rejection tests (temporal_renderer.h, step 3).
bool SameSurface(const GBuffer& current, size_t i, const GBuffer& previous, size_t j, const TemporalOptions& o) {
  if (current.valid[i] != previous.valid[j]) return false;
  if (!current.valid[i]) return true;
  if (current.material[i] != previous.material[j] || current.object[i] != previous.object[j]) return false;
  if (!(Dot(current.geometricNormal[i], previous.geometricNormal[j]) > o.normalTolerance)) return false;
  const float planeDistance = std::abs(Dot(current.position[i] - previous.position[j], previous.geometricNormal[j]));
  return planeDistance <= o.planeTolerance * current.depth[i];
}

}  // namespace

void TemporalOptions::Validate() const {
  const Method m = frame.method;
  if (m != Method::Ratio && m != Method::Stochastic && m != Method::AverageVisibility && m != Method::HardShadow)
    throw std::invalid_argument(
        "method '" + MethodName(m) +
        "' has no temporal accumulation (ratio, stochastic, average-visibility, hard-shadow do)");
  if (m == Method::Ratio && frame.lightRatio == LightRatio::PerLight)
    throw std::invalid_argument("the per-light ratio has no temporal accumulation: use the summed ratio");
  if (frame.lighting.spp < 1) throw std::invalid_argument("spp must be at least 1");
  CheckRayBudget(m, frame.lightRatio, frame.lighting.rayBudget);
  if (historyLimit < 0) throw std::invalid_argument("the history limit must be 0 (unlimited) or at least 1 frame");
  if (!(planeTolerance > 0 && std::isfinite(planeTolerance)))
    throw std::invalid_argument("the plane tolerance must be positive");
  if (!(normalTolerance >= -1 && normalTolerance < 1))
    throw std::invalid_argument("the normal tolerance must be in [-1, 1)");
  if (!(shadingTolerance >= 0 && std::isfinite(shadingTolerance)))
    throw std::invalid_argument("the shading tolerance must be non-negative");
}

TemporalRenderer::TemporalRenderer(const TemporalOptions& options)
    : options_((options.Validate(), options)), denoiser_(options.frame.denoiser) {
  if (options_.frame.method == Method::HardShadow) options_.frame.lighting.hardShadows = true;
}

void TemporalRenderer::Reset() {
  frame_ = 0;
  shadingChanged_ = false;
}

bool TemporalRenderer::Denoised() const {
  const Method m = options_.frame.method;
  return options_.frame.denoise && (m == Method::Ratio || m == Method::Stochastic);
}

const Image* TemporalRenderer::MethodImage() const {
  switch (options_.frame.method) {
    case Method::AverageVisibility: return &lighting_.averageVisibility;
    case Method::HardShadow: return &lighting_.hardShadow;
    default: return nullptr;
  }
}

const Image& TemporalRenderer::Render(const Scene& scene, const EmbreeScene& accel, const Camera& camera, int width,
                                      int height, RenderStats& stats) {
  if (width < 1 || height < 1) throw std::invalid_argument("the image must have at least one pixel");
  if (history_.unshadowed.Width() != width || history_.unshadowed.Height() != height) Reset();
  const int previous = current_;
  current_ ^= 1;
  GBuffer& g = gbuffer_[current_];
  const Vec2f subpixel = options_.jitter ? SubpixelJitter(uint32_t(frame_)) : Vec2f{0.5f, 0.5f};
  RenderGBuffer(scene, accel, camera, width, height, g, stats, subpixel);

  // Frame f takes samples f N .. f N + N - 1 (the index wraps after 2^32 samples).
  LightingOptions lighting = options_.frame.lighting;
  lighting.firstSample = uint32_t(frame_) * uint32_t(lighting.spp);
  RenderLighting(scene, accel, g, lighting, lighting_, stats);

  const auto start = Clock::now();
  Resize(emitted_, width, height);
  for (size_t i = 0; i < emitted_.PixelCount(); ++i) {
    const Vec3f e = g.valid[i] ? g.emitted[i] : Vec3f{0};
    float* p = emitted_.Data() + i * 3;
    p[0] = e.x, p[1] = e.y, p[2] = e.z;
  }
  if (frame_ == 0) {
    for (Image* h : {&history_.unshadowed, &history_.emitted, &history_.shadowedEstimate, &history_.unshadowedEstimate,
                     &history_.method, &history_.moments})
      Resize(*h, width, height);
    length_.assign(size_t(width) * height, 0.0f);
  } else if (shadingChanged_ || !SameView(camera, camera_)) {
    Reproject(gbuffer_[previous], CameraProjection(camera_, width, height), CameraRays(camera, width, height),
              subpixel);
  }
  Accumulate();
  stats.AddPass("temporal_accumulate", MillisecondsSince(start));

  Compose(options_.frame.lighting.seed ^ (0x9e3779b97f4a7c15ull * uint64_t(frame_ + 1)), stats);
  camera_ = camera;
  shadingChanged_ = false;
  ++frame_;
  return image_;
}

void TemporalRenderer::Reproject(const GBuffer& previous, const CameraProjection& projection, const CameraRays& rays,
                                 Vec2f subpixel) {
  const GBuffer& g = gbuffer_[current_];
  const int width = g.width, height = g.height;
  for (Image* h : {&reprojected_.unshadowed, &reprojected_.emitted, &reprojected_.shadowedEstimate,
                   &reprojected_.unshadowedEstimate, &reprojected_.method, &reprojected_.moments})
    Resize(*h, width, height);
  reprojectedLength_.resize(size_t(width) * height);
  const Image* method = MethodImage();
  // The histories and their resolved (noise-free, clamped) members.
  const Image* from[] = {&history_.unshadowed,         &history_.emitted, &history_.shadowedEstimate,
                         &history_.unshadowedEstimate, &history_.method,  &history_.moments};
  Image* to[] = {&reprojected_.unshadowed,         &reprojected_.emitted, &reprojected_.shadowedEstimate,
                 &reprojected_.unshadowedEstimate, &reprojected_.method,  &reprojected_.moments};
  constexpr int Count = 6;
  constexpr bool Resolved[Count] = {true, true, false, false, true, false};
  const Image* currentOf[Count] = {&lighting_.unshadowed, &emitted_, nullptr, nullptr, method, nullptr};

  ForEachRow(height, [&](int y) {
    for (int x = 0; x < width; ++x) {
      const size_t i = g.Index(x, y);
      // Where this pixel's centre was: its sample's motion, less its sub-pixel offset
      // (history pixel (u, v) holds the box around (u + 1/2, v + 1/2)).
      const auto raster =
          g.valid[i]
              ? projection.Raster(g.position[i])
              : projection.RasterOfDirection(rays.Generate(float(x) + subpixel.x, float(y) + subpixel.y).direction);
      Vec3f sum[Count] = {};
      float weightSum = 0, length = std::numeric_limits<float>::infinity();
      if (raster) {
        float fx = raster->x - subpixel.x, fy = raster->y - subpixel.y;
        if (std::abs(fx - std::round(fx)) < 1e-3f) fx = std::round(fx);
        if (std::abs(fy - std::round(fy)) < 1e-3f) fy = std::round(fy);
        const float x0 = std::floor(fx), y0 = std::floor(fy), tx = fx - x0, ty = fy - y0;
        for (int tap = 0; tap < 4; ++tap) {
          const int dx = tap & 1, dy = tap >> 1;
          const float w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty);
          const float u = x0 + float(dx), v = y0 + float(dy);
          if (!(w > 0) || u < 0 || v < 0 || u >= float(width) || v >= float(height)) continue;
          const size_t j = size_t(v) * width + size_t(u);
          if (length_[j] <= 0 || !SameSurface(g, i, previous, j, options_)) continue;
          for (int h = 0; h < Count; ++h) sum[h] += PixelOf(*from[h], j) * w;
          weightSum += w;
          length = std::min(length, length_[j]);
        }
      }
      bool accepted = weightSum >= 1e-3f;
      Range u;  // the current 3x3 range of U: the shading test, then U's clamp
      if (accepted) {
        for (Vec3f& s : sum) s = s / weightSum;
        // The analytic U tells where the shading changed (a moved light, a view-dependent
        // highlight): the history must lie in the current neighbourhood's range, with slack.
        u = Neighbourhood(lighting_.unshadowed, x, y);
        const float lum = Luminance(sum[0]), lo = Luminance(u.lo), hi = Luminance(u.hi);
        const float slack = options_.shadingTolerance;
        accepted = lum >= lo * (1 - slack) && lum <= hi * (1 + slack);  // relative: any scale of light
      }
      for (int h = 0; h < Count; ++h) {
        Vec3f value{0};
        if (accepted && Resolved[h] && currentOf[h])
          value = Clamp(sum[h], h == 0 ? u : Neighbourhood(*currentOf[h], x, y));
        else if (accepted) value = sum[h];
        float* p = to[h]->Data() + i * 3;
        p[0] = value.x, p[1] = value.y, p[2] = value.z;
      }
      reprojectedLength_[i] = accepted ? length : 0.0f;
    }
  });
  std::swap(history_, reprojected_);
  std::swap(length_, reprojectedLength_);
}

void TemporalRenderer::Accumulate() {
  const int width = lighting_.unshadowed.Width(), height = lighting_.unshadowed.Height();
  const float limit = options_.historyLimit > 0 ? float(options_.historyLimit) : std::numeric_limits<float>::infinity();
  const Image* method = MethodImage();
  const std::pair<Image*, const Image*> pairs[] = {{&history_.unshadowed, &lighting_.unshadowed},
                                                   {&history_.emitted, &emitted_},
                                                   {&history_.shadowedEstimate, &lighting_.shadowedEstimate},
                                                   {&history_.unshadowedEstimate, &lighting_.unshadowedEstimate},
                                                   {&history_.method, method}};
  ForEachRow(height, [&](int y) {
    for (size_t i = size_t(y) * width; i < size_t(y + 1) * width; ++i) {
      const float n = std::min(length_[i] + 1, limit);
      length_[i] = n;
      const float a = 1 / n;
      for (const auto& [history, current] : pairs) {
        if (!current) continue;
        float* h = history->Data() + i * 3;
        const float* x = current->Data() + i * 3;
        for (int c = 0; c < 3; ++c) h[c] = n == 1 ? x[c] : h[c] + (x[c] - h[c]) * a;  // h <- h + (x - h) / n
      }
      const float s = Luminance(PixelOf(lighting_.shadowedEstimate, i));
      const float u = Luminance(PixelOf(lighting_.unshadowedEstimate, i));
      const float x[3] = {s * s, u * u, s * u};
      float* m = history_.moments.Data() + i * 3;
      for (int c = 0; c < 3; ++c) m[c] = n == 1 ? x[c] : m[c] + (x[c] - m[c]) * a;
    }
  });
}

void TemporalRenderer::ComputeFilterScale() {
  const size_t n = length_.size();
  filterScale_.resize(n);
  const Histories& h = history_;
  for (size_t i = 0; i < n; ++i) {
    const float* m = h.moments.Data() + i * 3;
    const float se = RatioStandardError(length_[i], Luminance(PixelOf(h.shadowedEstimate, i)),
                                        Luminance(PixelOf(h.unshadowedEstimate, i)), m[0], m[1], m[2]);
    filterScale_[i] = FilterScale(length_[i], se);
  }
}

void TemporalRenderer::Compose(uint64_t seed, RenderStats& stats) {
  const GBuffer& g = gbuffer_[current_];
  const Method method = options_.frame.method;
  if (Denoised()) {
    DenoiseOutputs wanted;
    wanted.noise = wanted.radius = options_.frame.aovs;
    const Histories& h = history_;
    ComputeFilterScale();
    if (method == Method::Ratio)
      denoiser_.Denoise(g.Guides(), h.unshadowed, h.shadowedEstimate, h.unshadowedEstimate, seed, denoised_, wanted,
                        filterScale_.data());
    else
      denoiser_.DenoiseShadowedOnly(g.Guides(), h.unshadowed, h.shadowedEstimate, h.unshadowedEstimate, seed, denoised_,
                                    wanted, filterScale_.data());
    for (const PassTiming& p : denoised_.timings.Passes("denoise_")) stats.AddPass(p.name, p.milliseconds);
  }
  const auto start = Clock::now();
  Resize(image_, g.width, g.height);
  const float* u = history_.unshadowed.Data();
  const float* s = history_.shadowedEstimate.Data();
  const float* un = history_.unshadowedEstimate.Data();
  const float* resolved = history_.method.Data();
  const float* emitted = history_.emitted.Data();
  const float* denoised = Denoised() ? denoised_.composite.Data() : nullptr;
  float* out = image_.Data();
  const size_t n = image_.PixelCount();
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const size_t k = i * 3 + c;
      // The denoiser filters this frame's surfaces; elsewhere (the background, where the
      // history may still hold a partly covered edge) the raw accumulated estimate.
      const bool filtered = denoised && g.valid[i];
      float light = 0;
      switch (method) {
        case Method::Ratio: light = filtered ? denoised[k] : u[k] * RatioChannel(s[k], un[k], u[k]); break;
        case Method::Stochastic: light = filtered ? denoised[k] : s[k]; break;
        default: light = resolved[k]; break;
      }
      out[k] = light + emitted[k];
    }
  stats.AddPass("temporal_compose", MillisecondsSince(start));
}

std::vector<std::pair<std::string, Image>> TemporalRenderer::Aovs() const {
  const int width = history_.unshadowed.Width(), height = history_.unshadowed.Height();
  std::vector<std::pair<std::string, Image>> aovs;
  aovs.emplace_back("unshadowed", history_.unshadowed);
  aovs.emplace_back("unshadowed_estimate", history_.unshadowedEstimate);
  aovs.emplace_back("shadowed_estimate", history_.shadowedEstimate);
  Image ratio(width, height, 3);
  for (size_t k = 0; k < ratio.PixelCount() * 3; ++k)
    ratio.Data()[k] = RatioChannel(history_.shadowedEstimate.Data()[k], history_.unshadowedEstimate.Data()[k],
                                   history_.unshadowed.Data()[k]);
  aovs.emplace_back("shadow_ratio", std::move(ratio));
  if (Denoised() && options_.frame.method == Method::Ratio) {
    Image denoised(width, height, 3);
    for (size_t k = 0; k < denoised.PixelCount() * 3; ++k) {
      const float u = history_.unshadowed.Data()[k];
      denoised.Data()[k] = u > 0 ? denoised_.composite.Data()[k] / u : 1;
    }
    aovs.emplace_back("shadow_ratio_denoised", std::move(denoised));
  }
  if (denoised_.noise.PixelCount() > 0) aovs.emplace_back("noise", denoised_.noise);
  if (denoised_.radius.PixelCount() > 0) aovs.emplace_back("filter_radius", denoised_.radius);
  Image length(width, height, 1);
  std::copy(length_.begin(), length_.end(), length.Data());
  aovs.emplace_back("history_length", std::move(length));
  return aovs;
}

}  // namespace penumbra
