// The SIMD shadow-ray sampling kernel (SampleShadowRaysSimd, rectangular lights, the paper's
// mixture) against the scalar ShadowRayMis::Sample, lane by lane, on every instruction set this
// build has kernels for and this CPU runs: random points and rectangles, and adversarial ones
// (grazing views, rectangles crossing the horizon, tiny ones of 1e-8 sr and ones just above
// the area-sampling threshold, huge ones, points behind and beside the light, grazing
// rectangles seen edge-on, rough and near-mirror GGX, pure Lambert).
//
// Stated tolerance (docs/simd.md): the same outcome (a sample that reaches the light, or none)
// in all but DisagreeFraction of the lanes (a lobe direction through the rectangle's very edge,
// a strategy number on a probability's rounding); where both reach the light, the direction
// within DirectionTolerance radians, the pdf and the value f L cos / q within
// RelativeTolerance, the distance within RelativeTolerance. The test prints the largest
// differences it saw. Every ISA gives the same bits.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "penumbra/math/constants.h"
#include "penumbra/math/rng.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/sampling_simd.h"
#include "penumbra/render/shadow_ray_mis.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/simd_isa.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

constexpr double DirectionTolerance = 2e-4;  // radians
constexpr double DistanceTolerance = 1e-3;   // relative
constexpr double PdfTolerance = 5e-3;        // relative, against the scalar pdf of the scalar direction
constexpr double SameDirectionTolerance =
    1e-4;  // relative: pdf and f L cos / q against the scalar ones at the same direction
constexpr double DisagreeFraction = 2e-3;  // lanes whose outcome differs

using test::UniformSphere;

// A rectangle of half sizes (a, b) about 'center', emitting along 'normal'.
AreaLight Rectangle(Vec3f center, Vec3f normal, float a, float b, bool twoSided = false, float rotation = 0) {
  const Frame f = Frame::FromZ(Normalize(normal));
  const Vec3f x = f.x * std::cos(rotation) + f.y * std::sin(rotation), y = Cross(f.z, x);
  return AreaLight({center - x * a - y * b, center + x * a - y * b, center + x * a + y * b, center - x * a + y * b},
                   Vec3f{3, 2, 1}, twoSided);
}

BsdfParams Material(Rng& rng, int kind) {
  const float roughness = 0.02f + 0.98f * rng.Uniform();
  switch (kind % 5) {
    case 0: return BsdfParams::FromMetallicRoughness(Vec3f(0.8f, 0.5f, 0.3f), 0, 1, /*specular=*/0);  // Lambert
    case 1: return BsdfParams::FromMetallicRoughness(Vec3f(0.9f, 0.7f, 0.5f), 1, roughness);
    case 2: return BsdfParams::FromMetallicRoughness(Vec3f(0.9f, 0.7f, 0.5f), 1, 0.02f);  // near-mirror
    case 3: return BsdfParams::FromMetallicRoughness(Vec3f(0.5f, 0.3f, 0.2f), 0, 1);      // rough dielectric
    default: return BsdfParams::FromMetallicRoughness(Vec3f(0.5f, 0.3f, 0.2f), 0, roughness);
  }
}

SurfacePoint MakeSurface(Vec3f p, Vec3f ng, Vec3f wo, float bend, Rng& rng, int kind) {
  SurfacePoint s = test::BentSurface(p, ng, wo, bend, rng);
  s.bsdf = Material(rng, kind);
  return s;
}

struct Case {
  std::string name;
  std::vector<AreaLight> lights;
  std::vector<SurfacePoint> points;
};

Vec3f UpperHemisphere(Rng& rng) {
  const Vec3f w = UniformSphere(rng);
  return {w.x, w.y, std::abs(w.z) + 1e-3f};
}

template <typename Wo>
Case PlaneCase(const char* name, std::vector<AreaLight> lights, Wo wo, float extent = 1) {
  Case c{name, std::move(lights), {}};
  Rng rng(7);
  for (int i = 0; i < 701; ++i) {
    const Vec3f p{extent * (2 * rng.Uniform() - 1), extent * (2 * rng.Uniform() - 1), 0};
    c.points.push_back(MakeSurface(p, {0, 0, 1}, wo(rng), i % 3 ? 0.3f : 0.0f, rng, i));
  }
  return c;
}

