// The shadow denoiser (src/penumbra/denoise): the total-variation noise estimate, the
// cross-bilateral filter's edge stops and shared weights, the composite's guard, options,
// and determinism. All on synthetic G-buffers built here, a few thousand pixels each.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "../support/threads.h"
#include "penumbra/denoise/bilateral.h"
#include "penumbra/denoise/denoiser.h"
#include "penumbra/denoise/noise_estimate.h"
#include "penumbra/math/rng.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/util/error.h"

namespace penumbra {
namespace {

struct SurfaceSample {
  bool valid = true;
  Vec3f position, normal;
};

// A G-buffer from a function of the pixel; depth is the distance to the origin (the camera).
GBuffer MakeGBuffer(int width, int height, const std::function<SurfaceSample(int, int)>& surface) {
  GBuffer g;
  g.width = width;
  g.height = height;
  const size_t n = size_t(width) * height;
  g.valid.resize(n);
  g.position.resize(n);
  g.geometricNormal.resize(n);
  g.shadingNormal.resize(n);
  g.depth.resize(n);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t i = g.Index(x, y);
      const SurfaceSample s = surface(x, y);
      g.valid[i] = s.valid;
      g.position[i] = s.valid ? s.position : Vec3f(0);
      g.geometricNormal[i] = g.shadingNormal[i] = s.valid ? s.normal : Vec3f(0);
      g.depth[i] = s.valid ? Length(s.position) : std::numeric_limits<float>::infinity();
    }
  return g;
}

// The point of a fronto-parallel plane at distance 'depth' seen through pixel (x, y) of a
// pinhole camera with 1 mrad pixels.
Vec3f PlanePoint(int width, int height, int x, int y, float depth) {
  const float pixel = 1e-3f;
  return {(x + 0.5f - width / 2.0f) * pixel * depth, (height / 2.0f - y - 0.5f) * pixel * depth, -depth};
}

GBuffer FrontPlane(int width, int height, float depth = 3) {
  return MakeGBuffer(width, height, [&](int x, int y) {
    return SurfaceSample{true, PlanePoint(width, height, x, y, depth), {0, 0, 1}};
  });
}

Image Filled(int width, int height, const std::function<Vec3f(int, int)>& value) {
  Image image(width, height, 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.SetRgb(x, y, value(x, y));
  return image;
}

float Uniform(uint64_t a, uint64_t b, uint64_t c = 0) { return Rng(HashKey(a, b, c)).Uniform(); }

// 1 spp visibility: 1 with probability p.
float Visible(float p, int x, int y, uint64_t salt = 0) { return Uniform(x, y, salt) < p ? 1.0f : 0.0f; }

bool SameBits(const Image& a, const Image& b) {
  return a.Width() == b.Width() && a.Height() == b.Height() && a.Channels() == b.Channels() &&
         std::memcmp(a.Data(), b.Data(), a.PixelCount() * a.Channels() * sizeof(float)) == 0;
}

PaddedPlane RatioPlane(const std::function<float(int, int)>& ratio, int width, int height, int halfLength = 8) {
  PaddedPlane r;
  r.Resize(width, height, halfLength + 2);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) r.Row(y)[x] = ratio(x, y);
  return r;
}

std::vector<float> EstimateNoise(const std::function<float(int, int)>& ratio, int width, int height, int halfLength = 8,
                                 uint64_t seed = 1) {
  std::vector<float> noise(size_t(width) * height);
  NoiseEstimator estimator;
  estimator.Estimate(RatioPlane(ratio, width, height, halfLength), halfLength, 4, seed, noise);
  return noise;
}

// The noise at which σ = saturate(s·noise)·R reaches the pass-through limit of 0.5 pixel.
float PassThroughNoise(int radius) { return 0.5f / (DenoiseOptions{}.noiseScale * float(radius)); }

TEST(DenoiseNoiseEstimate, ZeroOnAConstantRatio) {
  const int w = 48, h = 40;
  for (float value : {0.0f, 0.37f, 1.0f}) {
    const auto noise = EstimateNoise([&](int, int) { return value; }, w, h);
    for (float v : noise) ASSERT_EQ(v, 0.0f);
  }
}

TEST(DenoiseNoiseEstimate, BelowThePassThroughLimitOnASmoothRatio) {
  const int w = 64, h = 64;
  // Linear: interpolated line samples have second differences of 0 up to rounding.
  const auto linear = EstimateNoise([](int x, int y) { return 0.2f + 0.006f * x + 0.004f * y; }, w, h);
  // Quadratic bowl, curvature 2e-4 per pixel²: the second differences are 2e-4 to 4e-4.
  const auto quadratic =
      EstimateNoise([](int x, int y) { return 0.3f + 1e-4f * (Sqr(x - 31.5f) + Sqr(y - 31.5f)); }, w, h);
  float maxLinear = 0, maxQuadratic = 0;
  for (size_t i = 0; i < linear.size(); ++i) {
    maxLinear = std::max(maxLinear, linear[i]);
    maxQuadratic = std::max(maxQuadratic, quadratic[i]);
  }
  std::printf("[ figures  ] noise estimate: linear ratio max %.2g, quadratic max %.3g, pass-through below %.3g\n",
              maxLinear, maxQuadratic, PassThroughNoise(DenoiseOptions{}.radius));
  EXPECT_LT(maxLinear, 1e-3f);
  EXPECT_LT(maxQuadratic, PassThroughNoise(DenoiseOptions{}.radius));
}

// A hard shadow boundary and white noise with the same variance: total variation tells
// them apart, variance does not (so this test fails for a variance-based estimate).
TEST(DenoiseNoiseEstimate, StepEdgeFarBelowWhiteNoiseOfTheSameVariance) {
  const int w = 96, h = 96, R = 8;
  const auto step = [](int x, int) { return x < 48 ? 0.0f : 1.0f; };
  const auto white = [](int x, int y) { return Visible(0.5f, x, y, 7); };  // Bernoulli(1/2): variance 1/4
  const auto stepNoise = EstimateNoise(step, w, h, R), whiteNoise = EstimateNoise(white, w, h, R);

  // The window statistic a variance-based estimate would use, over the same (2R+1)² square.
  const auto variance = [&](const std::function<float(int, int)>& r, int cx, int cy) {
    double sum = 0, sum2 = 0;
    int count = 0;
    for (int y = cy - R; y <= cy + R; ++y)
      for (int x = cx - R; x <= cx + R; ++x) {
        sum += r(x, y);
        sum2 += Sqr(r(x, y));
        ++count;
      }
    return sum2 / count - Sqr(float(sum / count));
  };
  // Interior pixels next to the edge (x = 47, 48) and interior pixels of the noise.
  double stepMax = 0, whiteMean = 0, stepVar = 0, whiteVar = 0;
  int edgeCount = 0, whiteCount = 0;
  for (int y = R + 1; y < h - R - 1; ++y) {
    for (int x : {47, 48}) {
      stepMax = std::max(stepMax, double(stepNoise[size_t(y) * w + x]));
      stepVar += variance(step, x, y);
      ++edgeCount;
    }
    for (int x = R + 1; x < w - R - 1; ++x) {
      whiteMean += whiteNoise[size_t(y) * w + x];
      if (x % 8 == 0) whiteVar += variance(white, x, y);
      whiteCount += x % 8 == 0;
    }
  }
  whiteMean /= double(h - 2 * R - 2) * (w - 2 * R - 2);
  stepVar /= edgeCount;
  whiteVar /= whiteCount;
  std::printf("[ figures  ] step edge: TV estimate max %.3f, variance %.3f; white noise: TV mean %.3f, variance %.3f\n",
              stepMax, stepVar, whiteMean, whiteVar);
  // Total variation: the edge is far below the noise ...
  EXPECT_LT(stepMax, 0.45 * whiteMean);
  EXPECT_GT(whiteMean, 0.75);
  // ... while variance sees the same number for both: it would blur the hard edge as much
  // as the noise.
  EXPECT_NEAR(stepVar / whiteVar, 1.0, 0.1);
}

// The vectorised rows (interior and border) give the bits of the sample-by-sample reference.
TEST(DenoiseNoiseEstimate, RowsMatchThePerPixelReference) {
  const int w = 150, h = 40;
  const auto ratio = [](int x, int y) {
    return x < 60 ? Visible(0.4f, x, y) : Clamp(0.01f * x + 0.2f * std::sin(0.3f * y), 0.0f, 1.0f);
  };
  const PaddedPlane r = RatioPlane(ratio, w, h);
  std::vector<float> noise(size_t(w) * h);
  NoiseEstimator estimator;
  estimator.Estimate(r, 8, 4, 3, noise);
  int nonzero = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      ASSERT_EQ(noise[size_t(y) * w + x], estimator.EstimateAt(r, x, y, 8, 4, 3)) << x << "," << y;
      nonzero += noise[size_t(y) * w + x] > 0;
    }
  EXPECT_GT(nonzero, w * h / 2);
}

