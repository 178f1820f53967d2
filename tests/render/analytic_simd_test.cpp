// The SIMD kernels of AnalyticShader::Shade (ShadeAnalyticSimd) against the scalar reference,
// lane by lane, on every instruction set this build has kernels for and this CPU runs: random
// shading points and lights, and adversarial ones (grazing views, lights crossing the horizon,
// tiny and huge lights, points behind or on the light, bent shading normals, 3 to 16 vertices,
// disks and spheres).
//
// Stated tolerance (analytic_simd.h): the integrals I_D, I_S within 1e-6 absolute + 1e-5
// relative of the scalar ones, U_l correspondingly. The kernels repeat the scalar float
// operations (no fused multiply-adds), so most lanes agree bit for bit and the others differ by
// the order of the edge sum after a clip; the test reports the largest difference it saw
// (1.8e-7 when written) and how many lanes were not bit-identical.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>
#include <vector>

#include "penumbra/math/constants.h"
#include "penumbra/math/rng.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/analytic_simd.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/simd_isa.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

constexpr float AbsoluteTolerance = 1e-6f;
constexpr float RelativeTolerance = 1e-5f;

using test::UniformSphere;

// A regular polygon of 'count' vertices about 'center', winding counter-clockwise about
// 'normal' (so it emits along 'normal').
AreaLight RegularLight(Vec3f center, Vec3f normal, float radius, int count, bool twoSided, float rotation = 0) {
  const Frame frame = Frame::FromZ(normal);
  std::vector<Vec3f> v;
  for (int i = 0; i < count; ++i) {
    const float t = rotation + TwoPi * float(i) / float(count);
    v.push_back(center + frame.x * (radius * std::cos(t)) + frame.y * (radius * std::sin(t)));
  }
  return AreaLight(v, Vec3f{3, 2, 1}, twoSided);
}

BsdfParams RandomMaterial(Rng& rng) {
  const float roughness = 0.02f + 0.98f * rng.Uniform();
  switch (int(rng.Uniform() * 3)) {
    case 0: return BsdfParams::FromMetallicRoughness(Vec3f(0.8f, 0.5f, 0.3f), 0, 1, /*specular=*/0);  // diffuse
    case 1: return BsdfParams::FromMetallicRoughness(Vec3f(0.9f, 0.7f, 0.5f), 1, roughness);          // metal
    default: return BsdfParams::FromMetallicRoughness(Vec3f(0.5f, 0.3f, 0.2f), 0, roughness);         // dielectric
  }
}

// A shading point at 'p' with geometric normal 'ng', the shading normal bent from it by up to
// 'bend', viewed from 'wo' (flipped onto ng's side).
SurfacePoint MakeSurface(Vec3f p, Vec3f ng, Vec3f wo, float bend, Rng& rng) {
  SurfacePoint s = test::BentSurface(p, ng, wo, bend, rng);
  s.bsdf = RandomMaterial(rng);
  return s;
}

struct Case {
  const char* name;
  std::vector<AreaLight> lights;
  std::vector<SurfacePoint> points;
};

// Points around the origin, lights anywhere: most lanes see part of the light, some none.
Case RandomCase() {
  Case c{"random", {}, {}};
  Rng rng(1);
  for (int l = 0; l < 12; ++l) {
    const int count = 3 + l % 14;
    c.lights.push_back(RegularLight(UniformSphere(rng) * (0.5f + 3 * rng.Uniform()), UniformSphere(rng),
                                    0.1f + 2 * rng.Uniform(), count, l % 3 == 0, rng.Uniform()));
  }
  for (int i = 0; i < 1003; ++i)
    c.points.push_back(MakeSurface(UniformSphere(rng) * rng.Uniform(), UniformSphere(rng), UniformSphere(rng),
                                   i % 2 ? 0.6f : 0.0f, rng));
  return c;
}

