// Shadow denoiser cost at 1920×1080, per pass, on all cores (TBB's default).
//   build/penumbra_bench --benchmark_filter=Denoise
// The inputs are synthetic but shaped like a render: a floor, a back wall and a box in
// front of it (depth and normal edges), a 1 spp soft shadow around the box (binary
// visibility, S_N = U_N · V) and shading noise shared by S_N and U_N.
//   Args({0, 0}): the scene above (its penumbra is the share of pixels "filtered" reports)
//   Args({1, 0}): worst case, every pixel a 50 % penumbra
//   second argument 1: also write every AOV (denoised S_N and U_N, ratio, noise, radius)
// Counters: milliseconds per pass (prepare, noise, box, filter_h, filter_v, composite).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "penumbra/denoise/denoiser.h"
#include "penumbra/math/rng.h"
#include "penumbra/render/gbuffer.h"

namespace penumbra {
namespace {

constexpr int Width = 1920, Height = 1080;

struct DenoiseFixture {
  GBuffer g;
  Image unshadowed, shadowed, estimate;
  explicit DenoiseFixture(bool worstCase) {
    g.width = Width;
    g.height = Height;
    const size_t n = size_t(Width) * Height;
    g.valid.assign(n, 0);
    g.position.resize(n);
    g.geometricNormal.resize(n);
    g.shadingNormal.resize(n);
    g.depth.assign(n, INFINITY);
    unshadowed = shadowed = estimate = Image(Width, Height, 3);
    // Camera at (0, 1.5, 0) looking down -z and a little down, 60° vertical field of view.
    const Vec3f eye{0, 1.5f, 0};
    const float tanHalf = std::tan(30.0f * 3.14159265f / 180);
    for (int y = 0; y < Height; ++y)
      for (int x = 0; x < Width; ++x) {
        const size_t i = size_t(y) * Width + x;
        const float u = (2 * (x + 0.5f) / Width - 1) * tanHalf * Width / Height;
        const float v = (1 - 2 * (y + 0.5f) / Height) * tanHalf - 0.25f;
        const Vec3f dir = Normalize(Vec3f(u, v, -1));
        // Intersect the box front (z = -3, |x| < 0.6, y < 1), the back wall (z = -6), the floor (y = 0).
        float t = INFINITY;
        Vec3f normal;
        const auto tryPlane = [&](float tp, Vec3f np, bool inside) {
          if (tp > 0 && tp < t && inside) t = tp, normal = np;
        };
        const float tBox = -3 / dir.z, tWall = -6 / dir.z, tFloor = dir.y < 0 ? -eye.y / dir.y : INFINITY;
        const Vec3f pBox = eye + dir * tBox;
        tryPlane(tBox, {0, 0, 1}, std::fabs(pBox.x) < 0.6f && pBox.y < 1 && pBox.y > 0);
        tryPlane(tWall, {0, 0, 1}, (eye + dir * tWall).y > 0);
        tryPlane(tFloor, {0, 1, 0}, (eye + dir * tFloor).z > -6);
        if (!std::isfinite(t)) continue;
        const Vec3f p = eye + dir * t;
        g.valid[i] = 1;
        g.position[i] = p;
        g.geometricNormal[i] = g.shadingNormal[i] = normal;
        g.depth[i] = t;
        // A light high behind the camera: the box shadows the floor and wall behind it, with a
        // penumbra that widens with the distance from the box.
        float visible;
        if (worstCase) {
          visible = 0.5f;
        } else {
          const float behind = std::max(0.0f, -3 - p.z) + (normal.y == 0 && p.z < -5.9f ? p.y : 0.0f);
          const float halfWidth = 0.6f + 0.3f * behind, soft = 0.15f + 0.5f * behind;
          visible = p.z < -3 ? std::clamp((std::fabs(p.x) - halfWidth) / soft + 0.5f, 0.0f, 1.0f) : 1.0f;
        }
        Rng rng(HashKey(7, i, 0));
        const float V = rng.Uniform() < visible ? 1.0f : 0.0f;
        const Vec3f albedo = normal.y > 0 ? Vec3f(0.6f, 0.55f, 0.5f) : Vec3f(0.7f, 0.7f, 0.75f);
        const Vec3f U = albedo * (1.0f / (1.0f + 0.05f * t * t));
        const Vec3f UN = U * (0.4f + 1.2f * rng.Uniform());  // shading noise, the same in S_N
        unshadowed.SetRgb(x, y, U);
        estimate.SetRgb(x, y, UN);
        shadowed.SetRgb(x, y, UN * V);
      }
  }
  static DenoiseFixture& Get(bool worstCase) {
    static DenoiseFixture scene(false), worst(true);
    return worstCase ? worst : scene;
  }
};

void BM_Denoise1080p(benchmark::State& state) {
  const auto& f = DenoiseFixture::Get(state.range(0) != 0);
  const DenoiseOutputs wanted = state.range(1) ? DenoiseOutputs::All() : DenoiseOutputs{};
  ShadowDenoiser denoiser(DenoiseOptions{});
  DenoisedShadows out;
  denoiser.Denoise(f.g.Guides(), f.unshadowed, f.shadowed, f.estimate, 1, out, wanted);  // size the scratch
  DenoiseTimings sum;
  for (auto _ : state) {
    denoiser.Denoise(f.g.Guides(), f.unshadowed, f.shadowed, f.estimate, 1, out, wanted);
    const DenoiseTimings& t = out.timings;
    sum.prepare += t.prepare, sum.noise += t.noise, sum.box += t.box;
    sum.filterH += t.filterH, sum.filterV += t.filterV, sum.composite += t.composite;
    benchmark::DoNotOptimize(out.composite.Data());
  }
  for (const PassTiming& p : sum.Passes())
    state.counters[p.name + "_ms"] = benchmark::Counter(p.milliseconds, benchmark::Counter::kAvgIterations);
  denoiser.Denoise(f.g.Guides(), f.unshadowed, f.shadowed, f.estimate, 1, out, DenoiseOutputs{.radius = true});
  size_t filtered = 0;
  for (size_t i = 0; i < out.radius.PixelCount(); ++i) filtered += out.radius.Data()[i] > 0;
  state.counters["filtered"] = double(filtered) / double(out.radius.PixelCount());
  state.SetLabel(std::string(state.range(0) ? "every pixel noisy" : "box, floor and wall, 1 spp penumbra") +
                 (state.range(1) ? ", all AOVs" : ""));
}

// The minimum over repetitions too: on a machine shared with other work, the least
// disturbed run is the closest to the denoiser's own cost.
BENCHMARK(BM_Denoise1080p)
    ->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); })
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->ArgNames({"worst", "aovs"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace penumbra