TEST(DenoiseNoiseEstimate, BoxBlurAveragesValidPixelsOnly) {
  const int w = 4, h = 3;
  const std::vector<float> in = {1, 1, 1, 1, 1, 9, 1, 1, 1, 1, 1, 1};
  std::vector<uint8_t> mask(in.size(), 1);
  std::vector<float> out(in.size());
  mask[5] = 0;  // the 9 is background
  BoxBlur3x3(in, mask, w, h, out);
  for (size_t i = 0; i < in.size(); ++i) EXPECT_FLOAT_EQ(out[i], i == 5 ? 0.0f : 1.0f) << i;
}

// Inputs of one light over a G-buffer: U = 1, U_N = shading noise, S_N = U_N · visibility.
struct Inputs {
  Image unshadowed, shadowed, estimate;
};

Inputs MakeInputs(int w, int h, const std::function<float(int, int)>& visibility) {
  Inputs in;
  in.unshadowed = Filled(w, h, [](int, int) { return Vec3f(1.0f, 0.8f, 0.6f); });
  in.estimate = Filled(w, h, [](int x, int y) {
    const float s = 0.5f + Uniform(x, y, 99);  // the same shading noise in S_N and U_N
    return Vec3f(1.0f, 0.8f, 0.6f) * s;
  });
  in.shadowed = Filled(w, h, [&](int x, int y) { return in.estimate.Rgb(x, y) * visibility(x, y); });
  return in;
}