// Points on the plane z = 0 (normal +z); 'light(rng)' the lights, 'wo' the views.
template <typename Wo>
Case PlaneCase(const char* name, std::vector<AreaLight> lights, Wo wo, float bend = 0.3f) {
  Case c{name, std::move(lights), {}};
  Rng rng(7);
  for (int i = 0; i < 517; ++i) {
    const Vec3f p{2 * rng.Uniform() - 1, 2 * rng.Uniform() - 1, 0};
    c.points.push_back(MakeSurface(p, {0, 0, 1}, wo(rng), i % 3 ? bend : 0.0f, rng));
  }
  return c;
}

Vec3f UpperHemisphere(Rng& rng) {
  const Vec3f w = UniformSphere(rng);
  return {w.x, w.y, std::abs(w.z) + 1e-3f};
}

std::vector<Case> Cases() {
  std::vector<Case> cases;
  cases.push_back(RandomCase());
  const Vec3f down{0, 0, -1};
  // Views within a degree of the surface: cos theta_o ~ 1e-3 (the LTC table's last row).
  cases.push_back(PlaneCase("grazing",
                            {RegularLight({0, 0, 2}, down, 1, 4, false),
                             RegularLight({3, 0, 0.3f}, {-1, 0, -0.2f}, 0.5f, 5, false)},
                            [](Rng& rng) {
                              const float phi = TwoPi * rng.Uniform();
                              return Vec3f{std::cos(phi), std::sin(phi), 1e-3f * rng.Uniform()};
                            }));
  // Lights standing on the horizon, half below it, facing the points from the side.
  cases.push_back(PlaneCase("horizon",
                            {RegularLight({2, 0, 0}, {-1, 0, 0}, 1, 4, false, 0.3f),
                             RegularLight({0, -1.5f, 0.05f}, {0, 1, 0.1f}, 0.7f, 16, true),
                             RegularLight({0, 0, 0.5f}, {0, 0, 1}, 3, 6, true)},
                            UpperHemisphere));
  // 1 mm at 10 m and 1 cm at 100 m: solid angles of 1e-8 sr.
  cases.push_back(
      PlaneCase("tiny",
                {RegularLight({0, 0, 10}, down, 1e-3f, 4, false), RegularLight({0.5f, 0, 100}, down, 1e-2f, 3, false)},
                UpperHemisphere));
  // A light far larger than its distance (nearly the whole hemisphere) and one 1 mm above.
  cases.push_back(
      PlaneCase("huge", {RegularLight({0, 0, 1}, down, 1000, 4, false), RegularLight({0, 0, 1e-3f}, down, 50, 8, true)},
                UpperHemisphere));
  // Points behind one-sided lights (nothing), behind two-sided ones, and on the light's plane.
  cases.push_back(
      PlaneCase("behind",
                {RegularLight({0, 0, 1}, {0, 0, 1}, 1, 4, false), RegularLight({0, 0, 1}, {0, 0, 1}, 1, 4, true),
                 RegularLight({0, 0, 0}, {0, 0, 1}, 5, 4, true), RegularLight({0, 0, 0}, {0, 0, -1}, 5, 7, false)},
                UpperHemisphere));
  // Disks, spheres and tubes: overhead, crossing the horizon, tiny and far, standing up, and
  // points inside a sphere or tube.
  cases.push_back(
      PlaneCase("round",
                {AreaLight::Disk({0.3f, 0, 1.5f}, {0.2f, 0, -1}, 0.6f, {3, 2, 1}, false),
                 AreaLight::Disk({0, -1.5f, 0.1f}, {0, 1, 0.2f}, 0.5f, {1, 2, 3}, true),
                 AreaLight::Sphere({0.5f, 0.2f, 1.2f}, 0.4f, {3, 2, 1}),
                 AreaLight::Sphere({-2, 0, 0.1f}, 0.6f, {1, 1, 1}), AreaLight::Sphere({0, 0, 0}, 0.3f, {1, 1, 1}),
                 AreaLight::Sphere({0.5f, 0, 50}, 0.05f, {1, 2, 3}),
                 AreaLight::Tube({-1, 0.3f, 0.8f}, {1, -0.2f, 1.1f}, 0.15f, {2, 2, 1}),
                 AreaLight::Tube({-0.5f, 0, 0.2f}, {-0.5f, 0, 1.5f}, 0.1f, {1, 1, 2}),
                 AreaLight::Tube({-3, -3, 0}, {3, 3, 0}, 0.4f, {1, 1, 1})},
                UpperHemisphere));
  return cases;
}