Case RandomCase() {
  Case c{"random", {}, {}};
  Rng rng(1);
  for (int l = 0; l < 10; ++l)
    c.lights.push_back(Rectangle(UniformSphere(rng) * (0.5f + 3 * rng.Uniform()), UniformSphere(rng),
                                 0.05f + rng.Uniform(), 0.05f + rng.Uniform(), l % 3 == 0, rng.Uniform()));
  for (int i = 0; i < 1003; ++i)
    c.points.push_back(MakeSurface(UniformSphere(rng) * rng.Uniform(), UniformSphere(rng), UniformSphere(rng),
                                   i % 2 ? 0.6f : 0.0f, rng, i));
  return c;
}

std::vector<Case> Cases() {
  std::vector<Case> cases;
  cases.push_back(RandomCase());
  const Vec3f down{0, 0, -1};
  cases.push_back(PlaneCase("grazing-view",
                            {Rectangle({0, 0, 2}, down, 1, 0.5f), Rectangle({3, 0, 0.3f}, {-1, 0, -0.2f}, 0.5f, 0.3f)},
                            [](Rng& rng) {
                              const float phi = TwoPi * rng.Uniform();
                              return Vec3f{std::cos(phi), std::sin(phi), 1e-3f * rng.Uniform()};
                            }));
  cases.push_back(PlaneCase("horizon",
                            {Rectangle({2, 0, 0}, {-1, 0, 0}, 1, 1, false, 0.3f),
                             Rectangle({0, -1.5f, 0.05f}, {0, 1, 0.1f}, 0.7f, 0.4f, true),
                             Rectangle({0, 0, 0.5f}, {0, 0, 1}, 3, 2, true)},
                            UpperHemisphere));
  // 1e-8 sr (area sampling), and 1.2e-3 to 1e-2 sr (the float spherical rectangle's hardest range).
  cases.push_back(PlaneCase("tiny",
                            {Rectangle({0, 0, 10}, down, 5e-4f, 5e-4f), Rectangle({0.5f, 0, 100}, down, 5e-3f, 5e-3f)},
                            UpperHemisphere));
  cases.push_back(PlaneCase("small",
                            {Rectangle({0, 0, 1}, down, 0.018f, 0.018f), Rectangle({0.3f, 0, 1}, down, 0.03f, 0.02f),
                             Rectangle({0, 0, 1}, down, 0.05f, 0.05f), Rectangle({3, 0, 0.5f}, {-1, 0, 0}, 0.1f, 0.1f)},
                            UpperHemisphere));
  cases.push_back(PlaneCase("huge",
                            {Rectangle({0, 0, 1}, down, 1000, 1000), Rectangle({0, 0, 1e-3f}, down, 50, 30, true)},
                            UpperHemisphere));
  cases.push_back(PlaneCase("behind",
                            {Rectangle({0, 0, 1}, {0, 0, 1}, 1, 1), Rectangle({0, 0, 1}, {0, 0, 1}, 1, 1, true),
                             Rectangle({0, 0, 0}, {0, 0, 1}, 5, 5, true), Rectangle({0, 0, 0}, {0, 0, -1}, 5, 3)},
                            UpperHemisphere));
  // Rectangles seen edge-on: the points lie 1e-3 to 1e-2 above the light's plane, beside it.
  cases.push_back(PlaneCase("edge-on",
                            {Rectangle({0, 0, 0.003f}, {0, 0, -1}, 0.3f, 0.3f, true),
                             Rectangle({0, 0, -0.01f}, {0, 0, 1}, 0.5f, 0.2f, true),
                             Rectangle({3, 0, 0.5f}, {0, 0, -1}, 0.4f, 0.4f, true)},
                            UpperHemisphere, 2.0f));
  // Spheres: overhead, near (the point within 1.01 radii), crossing the horizon, far and tiny.
  cases.push_back(
      PlaneCase("spheres",
                {AreaLight::Sphere({0, 0, 1.5f}, 0.4f, {4, 3, 2}), AreaLight::Sphere({0.2f, 0, 0.3f}, 0.29f, Vec3f{1}),
                 AreaLight::Sphere({2, 0.5f, 0.1f}, 0.5f, Vec3f{2}), AreaLight::Sphere({1, 2, 40}, 0.5f, Vec3f{3}),
                 AreaLight::Sphere({0, 0, 10}, 1e-3f, Vec3f{5})},
                UpperHemisphere));
  // Disks: facing down, tilted and two-sided (seen from behind too), edge-on beside the points, tiny.
  cases.push_back(PlaneCase("disks",
                            {AreaLight::Disk({0, 0, 1.2f}, {0, 0.2f, -1}, 0.5f, {4, 3, 2}, false),
                             AreaLight::Disk({0.5f, 0, 0.4f}, {1, 0, 1}, 0.3f, Vec3f{2}, true),
                             AreaLight::Disk({3, 0, 0.01f}, {0, 0, -1}, 0.4f, Vec3f{1}, true),
                             AreaLight::Disk({0, 0, 10}, {0, 0, -1}, 1e-3f, Vec3f{5}, false)},
                            UpperHemisphere));
  // Tubes: across overhead, end-on, near (0.02 above its surface), crossing the horizon, thin and far.
  cases.push_back(PlaneCase("tubes",
                            {AreaLight::Tube({-0.6f, 0, 1}, {0.6f, 0.2f, 1.1f}, 0.1f, {4, 3, 2}),
                             AreaLight::Tube({0, 0, 0.8f}, {0, 0, 2}, 0.15f, Vec3f{2}),
                             AreaLight::Tube({-1, 0.3f, 0.12f}, {1, 0.3f, 0.12f}, 0.1f, Vec3f{3}),
                             AreaLight::Tube({2, -1, 0}, {2, 1, 0.3f}, 0.2f, Vec3f{1}),
                             AreaLight::Tube({-3, 5, 8}, {3, 5, 8}, 2e-3f, Vec3f{5})},
                            UpperHemisphere));
  // Textured rectangles: a bright window in a dark, partly black panel, overhead, crossing the
  // horizon (two-sided), small enough for area sampling, and grazing.
  auto textured = [](AreaLight light) {
    std::vector<Vec3f> texels;
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 10; ++x)
        texels.push_back(x < 2 ? Vec3f{0} : x > 6 && y < 2 ? Vec3f{6, 5, 4} : Vec3f{0.1f, 0.2f, 0.3f});
    light.SetTexture(std::make_shared<const LightTexture>(10, 6, std::move(texels)));
    return light;
  };
  cases.push_back(PlaneCase("textured",
                            {textured(Rectangle({0, 0, 1.5f}, down, 0.8f, 0.5f)),
                             textured(Rectangle({1.5f, 0, 0.2f}, {-1, 0, 0.1f}, 0.6f, 0.4f, true, 0.4f)),
                             textured(Rectangle({0, 0, 10}, down, 5e-3f, 5e-3f)),
                             textured(Rectangle({3, 0, 0.3f}, {-1, 0, -0.2f}, 0.5f, 0.3f))},
                            UpperHemisphere));
  return cases;
}