TEST(Denoiser, PixelsBelowTheNoiseThresholdPassThroughUnchanged) {
  const int w = 96, h = 48;
  const GBuffer g = FrontPlane(w, h);
  // Left third: a noisy penumbra. Elsewhere the ratio is exactly 0.5 though U_N is noisy.
  const Inputs in = MakeInputs(w, h, [](int x, int y) { return x < 32 ? Visible(0.5f, x, y) : 0.5f; });
  ShadowDenoiser denoiser(DenoiseOptions{});
  DenoisedShadows out;
  denoiser.Denoise(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 1, out, DenoiseOutputs::All());
  // Noise lines reach R_e + 1 pixels, the box one more: beyond x = 32 + 10 nothing filters.
  int filtered = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool passes = out.radius.At(x, y, 0) == 0;
      filtered += !passes;
      if (x >= 42) {
        ASSERT_TRUE(passes) << x << "," << y;
        ASSERT_LE(out.noise.At(x, y, 0), PassThroughNoise(DenoiseOptions{}.radius));
      }
      if (passes)
        for (int c = 0; c < 3; ++c) {
          ASSERT_EQ(out.shadowed.At(x, y, c), in.shadowed.At(x, y, c));
          ASSERT_EQ(out.estimate.At(x, y, c), in.estimate.At(x, y, c));
        }
    }
  EXPECT_GT(filtered, 32 * h * 9 / 10);  // the penumbra does filter
  // The analytic shading comes through the composite untouched where the ratio is smooth.
  for (int y = 0; y < h; ++y)
    for (int x = 42; x < w; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_FLOAT_EQ(out.composite.At(x, y, c), in.unshadowed.At(x, y, c) * 0.5f);
}

// σ = saturate(s·noise)·R with s = noise_scale for a single frame and, with a per-pixel filter
// scale (accumulated inputs), s = accumulated_noise_scale and σ times the scale.
TEST(Denoiser, RadiusFollowsTheNoiseScaleOfItsRegime) {
  const int w = 64, h = 32;
  const GBuffer g = FrontPlane(w, h);
  const Inputs in = MakeInputs(w, h, [](int x, int y) { return Visible(x / 64.0f, x, y); });
  DenoiseOptions o;
  o.noiseScale = 0.5f;
  o.accumulatedNoiseScale = 3;
  ShadowDenoiser denoiser(o);
  DenoisedShadows single, accumulated;
  denoiser.Denoise(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 1, single, DenoiseOutputs::All());
  const std::vector<float> scale(size_t(w) * h, 0.75f);
  denoiser.Denoise(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 1, accumulated, DenoiseOutputs::All(),
                   scale.data());
  const auto sigma = [&](float s, float noise, float factor) {
    const float r = std::min(s * noise, 1.0f) * float(o.radius) * factor;
    return r > 0.5f ? r : 0.0f;
  };
  int saturatedOnlyAccumulated = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float noise = single.noise.At(x, y, 0);
      ASSERT_EQ(accumulated.noise.At(x, y, 0), noise);
      ASSERT_FLOAT_EQ(single.radius.At(x, y, 0), sigma(o.noiseScale, noise, 1)) << x << "," << y;
      ASSERT_FLOAT_EQ(accumulated.radius.At(x, y, 0), sigma(o.accumulatedNoiseScale, noise, 0.75f)) << x << "," << y;
      saturatedOnlyAccumulated += noise > 1 / 3.0f && noise < 1.5f;
    }
  EXPECT_GT(saturatedOnlyAccumulated, w * h / 4);  // where the two regimes' radii differ in kind
}