float Tolerance(float reference) { return AbsoluteTolerance + RelativeTolerance * std::abs(reference); }

TEST(AnalyticSimd, EveryIsaMatchesTheScalarShaderLaneByLane) {
  const std::vector<SimdIsa> isas = SupportedSimdIsas();
  ASSERT_GE(isas.size(), 2u) << "no SIMD kernel runs on this CPU";
  for (const Case& c : Cases()) {
    std::vector<AnalyticShader> shaders;
    for (const SurfacePoint& s : c.points) shaders.emplace_back(s);
    AnalyticPoints points;
    points.Resize(shaders.size());
    for (size_t i = 0; i < shaders.size(); ++i) points.Set(i, shaders[i]);
    points.Pad();
    size_t differ[4] = {}, lit = 0;
    float worst[4] = {};
    for (const AreaLight& light : c.lights) {
      std::vector<AnalyticLightTerms> reference;
      for (const AnalyticShader& shader : shaders) reference.push_back(shader.Shade(light));
      const LightGeometry geometry(light);
      for (SimdIsa isa : isas) {
        if (isa == SimdIsa::Scalar) continue;
        AnalyticTermsSoA out;
        ShadeAnalyticSimd(isa, points, geometry, out);
        ASSERT_GE(out.diffuseIntegral.size(), shaders.size());
        const int slot = int(isa);
        for (size_t i = 0; i < shaders.size(); ++i) {
          const AnalyticLightTerms& r = reference[i];
          const float d = out.diffuseIntegral[i], s = out.specularIntegral[i];
          if (isa == isas[1]) lit += r.diffuseIntegral > 0 || r.specularIntegral > 0;
          differ[slot] += d != r.diffuseIntegral || s != r.specularIntegral;
          worst[slot] = std::max({worst[slot], std::abs(d - r.diffuseIntegral), std::abs(s - r.specularIntegral)});
          ASSERT_NEAR(d, r.diffuseIntegral, Tolerance(r.diffuseIntegral))
              << c.name << " " << SimdIsaName(isa) << " point " << i;
          ASSERT_NEAR(s, r.specularIntegral, Tolerance(r.specularIntegral))
              << c.name << " " << SimdIsaName(isa) << " point " << i;
          const Vec3f L = light.Radiance();
          for (int k = 0; k < 3; ++k) {
            // The specular model (1 - w) I_S / H + w I_D carries both integrals' tolerances.
            const LtcLookup& model = shaders[i].SpecularModel();
            const float specularTolerance =
                model.ltcScale * Tolerance(r.specularIntegral) + model.cosineWeight * Tolerance(r.diffuseIntegral);
            const float bound =
                L[k] * (r.diffuseAlbedo[k] * Tolerance(r.diffuseIntegral) + r.specularAlbedo[k] * specularTolerance);
            ASSERT_NEAR(out.unshadowed[k][i], r.unshadowed[k], bound)
                << c.name << " " << SimdIsaName(isa) << " point " << i;
          }
        }
      }
    }
    for (SimdIsa isa : isas)
      if (isa != SimdIsa::Scalar)
        std::printf(
            "[ figures  ] %-7s %-6s: %5zu of %5zu (point, light) pairs lit, %4zu not bit-identical, largest difference "
            "%.3g\n",
            c.name, SimdIsaName(isa), lit, shaders.size() * c.lights.size(), differ[int(isa)], worst[int(isa)]);
  }
}