double Angle(Vec3f a, Vec3f b) {
  const Vec3f c = Cross(a, b);
  return std::atan2(double(Length(c)), double(Dot(a, b)));
}
double RelativeDifference(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-30); }

// A tube's density by area of the point p + distance wi on it, in solid angle: d^2 / (A cos), the
// normal from the segment's nearest point. The point rebuilt in float from p, wi and the distance
// is off by about 1.2e-7 (|p| + distance), which moves cos by that over the radius: NaN where
// that would move the density by more than 1e-5 (a thin or far tube seen near its silhouette,
// where the density diverges; the kernel takes the sampled normal itself).
float TubeAreaPdf(const AreaLight& tube, Vec3f p, Vec3f wi, float distance) {
  const Vec3f x = p + wi * distance, axis = tube.End(1) - tube.End(0);
  const float along = Clamp(Dot(x - tube.End(0), axis) / LengthSquared(axis), 0, 1);
  const Vec3f radial = x - (tube.End(0) + axis * along);
  const float cosLight = std::abs(Dot(radial, wi)) / Length(radial);
  const float rebuilt = 1.2e-7f * (Length(p) + distance) / (tube.Radius() * cosLight);
  return rebuilt > 1e-5f ? NAN : distance * distance / (tube.Area() * cosLight);
}