TEST(Denoiser, ReducesTheErrorOfANoisySoftShadow) {
  const int w = 128, h = 64;
  const GBuffer g = FrontPlane(w, h);
  const auto truth = [](int x, int) { return Clamp((x - 16) / 96.0f, 0.0f, 1.0f); };  // a wide penumbra
  const Inputs in = MakeInputs(w, h, [&](int x, int y) { return Visible(truth(x, y), x, y); });
  ShadowDenoiser denoiser(DenoiseOptions{});
  DenoisedShadows out;
  denoiser.Denoise(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 1, out, DenoiseOutputs::All());
  double rawError = 0, denoisedError = 0;
  for (int y = 8; y < h - 8; ++y)
    for (int x = 8; x < w - 8; ++x) {
      const float raw = Luminance(in.shadowed.Rgb(x, y)) / Luminance(in.estimate.Rgb(x, y));
      rawError += Sqr(raw - truth(x, y));
      denoisedError += Sqr(Luminance(out.ratio.Rgb(x, y)) - truth(x, y));
    }
  std::printf("[ figures  ] 1 spp penumbra: ratio MSE raw %.4f, denoised %.4f (%.1fx lower)\n",
              rawError / ((w - 16) * (h - 16)), denoisedError / ((w - 16) * (h - 16)), rawError / denoisedError);
  EXPECT_LT(denoisedError, rawError / 8);
}

// Two configurations that differ only on one side of a discontinuity: the other side's
// output moves by no more than its cross-edge weights (here below e^-12) allow. The noise
// scale saturates σ at R on this side whatever the other side's noise: the estimate's lines
// cross the edge, so with the default scale a noisier other side widens this side's radius
// near it (docs/denoiser.md, "Limits"), which is not mixing and is not what this tests.
void ExpectSidesDoNotMix(const char* what, const GBuffer& g, const std::function<bool(int, int)>& leftSide) {
  const int w = g.width, h = g.height;
  const auto make = [&](float rightVisibility) {
    return MakeInputs(w, h, [&](int x, int y) {
      return leftSide(x, y) ? Visible(0.3f, x, y) : Visible(rightVisibility, x, y, 5);
    });
  };
  const Inputs a = make(0.9f), b = make(0.05f);
  DenoiseOptions options;
  options.noiseScale = 16;
  ShadowDenoiser denoiser(options);
  DenoisedShadows outA, outB;
  denoiser.Denoise(g.Guides(), a.unshadowed, a.shadowed, a.estimate, 3, outA, DenoiseOutputs::All());
  denoiser.Denoise(g.Guides(), b.unshadowed, b.shadowed, b.estimate, 3, outB, DenoiseOutputs::All());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (leftSide(x, y)) ASSERT_EQ(outA.radius.At(x, y, 0), outB.radius.At(x, y, 0)) << x << "," << y;
  double sideMean = 0, rawMean = 0, maxChange = 0;
  int count = 0, filtered = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!leftSide(x, y)) continue;
      const float ra = Luminance(outA.ratio.Rgb(x, y)), rb = Luminance(outB.ratio.Rgb(x, y));
      maxChange = std::max(maxChange, double(std::fabs(ra - rb)));
      sideMean += ra;
      rawMean += Luminance(a.shadowed.Rgb(x, y)) / Luminance(a.estimate.Rgb(x, y));
      ++count;
      filtered += outA.radius.At(x, y, 0) > 0;
    }
  sideMean /= count;
  rawMean /= count;
  std::printf(
      "[ figures  ] %s: the other side's change moves this side by at most %.2g; its mean ratio %.4f "
      "(raw %.4f)\n",
      what, maxChange, sideMean, rawMean);
  EXPECT_GT(filtered, count / 2);
  EXPECT_LT(maxChange, 1e-4);
  // Its level is its own: no pull towards the other side (0.9 or 0.05).
  EXPECT_NEAR(sideMean, rawMean, 0.01);
}