// The result of a lane does not depend on the lanes beside it (nor, hence, on the ISA's width
// or on the tile a pixel lands in): one point alone gives what it gives in a batch.
// SetupAnalyticSimd (the per-point set-up, from the G-buffer's fields) against AnalyticShader's
// constructor and AnalyticPoints::Set: the same float operations in the same order, so every
// field is bit-identical, on every ISA. The points: every case above plus normal incidence,
// views below the shading horizon, materials without a specular lobe and extreme roughness.
TEST(AnalyticSimd, SetupMatchesTheScalarShaderBitForBit) {
  std::vector<SurfacePoint> points;
  for (const Case& c : Cases()) points.insert(points.end(), c.points.begin(), c.points.end());
  Rng rng(3);
  for (int i = 0; i < 64; ++i) {
    SurfacePoint s = MakeSurface(UniformSphere(rng), UniformSphere(rng), UniformSphere(rng), 0.4f, rng);
    switch (i % 4) {
      case 0: s.wo = s.shading.z; break;                               // normal incidence
      case 1: s.wo = -s.wo; break;                                     // may be below the horizon
      case 2: s.bsdf.f0 = s.bsdf.f90 = Vec3f{0}; break;                // no specular lobe
      default: s.bsdf.alpha = i % 8 == 3 ? MinGgxAlpha : 1.0f; break;  // roughness at the table's ends
    }
    points.push_back(s);
  }
  const GBuffer g = test::GBufferOf(points);
  const size_t n = points.size();
  AnalyticPoints expected;
  expected.Resize(n);
  for (size_t i = 0; i < n; ++i) expected.Set(i, AnalyticShader(g.Surface(i)));
  SurfacePoints in;
  in.Gather(g, test::AllPixels(g));
  // The edge pass's route (ShadePoints): the same fields straight from the surface points.
  SurfacePoints direct;
  direct.Set(points);
  for (int f = 0; f < SurfacePoints::FieldCount; ++f)
    for (size_t i = 0; i < in.field[f].size(); ++i) ASSERT_EQ(direct.field[f][i], in.field[f][i]) << f << " " << i;
  for (SimdIsa isa : SupportedSimdIsas()) {
    AnalyticPoints out;
    SetupAnalyticSimd(isa, in, out);
    ASSERT_EQ(out.count, n);
    for (int f = 0; f < AnalyticPoints::FieldCount; ++f)
      for (size_t i = 0; i < n; ++i)
        ASSERT_EQ(out.field[f][i], expected.field[f][i]) << SimdIsaName(isa) << " field " << f << " point " << i;
  }
}

TEST(AnalyticSimd, ALaneDoesNotDependOnItsNeighbours) {
  const Case c = RandomCase();
  std::vector<AnalyticShader> shaders;
  for (const SurfacePoint& s : c.points) shaders.emplace_back(s);
  AnalyticPoints all, one;
  all.Resize(shaders.size());
  for (size_t i = 0; i < shaders.size(); ++i) all.Set(i, shaders[i]);
  all.Pad();
  for (SimdIsa isa : SupportedSimdIsas()) {
    if (isa == SimdIsa::Scalar) continue;
    for (const AreaLight& light : c.lights) {
      const LightGeometry geometry(light);
      AnalyticTermsSoA batch, alone;
      ShadeAnalyticSimd(isa, all, geometry, batch);
      for (size_t i = 0; i < shaders.size(); i += 37) {
        one.Resize(1);
        one.Set(0, shaders[i]);
        one.Pad();
        ShadeAnalyticSimd(isa, one, geometry, alone);
        ASSERT_EQ(alone.diffuseIntegral[0], batch.diffuseIntegral[i]) << SimdIsaName(isa) << " point " << i;
        ASSERT_EQ(alone.specularIntegral[0], batch.specularIntegral[i]) << SimdIsaName(isa) << " point " << i;
      }
    }
  }
}