// Whether 'point' lies within 1e-3 texel of an edge between a textured rectangle's texels.
bool NearTexelEdge(const AreaLight& light, Vec3f point) {
  if (!light.Texture()) return false;
  const Vec2f uv = light.UvAt(point);
  auto near = [](float x) { return std::abs(x - std::round(x)) < 1e-3f; };
  return near(uv.x * float(light.Texture()->Width())) || near(uv.y * float(light.Texture()->Height()));
}

struct Inputs {
  std::vector<AnalyticShader> shaders;
  std::vector<Vec3f> woLocal;
  SamplingPoints points;
};
Inputs MakeInputs(const Case& c) {
  Inputs in;
  in.points.Resize(c.points.size());
  for (size_t i = 0; i < c.points.size(); ++i) {
    const SurfacePoint& s = c.points[i];
    in.shaders.emplace_back(s);
    in.woLocal.push_back(s.shading.ToLocal(s.wo));
    in.points.Set(i, s, in.woLocal.back(), in.shaders.back().DiffuseAlbedo(), in.shaders.back().SpecularAlbedo());
  }
  in.points.Pad();
  return in;
}

struct Worst {
  double direction = 0, pdf = 0, value = 0, distance = 0;
  double pdfSame = 0, valueSame = 0;
  size_t compared = 0, disagree = 0, edge = 0;
  std::string directionAt, pdfAt, valueAt, distanceAt, pdfSameAt, valueSameAt;
};