TEST(Denoiser, NeverMixesAcrossADepthDiscontinuity) {
  const int w = 64, h = 48;
  // Left half at 2 m, right half at 4 m: a box edge in front of a wall.
  const GBuffer g = MakeGBuffer(w, h, [&](int x, int y) {
    return SurfaceSample{true, PlanePoint(w, h, x, y, x < 32 ? 2.0f : 4.0f), {0, 0, 1}};
  });
  ExpectSidesDoNotMix("depth edge", g, [](int x, int) { return x < 32; });
}

TEST(Denoiser, NeverMixesAcrossANormalDiscontinuity) {
  const int w = 64, h = 48;
  // A 90° convex crease at x = 32 (z = -3 - |X|): positions and depth continuous, normals not.
  const GBuffer g = MakeGBuffer(w, h, [&](int x, int y) {
    const Vec3f ray = PlanePoint(w, h, x, y, 1.0f);  // z = -1
    const float sign = ray.x < 0 ? -1.0f : 1.0f;
    const float s = 3.0f / (1.0f - std::fabs(ray.x));  // s·ray on z = -3 - |x|
    return SurfaceSample{true, ray * s, Normalize(Vec3f(sign, 0, 1))};
  });
  ExpectSidesDoNotMix("normal crease", g, [](int x, int) { return x < 32; });
}

TEST(Denoiser, BackgroundNeitherGivesNorReceives) {
  const int w = 64, h = 48;
  const auto hit = [](int x, int y) { return Sqr(x - 32) + Sqr(y - 24) > 100; };  // a hole in the middle
  const GBuffer g = MakeGBuffer(w, h, [&](int x, int y) {
    return SurfaceSample{hit(x, y), PlanePoint(w, h, x, y, 3.0f), {0, 0, 1}};
  });
  Inputs a = MakeInputs(w, h, [](int x, int y) { return Visible(0.5f, x, y); });
  Inputs b = a;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (!hit(x, y)) b.shadowed.SetRgb(x, y, Vec3f(100.0f)), b.estimate.SetRgb(x, y, Vec3f(0.01f));
  ShadowDenoiser denoiser(DenoiseOptions{});
  DenoisedShadows outA, outB;
  denoiser.Denoise(g.Guides(), a.unshadowed, a.shadowed, a.estimate, 1, outA, DenoiseOutputs::All());
  denoiser.Denoise(g.Guides(), b.unshadowed, b.shadowed, b.estimate, 1, outB, DenoiseOutputs::All());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        if (hit(x, y)) {
          ASSERT_EQ(outA.shadowed.At(x, y, c), outB.shadowed.At(x, y, c)) << x << "," << y;
        } else {
          ASSERT_EQ(outB.shadowed.At(x, y, c), b.shadowed.At(x, y, c));
          ASSERT_EQ(outB.estimate.At(x, y, c), b.estimate.At(x, y, c));
          ASSERT_EQ(outB.radius.At(x, y, 0), 0.0f);
        }
      }
}