// The lighting pass on the SIMD kernels against the pass on the scalar shader: U within the
// kernels' tolerance, and the estimates (whose sampling probabilities are the integrals)
// nearly everywhere the same; on every SIMD ISA the very same images, bit for bit.
TEST(AnalyticSimd, LightingPassMatchesTheScalarPassOnEveryIsa) {
  const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/two-lights/two_lights.gltf");
  for (ShadowSampling sampling : {ShadowSampling::Paper, ShadowSampling::Conditioned}) {
    LightingOptions options;
    options.spp = 2;
    options.shadowSampling = sampling;
    options.isa = SimdIsa::Scalar;
    const test::LightingRender scalar = test::RenderLightingPass(scene, 64, 48, options);
    std::optional<test::LightingRender> firstSimd;
    for (SimdIsa isa : SupportedSimdIsas()) {
      if (isa == SimdIsa::Scalar) continue;
      options.isa = isa;
      test::LightingRender simd = test::RenderLightingPass(scene, 64, 48, options);
      const float* u = simd.buffers.unshadowed.Data();
      const float* uScalar = scalar.buffers.unshadowed.Data();
      const size_t values = simd.buffers.unshadowed.PixelCount() * 3;
      size_t estimatesDiffer = 0;
      for (size_t i = 0; i < values; ++i) {
        ASSERT_NEAR(u[i], uScalar[i], 1e-4f + 1e-4f * std::abs(uScalar[i])) << SimdIsaName(isa) << " value " << i;
        estimatesDiffer +=
            std::abs(simd.buffers.shadowedEstimate.Data()[i] - scalar.buffers.shadowedEstimate.Data()[i]) >
            1e-4f + 1e-3f * std::abs(scalar.buffers.shadowedEstimate.Data()[i]);
      }
      EXPECT_LE(estimatesDiffer, values / 1000) << SimdIsaName(isa);
      if (!firstSimd) {
        firstSimd = std::move(simd);
        continue;
      }
      for (const auto& [a, b] : {std::pair{&simd.buffers.unshadowed, &firstSimd->buffers.unshadowed},
                                 std::pair{&simd.buffers.unshadowedEstimate, &firstSimd->buffers.unshadowedEstimate},
                                 std::pair{&simd.buffers.shadowedEstimate, &firstSimd->buffers.shadowedEstimate}})
        for (size_t i = 0; i < values; ++i) ASSERT_EQ(a->Data()[i], b->Data()[i]) << SimdIsaName(isa) << " value " << i;
    }
  }
}

// --method analytic: the same U on every ISA, within the kernels' tolerance of the scalar one.
TEST(AnalyticSimd, AnalyticMethodMatchesTheScalarOneOnEveryIsa) {
  const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/two-lights/two_lights.gltf");
  const test::LightingRender r = test::RenderLightingPass(scene, 64, 48, LightingOptions{});
  RenderStats stats;
  const Image scalar = RenderAnalytic(scene, r.gbuffer, stats, SimdIsa::Scalar);
  for (SimdIsa isa : SupportedSimdIsas()) {
    const Image image = RenderAnalytic(scene, r.gbuffer, stats, isa);
    for (size_t i = 0; i < image.PixelCount() * 3; ++i)
      ASSERT_NEAR(image.Data()[i], scalar.Data()[i], 1e-5f + 1e-4f * std::abs(scalar.Data()[i]))
          << SimdIsaName(isa) << " value " << i;
  }
}

TEST(AnalyticSimd, IsaNamesRoundTrip) {
  for (SimdIsa isa : {SimdIsa::Scalar, SimdIsa::Sse4, SimdIsa::Avx2, SimdIsa::Avx512})
    EXPECT_EQ(ParseSimdIsa(SimdIsaName(isa)), isa);
  EXPECT_FALSE(ParseSimdIsa("neon"));
  EXPECT_TRUE(IsSimdIsaSupported(DefaultSimdIsa()));
  EXPECT_EQ(SupportedSimdIsas().front(), SimdIsa::Scalar);
}

}  // namespace
}  // namespace penumbra