TEST(SamplingSimd, EveryIsaMatchesTheScalarMixtureLaneByLane) {
  const std::vector<SimdIsa> isas = SupportedSimdIsas();
  ASSERT_GE(isas.size(), 2u) << "no SIMD kernel runs on this CPU";
  for (const Case& c : Cases()) {
    const Inputs in = MakeInputs(c);
    const size_t n = c.points.size(), padded = PaddedSimdCount(n);
    Worst worst;
    for (size_t l = 0; l < c.lights.size(); ++l) {
      const AreaLight& light = c.lights[l];
      ASSERT_TRUE(SimdSamplingSupports(light));
      std::vector<AnalyticLightTerms> terms;
      std::vector<float> iD(padded), iS(padded);
      for (size_t i = 0; i < n; ++i) {
        terms.push_back(in.shaders[i].Shade(light));
        iD[i] = terms[i].diffuseIntegral;
        iS[i] = terms[i].specularIntegral;
      }
      const SamplingLight geometry(light);
      Rng rng(100 + l);
      for (int sample = 0; sample < 24; ++sample) {
        SamplingNumbers numbers;
        numbers.Resize(padded);
        for (size_t i = 0; i < padded; ++i) {
          numbers.strategy[i] = rng.Uniform();
          numbers.u0[i] = rng.Uniform();
          numbers.u1[i] = rng.Uniform();
        }
        std::optional<SamplingResults> first;
        for (SimdIsa isa : isas) {
          if (isa == SimdIsa::Scalar) continue;
          SamplingSetup setup;
          SamplingResults out;
          SetupSamplingSimd(isa, in.points, geometry, iD.data(), iS.data(), setup);
          SampleShadowRaysSimd(isa, in.points, geometry, setup, numbers, out);
          if (first) {
            for (auto [a, b] :
                 {std::pair{&out.hit, &first->hit}, std::pair{&out.wx, &first->wx}, std::pair{&out.pdf, &first->pdf},
                  std::pair{&out.valueR, &first->valueR}, std::pair{&out.distance, &first->distance}})
              ASSERT_EQ(0, std::memcmp(a->data(), b->data(), n * sizeof(float))) << c.name << " " << SimdIsaName(isa);
            continue;
          }
          for (size_t i = 0; i < n; ++i) {
            if (!(MaxComponent(terms[i].unshadowed) > 0)) continue;
            const SurfacePoint& s = c.points[i];
            const LightFromPoint view(light, s.position);
            const Bsdf bsdf(s.bsdf);
            const ShadowRayMis mis(s, bsdf, in.woLocal[i], light, view, terms[i]);
            ASSERT_NEAR(setup[SamplingSetup::LobeProbability][i], mis.LobeProbability(), 1e-6f)
                << c.name << " point " << i;
            const auto r = mis.Sample(numbers.strategy[i], {numbers.u0[i], numbers.u1[i]});
            const bool scalarHit = r && r->hitsLight, simdHit = out.hit[i] > 0;
            ++worst.compared;
            if (scalarHit != simdHit) {
              ++worst.disagree;
              continue;
            }
            if (!scalarHit) continue;
            const Vec3f wi{out.wx[i], out.wy[i], out.wz[i]};
            const Vec3f value{out.valueR[i], out.valueG[i], out.valueB[i]};
            const double angle = Angle(wi, r->wi), pdf = RelativeDifference(out.pdf[i], r->pdf);
            const double v = RelativeDifference(Luminance(value), Luminance(r->value));
            const double dist = RelativeDifference(out.distance[i], r->distance);
            auto note = [&](double& w, double e, std::string& where) {
              if (e <= w) return;
              w = e;
              char text[256];
              std::snprintf(
                  text, sizeof text,
                  "light %zu point %zu (%s sample, solid angle %.3g): pdf %.7g vs %.7g, wi (%g %g %g) vs (%g %g %g)", l,
                  i, numbers.strategy[i] < setup[SamplingSetup::LobeProbability][i] ? "lobe" : "light",
                  setup[SamplingSetup::SolidAngle][i], out.pdf[i], r->pdf, wi.x, wi.y, wi.z, r->wi.x, r->wi.y, r->wi.z);
              where = text;
            };
            // The scalar density and value at the kernel's own direction.
            const Vec3f wl = s.shading.ToLocal(wi);
            const bool lightSample = numbers.strategy[i] >= mis.LobeProbability();
            // The light's density of the kernel's own sample: by area (dist^2 / (A cos)) or 1 / S;
            // a tube's by area with its surface normal at the kernel's point (re-intersecting
            // would move the point where the density diverges, at the silhouette).
            const float perArea =
                out.distance[i] * out.distance[i] / (light.Area() * std::abs(Dot(light.Normal(), wi)));
            float qLight = light.Shape() == LightShape::Tube ? TubeAreaPdf(light, s.position, wi, out.distance[i])
                           : setup[SamplingSetup::AreaSampling][i] > 0 ? perArea
                                                                       : 1 / view.SolidAngle();
            // A textured rectangle's mixture (AreaLight::TexturedPDF) at the kernel's point.
            const Vec3f point = s.position + wi * out.distance[i];
            if (light.Texture()) qLight = 0.5f * qLight + 0.5f * light.Texture()->Pdf(light.UvAt(point)) * perArea;
            const float lobeP = mis.LobeProbability();
            const float qAt = lightSample ? (1 - lobeP) * qLight + lobeP * mis.LobePDF(wl) : mis.PDF(wi);
            const double pdfSame = RelativeDifference(out.pdf[i], qAt);
            const Vec3f valueAt = bsdf.Eval(in.woLocal[i], wl) * light.EmittedFrom(point, wi) * (wl.z / qAt);
            const double valueSame = RelativeDifference(Luminance(value), Luminance(valueAt));
            if (std::isfinite(qLight)) {
              note(worst.pdfSame, pdfSame, worst.pdfSameAt);
              note(worst.valueSame, valueSame, worst.valueSameAt);
            }
            note(worst.direction, angle, worst.directionAt);
            // A textured rectangle's density is piecewise constant over its texels: where the
            // kernel's point and the scalar's (1e-6 apart) straddle a texel's edge, they differ by
            // the jump.
            if (!NearTexelEdge(light, point)) {
              note(worst.pdf, pdf, worst.pdfAt);
              note(worst.value, v, worst.valueAt);
            }
            note(worst.distance, dist, worst.distanceAt);
          }
          first = std::move(out);
        }
      }
    }
    std::printf(
        "[ figures  ] %-12s: %6zu samples, %3zu outcomes differ, %3zu on an edge; largest differences: direction %.2g "
        "rad, "
        "distance %.2g, pdf %.2g, value %.2g (relative); at the kernel's direction: pdf %.2g, value %.2g\n",
        c.name.c_str(), worst.compared, worst.disagree, worst.edge, worst.direction, worst.distance, worst.pdf,
        worst.value, worst.pdfSame, worst.valueSame);
    EXPECT_LE(double(worst.disagree), DisagreeFraction * double(worst.compared)) << c.name;
    EXPECT_LE(worst.direction, DirectionTolerance) << c.name << " " << worst.directionAt;
    EXPECT_LE(worst.pdf, PdfTolerance) << c.name << " " << worst.pdfAt;
    EXPECT_LE(worst.distance, DistanceTolerance) << c.name << " " << worst.distanceAt;
    EXPECT_LE(worst.pdfSame, SameDirectionTolerance) << c.name << " " << worst.pdfSameAt;
    EXPECT_LE(worst.valueSame, SameDirectionTolerance) << c.name << " " << worst.valueSameAt;
  }
}