// A G-buffer with a little of everything (slanted, bumpy, several depths) and a σ that
// filters every pixel at the largest radius, filtered tile by tile as the denoiser does.
struct ForcedFilter {
  int w, h;
  GBuffer g;
  Image unshadowed;
  std::vector<uint8_t> valid;
  std::vector<float> sigma;
  ForcedFilter(int width, int height, int radius) : w(width), h(height) {
    g = MakeGBuffer(w, h, [&](int x, int y) {
      const float depth = 2 + (x / 16) * 0.5f + 0.01f * y;
      return SurfaceSample{true, PlanePoint(w, h, x, y, depth), Normalize(Vec3f(0.2f * Uniform(x, y, 1), 0.1f, 1))};
    });
    unshadowed = Filled(w, h, [](int x, int y) { return Vec3f(0.5f + Uniform(x, y, 2)); });
    valid.assign(size_t(w) * h, 1);
    sigma.assign(size_t(w) * h, float(radius));
  }
  // Filters shadowed (and estimate) and returns the filtered planes' pixels as images.
  std::pair<Image, Image> Run(const Image& shadowed, const Image& estimate, int radius, int tileSize) {
    FilterSources src;
    src.guides = g.Guides();
    src.unshadowed = &unshadowed;
    src.shadowed = &shadowed;
    src.estimate = &estimate;
    src.valid = valid.data();
    src.sigma = sigma.data();
    src.radius = radius;
    src.stops = {16 * 0.693f, 16, 16, 0.693f};
    Image s(w, h, 3), u(w, h, 3);
    TileFilter filter;
    for (int y0 = 0; y0 < h; y0 += tileSize)
      for (int x0 = 0; x0 < w; x0 += tileSize) {
        const Tile tile{0, x0, y0, std::min(w, x0 + tileSize), std::min(h, y0 + tileSize)};
        filter.Filter(src, tile);
        for (int y = tile.y0; y < tile.y1; ++y)
          for (int x = tile.x0; x < tile.x1; ++x) {
            const size_t j = size_t(y - tile.y0) * (tile.x1 - tile.x0) + (x - tile.x0);
            for (int c = 0; c < 3; ++c) {
              s.At(x, y, c) = filter.Result(c)[j];
              u.At(x, y, c) = filter.Result(3 + c)[j];
            }
          }
      }
    return {s, u};
  }
};

TEST(DenoiseFilter, PreservesAConstantImage) {
  ForcedFilter f(70, 50, 8);
  const Image a = Filled(f.w, f.h, [](int, int) { return Vec3f(0.25f, 1.0f, 3.7f); });
  const Image b = Filled(f.w, f.h, [](int, int) { return Vec3f(1e-3f, 123.0f, 0.0f); });
  const auto [fa, fb] = f.Run(a, b, 8, 32);
  double worst = 0;
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x)
      for (int c = 0; c < 3; ++c) {
        for (const auto& [in, out] : {std::pair(&a, &fa), std::pair(&b, &fb)}) {
          const float v = in->At(x, y, c);
          ASSERT_NEAR(out->At(x, y, c), v, 1e-6f * v) << x << "," << y;
          if (v > 0) worst = std::max(worst, std::fabs(out->At(x, y, c) - v) / double(v));
        }
      }
  std::printf("[ figures  ] constant image through both passes: worst relative change %.2g\n", worst);
}

TEST(DenoiseFilter, IdenticalImagesGetIdenticalWeights) {
  ForcedFilter f(70, 50, 6);
  const Image noisy = Filled(f.w, f.h, [](int x, int y) {
    return Vec3f(Uniform(x, y, 11), 2 * Uniform(x, y, 12), 3 * Uniform(x, y, 13));
  });
  const auto [s, u] = f.Run(noisy, noisy, 6, 32);
  bool changed = false;
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x)
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(s.At(x, y, c) / u.At(x, y, c), 1.0f);
        changed |= s.At(x, y, c) != noisy.At(x, y, c);
      }
  EXPECT_TRUE(changed);
}

TEST(DenoiseFilter, ResultDoesNotDependOnTheTiling) {
  ForcedFilter f(150, 70, 8);
  for (size_t i = 0; i < f.sigma.size(); ++i) f.sigma[i] = 8 * Uniform(i, 0, 21);  // some pass through
  const Image s = Filled(f.w, f.h, [](int x, int y) { return Vec3f(Visible(0.5f, x, y)); });
  const Image u = Filled(f.w, f.h, [](int x, int y) { return Vec3f(0.5f + Uniform(x, y, 4)); });
  const auto [s128, u128] = f.Run(s, u, 8, 128);
  const auto [s17, u17] = f.Run(s, u, 8, 17);
  EXPECT_TRUE(SameBits(s128, s17));
  EXPECT_TRUE(SameBits(u128, u17));
}

TEST(Denoiser, ShadowedOnlyUsesTheSameWeights) {
  const int w = 64, h = 48;
  const GBuffer g = FrontPlane(w, h);
  const Inputs in = MakeInputs(w, h, [](int x, int y) { return Visible(x / 64.0f, x, y); });
  ShadowDenoiser denoiser(DenoiseOptions{});
  DenoisedShadows both, alone;
  denoiser.Denoise(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 9, both, DenoiseOutputs::All());
  denoiser.DenoiseShadowedOnly(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 9, alone, DenoiseOutputs::All());
  EXPECT_TRUE(SameBits(both.shadowed, alone.shadowed));
  EXPECT_TRUE(SameBits(alone.composite, alone.shadowed));
  EXPECT_TRUE(SameBits(both.radius, alone.radius));
  EXPECT_EQ(alone.estimate.PixelCount(), 0u);
  EXPECT_EQ(alone.ratio.PixelCount(), 0u);
}