// A lane's result does not depend on the lanes beside it: one point alone gives the same bits.
// SetSamplingPointsSimd (from the G-buffer's fields) against SamplingPoints::Set: bit-identical
// on every ISA, on every case's points plus normal incidence and views below the horizon.
TEST(SamplingSimd, PointSetupMatchesTheScalarSetBitForBit) {
  std::vector<SurfacePoint> points;
  for (const Case& c : Cases()) points.insert(points.end(), c.points.begin(), c.points.end());
  Rng rng(5);
  for (int i = 0; i < 32; ++i) {
    SurfacePoint s = MakeSurface(UniformSphere(rng), UniformSphere(rng), UniformSphere(rng), 0.4f, rng, i % 3);
    if (i % 2) s.wo = s.shading.z;
    else s.wo = -s.wo;
    points.push_back(s);
  }
  const GBuffer g = test::GBufferOf(points);
  const size_t n = points.size();
  SamplingPoints expected;
  expected.Resize(n);
  SurfacePoints in;
  in.Gather(g, test::AllPixels(g));
  for (size_t i = 0; i < n; ++i) {
    const SurfacePoint s = g.Surface(i);
    const AnalyticShader shader(s);
    expected.Set(i, s, s.shading.ToLocal(s.wo), shader.DiffuseAlbedo(), shader.SpecularAlbedo());
  }
  for (SimdIsa isa : SupportedSimdIsas()) {
    AnalyticPoints analytic;
    SetupAnalyticSimd(isa, in, analytic);
    SamplingPoints out;
    SetSamplingPointsSimd(isa, in, analytic, out);
    for (int f = 0; f < SamplingPoints::FieldCount; ++f)
      for (size_t i = 0; i < n; ++i)
        ASSERT_EQ(out.field[f][i], expected.field[f][i]) << SimdIsaName(isa) << " field " << f << " point " << i;
  }
}

TEST(SamplingSimd, ALaneDoesNotDependOnItsNeighbours) {
  const Case c = RandomCase();
  const Inputs all = MakeInputs(c);
  const size_t n = c.points.size(), padded = PaddedSimdCount(n);
  for (SimdIsa isa : SupportedSimdIsas()) {
    if (isa == SimdIsa::Scalar) continue;
    for (const AreaLight& light : c.lights) {
      const SamplingLight geometry(light);
      std::vector<float> iD(padded), iS(padded);
      for (size_t i = 0; i < n; ++i) {
        const AnalyticLightTerms t = all.shaders[i].Shade(light);
        iD[i] = t.diffuseIntegral;
        iS[i] = t.specularIntegral;
      }
      SamplingNumbers numbers;
      numbers.Resize(padded);
      Rng rng(5);
      for (size_t i = 0; i < padded; ++i) {
        numbers.strategy[i] = rng.Uniform();
        numbers.u0[i] = rng.Uniform();
        numbers.u1[i] = rng.Uniform();
      }
      SamplingSetup setup;
      SamplingResults batch;
      SetupSamplingSimd(isa, all.points, geometry, iD.data(), iS.data(), setup);
      SampleShadowRaysSimd(isa, all.points, geometry, setup, numbers, batch);
      for (size_t i = 0; i < n; i += 37) {
        SamplingPoints one;
        one.Resize(1);
        one.Set(0, c.points[i], all.woLocal[i], all.shaders[i].DiffuseAlbedo(), all.shaders[i].SpecularAlbedo());
        one.Pad();
        std::vector<float> d1(MaxSimdLanes, iD[i]), s1(MaxSimdLanes, iS[i]);
        SamplingNumbers u;
        u.Resize(MaxSimdLanes);
        std::fill(u.strategy.begin(), u.strategy.end(), numbers.strategy[i]);
        std::fill(u.u0.begin(), u.u0.end(), numbers.u0[i]);
        std::fill(u.u1.begin(), u.u1.end(), numbers.u1[i]);
        SamplingSetup setupOne;
        SamplingResults alone;
        SetupSamplingSimd(isa, one, geometry, d1.data(), s1.data(), setupOne);
        SampleShadowRaysSimd(isa, one, geometry, setupOne, u, alone);
        ASSERT_EQ(alone.hit[0], batch.hit[i]) << SimdIsaName(isa) << " point " << i;
        if (batch.hit[i] > 0) {
          ASSERT_EQ(alone.wx[0], batch.wx[i]) << SimdIsaName(isa) << " point " << i;
          ASSERT_EQ(alone.pdf[0], batch.pdf[i]) << SimdIsaName(isa) << " point " << i;
          ASSERT_EQ(alone.valueG[0], batch.valueG[i]) << SimdIsaName(isa) << " point " << i;
        }
      }
    }
  }
}

double Mean(const Image& image) {
  double sum = 0;
  for (size_t i = 0; i < image.PixelCount() * 3; ++i) sum += image.Data()[i];
  return sum / double(image.PixelCount() * 3);
}

// A ratio frame on the SIMD sampling against the scalar one (PENUMBRA_ISA=scalar): U_N and S_N
// per image within a tight bound (the samples are the same numbers through float instead of
// double, so the means agree far closer than the noise), and every SIMD ISA renders the same bits.
TEST(SamplingSimd, RatioFrameMatchesTheScalarPathOnEveryIsa) {
  // (round_lights: a sphere on the SIMD sampling, a textured quad, a disk and a tube beside it on
  // the scalar path.)
  for (const char* file : {"/scenes/glossy/glossy.gltf", "/scenes/many-lights/many_lights.gltf",
                           "/scenes/round-lights/round_lights.json"}) {
    const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + file);
    LightingOptions options;
    options.spp = 4;
    options.isa = SimdIsa::Scalar;
    const test::LightingRender scalar = test::RenderLightingPass(scene, 96, 64, options);
    const double un = Mean(scalar.buffers.unshadowedEstimate), sn = Mean(scalar.buffers.shadowedEstimate);
    ASSERT_GT(un, 0);
    std::optional<test::LightingRender> first;
    for (SimdIsa isa : SupportedSimdIsas()) {
      if (isa == SimdIsa::Scalar) continue;
      options.isa = isa;
      test::LightingRender simd = test::RenderLightingPass(scene, 96, 64, options);
      const double simdUn = Mean(simd.buffers.unshadowedEstimate), simdSn = Mean(simd.buffers.shadowedEstimate);
      std::printf("[ figures  ] %s %s: mean U_N %.6g vs scalar %.6g, S_N %.6g vs %.6g\n", file, SimdIsaName(isa),
                  simdUn, un, simdSn, sn);
      EXPECT_NEAR(simdUn, un, 2e-3 * un) << file << " " << SimdIsaName(isa);
      EXPECT_NEAR(simdSn, sn, 2e-3 * un) << file << " " << SimdIsaName(isa);
      // The kernel ran: float and double round differently somewhere in the image.
      EXPECT_NE(0, std::memcmp(simd.buffers.unshadowedEstimate.Data(), scalar.buffers.unshadowedEstimate.Data(),
                               simd.buffers.unshadowedEstimate.PixelCount() * 3 * sizeof(float)))
          << file << " " << SimdIsaName(isa);
      if (!first) {
        first = std::move(simd);
        continue;
      }
      const size_t values = simd.buffers.unshadowedEstimate.PixelCount() * 3;
      for (size_t i = 0; i < values; ++i) {
        ASSERT_EQ(simd.buffers.unshadowedEstimate.Data()[i], first->buffers.unshadowedEstimate.Data()[i])
            << SimdIsaName(isa);
        ASSERT_EQ(simd.buffers.shadowedEstimate.Data()[i], first->buffers.shadowedEstimate.Data()[i])
            << SimdIsaName(isa);
      }
    }
  }
}