// The guard is relative to the pixel's analytic U: U_den <= 1e-4 U gives ratio 1, whatever the
// scale of the scene.
TEST(DenoiseComposite, GuardsTheRatioWhereTheEstimateIsDarkRelativeToU) {
  for (const float scale : {1.0f, 1e-6f, 1e6f}) {
    SCOPED_TRACE(scale);
    const Image u = Filled(2, 1, [&](int x, int) { return Vec3f(2.0f, 3.0f, 4.0f) * scale; });
    Image s(2, 1, 3), e(2, 1, 3);
    s.SetRgb(0, 0, Vec3f{0.5f, 1e-4f, 0.0f} * scale);
    e.SetRgb(0, 0, Vec3f{1.0f, 2.9e-4f, 0.0f} * scale);  // green (< 1e-4 of U = 3) and blue below the guard
    s.SetRgb(1, 0, Vec3f{0.2f, 0.3f, 2e-4f} * scale);
    e.SetRgb(1, 0, Vec3f{0.4f, 0.3f, 4.1e-4f} * scale);  // blue just above it: a real ratio
    const Image ratio = ShadowRatio(u, s, e), composite = CompositeRatio(u, s, e);
    const Vec3f expected[2] = {{0.5f, 1.0f, 1.0f}, {0.5f, 1.0f, 2e-4f / 4.1e-4f}};
    for (int x = 0; x < 2; ++x)
      for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(ratio.At(x, 0, c), expected[x][c]) << x << c;
        EXPECT_FLOAT_EQ(composite.At(x, 0, c), expected[x][c] * u.At(x, 0, c)) << x << c;
      }
  }
}

TEST(Denoiser, DeterministicOnAnyThreadCount) {
  const int w = 160, h = 90;
  const GBuffer g = MakeGBuffer(w, h, [&](int x, int y) {
    return SurfaceSample{y > 4, PlanePoint(w, h, x, y, x < 100 ? 3.0f : 5.0f), {0, 0, 1}};
  });
  const Inputs in = MakeInputs(w, h, [](int x, int y) { return Visible(Clamp((x - 40) / 80.0f, 0, 1), x, y); });
  ShadowDenoiser denoiser(DenoiseOptions{});
  DenoisedShadows one;
  test::RunOnThreads(1, [&] {
    denoiser.Denoise(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 5, one, DenoiseOutputs::All());
  });
  for (const int threads : test::kThreadCounts) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    DenoisedShadows two;
    test::RunOnThreads(threads, [&] {
      denoiser.Denoise(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 5, two, DenoiseOutputs::All());
    });
    EXPECT_TRUE(SameBits(one.shadowed, two.shadowed));
    EXPECT_TRUE(SameBits(one.estimate, two.estimate));
    EXPECT_TRUE(SameBits(one.composite, two.composite));
    EXPECT_TRUE(SameBits(one.noise, two.noise));
  }
  // And a reused denoiser gives what a fresh one gives.
  ShadowDenoiser fresh(DenoiseOptions{});
  DenoisedShadows three;
  fresh.Denoise(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 5, three, DenoiseOutputs::All());
  EXPECT_TRUE(SameBits(one.composite, three.composite));
  // Another seed moves the noise lines.
  denoiser.Denoise(g.Guides(), in.unshadowed, in.shadowed, in.estimate, 6, three, DenoiseOutputs::All());
  EXPECT_FALSE(SameBits(one.noise, three.noise));
}

TEST(Denoiser, RejectsMismatchedImages) {
  const GBuffer g = FrontPlane(16, 8);
  const Inputs in = MakeInputs(16, 8, [](int, int) { return 1.0f; });
  const Image small(8, 8, 3);
  ShadowDenoiser denoiser(DenoiseOptions{});
  DenoisedShadows out;
  EXPECT_THROW(denoiser.Denoise(g.Guides(), small, in.shadowed, in.estimate, 1, out), std::invalid_argument);
  EXPECT_THROW(denoiser.Denoise(g.Guides(), in.unshadowed, in.shadowed, small, 1, out), std::invalid_argument);
}

TEST(DenoiseOptionsTest, ValidationRejectsImpossibleValues) {
  EXPECT_NO_THROW(DenoiseOptions{}.Validate());
  const auto rejects = [](const std::function<void(DenoiseOptions&)>& change, const char* word) {
    DenoiseOptions o;
    change(o);
    try {
      o.Validate();
      ADD_FAILURE() << "accepted " << word;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
    EXPECT_THROW(ShadowDenoiser{o}, std::invalid_argument);
  };
  rejects([](DenoiseOptions& o) { o.radius = 0; }, "radius");
  rejects([](DenoiseOptions& o) { o.radius = -3; }, "radius");
  rejects([](DenoiseOptions& o) { o.radius = MaxDenoiseRadius + 1; }, "radius");
  rejects([](DenoiseOptions& o) { o.noiseRadius = 1; }, "noise_radius");
  rejects([](DenoiseOptions& o) { o.noiseScale = 0; }, "noise_scale");
  rejects([](DenoiseOptions& o) { o.noiseScale = std::nanf(""); }, "noise_scale");
  rejects([](DenoiseOptions& o) { o.noiseScale = 17; }, "noise_scale");
  rejects([](DenoiseOptions& o) { o.accumulatedNoiseScale = 0; }, "accumulated_noise_scale");
  rejects([](DenoiseOptions& o) { o.accumulatedNoiseScale = std::nanf(""); }, "accumulated_noise_scale");
  rejects([](DenoiseOptions& o) { o.lineCount = 0; }, "lines");
  rejects([](DenoiseOptions& o) { o.lineCount = MaxNoiseLines + 1; }, "lines");
  rejects([](DenoiseOptions& o) { o.depthWeight = -1; }, "depth_weight");
  rejects([](DenoiseOptions& o) { o.normalWeight = std::nanf(""); }, "normal_weight");
  rejects([](DenoiseOptions& o) { o.planeWeight = std::numeric_limits<float>::infinity(); }, "plane_weight");
  rejects([](DenoiseOptions& o) { o.analyticWeight = -0.5f; }, "analytic_weight");
}

TEST(DenoiseOptionsTest, ParsesJsonAndNamesTheFileInErrors) {
  using nlohmann::json;
  EXPECT_EQ(DenoiseOptionsFromJson(json::object(), "scene.json"), DenoiseOptions{});
  const DenoiseOptions o = DenoiseOptionsFromJson(
      json::parse(
          R"({"radius": 6, "noise_scale": 1, "accumulated_noise_scale": 2, "noise_radius": 6, "lines": 3, "depth_weight": 2.5, "normal_weight": 0,
                      "plane_weight": 7, "analytic_weight": 0.25})"),
      "scene.json");
  EXPECT_EQ(o.radius, 6);
  EXPECT_EQ(o.noiseRadius, 6);
  EXPECT_EQ(o.noiseScale, 1.0f);
  EXPECT_EQ(o.accumulatedNoiseScale, 2.0f);
  EXPECT_EQ(o.lineCount, 3);
  EXPECT_EQ(o.depthWeight, 2.5f);
  EXPECT_EQ(o.normalWeight, 0.0f);
  EXPECT_EQ(o.planeWeight, 7.0f);
  EXPECT_EQ(o.analyticWeight, 0.25f);
  EXPECT_EQ(DenoiseOptionsFromJson(DenoiseOptionsToJson(o), "x"), o);

  const auto fails = [](const std::string& text, const std::string& words) {
    try {
      DenoiseOptionsFromJson(json::parse(text), "scene.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("scene.json: ", 0), 0u) << message;
      EXPECT_NE(message.find(words), std::string::npos) << message;
    }
  };
  fails(R"({"radus": 4})", "unknown key 'radus'");
  fails(R"({"radius": "8"})", "\"radius\" must be an integer");
  fails(R"({"radius": 8.5})", "\"radius\" must be an integer");
  fails(R"({"radius": 99999999999})", "\"radius\" is out of range");
  fails(R"({"radius": 0})", "radius must be between 1 and 32");
  fails(R"({"plane_weight": -2})", "plane_weight must be a finite number >= 0");
  fails(R"({"depth_weight": [1]})", "\"depth_weight\" must be a number");
  fails(R"([1, 2])", "must be an object");
}

}  // namespace
}  // namespace penumbra