// The shadow rays' origins and ends are ShadowRay's, bit for bit, on every ISA: positions near
// the origin (the float offset), at the switch (|p| = 1/32) and far from it (the ulp offset),
// negative and positive, normals on either side of the sample direction.
TEST(SamplingSimd, ShadowRayEndsAreShadowRaysOnEveryIsa) {
  Rng rng(11);
  const size_t n = 1001;  // not a multiple of any vector width
  SurfacePoints points;
  points.count = n;
  for (auto& f : points.field) f.assign(PaddedSimdCount(n), 0.0f);
  SamplingResults samples;
  samples.Resize(PaddedSimdCount(n));
  const float scales[] = {
      1e-3f, 1.0f / 32, std::nextafter(1.0f / 32, 0.0f), std::nextafter(1.0f / 32, 1.0f), 0.5f, 7.0f, 1e4f, 3e7f};
  std::vector<Vec3f> p(n), ng(n), w(n);
  for (size_t k = 0; k < n; ++k) {
    for (int c = 0; c < 3; ++c) {
      const float scale = scales[size_t(rng.Uniform() * 8) % 8];
      p[k][c] = (rng.Uniform() < 0.5f ? -1 : 1) * scale * (rng.Uniform() < 0.3f ? 1.0f : rng.Uniform());
    }
    ng[k] = test::UniformSphere(rng);
    w[k] = test::UniformSphere(rng);
    const float distance = rng.Uniform() < 0.1f ? 0.0f : std::exp(20 * rng.Uniform() - 10);
    points.field[SurfacePoints::Px][k] = p[k].x, points.field[SurfacePoints::Py][k] = p[k].y;
    points.field[SurfacePoints::Pz][k] = p[k].z;
    points.field[SurfacePoints::Ngx][k] = ng[k].x, points.field[SurfacePoints::Ngy][k] = ng[k].y;
    points.field[SurfacePoints::Ngz][k] = ng[k].z;
    samples.wx[k] = w[k].x, samples.wy[k] = w[k].y, samples.wz[k] = w[k].z, samples.distance[k] = distance;
  }
  for (SimdIsa isa : SupportedSimdIsas()) {
    ShadowRayEnds ends;
    ShadowRayEndsSimd(isa, points, samples, ends);
    for (size_t k = 0; k < n; ++k) {
      const Ray ray = ShadowRay(p[k], ng[k], w[k], samples.distance[k]);
      const float got[4] = {ends.ox[k], ends.oy[k], ends.oz[k], ends.tfar[k]};
      const float want[4] = {ray.origin.x, ray.origin.y, ray.origin.z, ray.tfar};
      ASSERT_EQ(std::memcmp(got, want, sizeof(got)), 0)
          << SimdIsaName(isa) << " point " << k << ": " << got[0] << " " << got[1] << " " << got[2] << " " << got[3]
          << " against " << want[0] << " " << want[1] << " " << want[2] << " " << want[3];
    }
  }
}

}  // namespace
}  // namespace penumbra
