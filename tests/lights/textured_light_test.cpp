// Textured rectangle lights: the texture's bilinear radiance, its cell means and its sampling
// density (chi-square against the pdf, the pdf's integral), and the light's mixture of the
// rectangle's own strategy and the texture's (samples on the light with the radiance there,
// consistent pdfs, chi-square, pdf integral).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "../math/chi2.h"
#include "penumbra/lights/area_light.h"
#include "penumbra/math/rng.h"

namespace penumbra {
namespace {

// 12 x 7 texels: a dark background, a bright window at the top right, a coloured stripe and one
// black column (whose pdf is zero where the bilinear radiance is zero).
std::shared_ptr<const LightTexture> WindowTexture() {
  std::vector<Vec3f> texels;
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 12; ++x) {
      Vec3f c{0.05f, 0.04f, 0.03f};
      if (x >= 8 && y <= 2) c = {5, 4.5f, 4};
      if (y == 5) c = {0.2f, 0.9f, 1.5f};
      if (x <= 1) c = Vec3f{0};
      texels.push_back(c);
    }
  return std::make_shared<const LightTexture>(12, 7, std::move(texels));
}

TEST(LightTexture, RejectsBadImages) {
  EXPECT_THROW(LightTexture(0, 0, {}), std::invalid_argument);
  EXPECT_THROW(LightTexture(2, 2, {Vec3f{1}}), std::invalid_argument);  // too few texels
  EXPECT_THROW(LightTexture(1, 2, {Vec3f{1}, Vec3f{0, -1, 0}}), std::invalid_argument);
  EXPECT_THROW(LightTexture(2, 1, {Vec3f{NAN, 0, 0}, Vec3f{1}}), std::invalid_argument);
}

// The image's bottom-left pixel is at (u, v) = (0, 0); texel centres return the texel.
TEST(LightTexture, OrientationAndBilinearRadiance) {
  // Top left red, top right green, bottom left blue, bottom right white.
  const LightTexture t(2, 2, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}});
  EXPECT_EQ(t.Radiance({0.25f, 0.25f}).z, 1);  // bottom left
  EXPECT_EQ(t.Radiance({0.25f, 0.75f}).x, 1);  // top left
  EXPECT_EQ(t.Radiance({0.75f, 0.75f}).y, 1);  // top right
  EXPECT_NEAR(t.Radiance({0.5f, 0.5f}).x, 0.5f, 1e-6f);
  EXPECT_EQ(t.Radiance({0.0f, 0.0f}).z, 1);  // clamped at the edges
}

// The bilinear radiance integrates to the texels' mean, and the cells' means average to it.
TEST(LightTexture, MeansAreTheRadiancesIntegrals) {
  const auto t = WindowTexture();
  const int n = 600;
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) sum += t->Radiance({(i + 0.5f) / n, (j + 0.5f) / n}).x;
  EXPECT_NEAR(sum / (double(n) * n), t->Mean().x, 2e-3 * t->Mean().x);
  double cells = 0;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const double mean = t->CellMean(i, j).x;
      cells += mean / 9;
      // Against a Riemann sum of 300 x 300 points over the cell.
      double riemann = 0;
      for (int b = 0; b < 300; ++b)
        for (int a = 0; a < 300; ++a)
          riemann += t->Radiance({(i + (a + 0.5f) / 300) / 3, (j + (b + 0.5f) / 300) / 3}).x;
      riemann /= 300.0 * 300.0;
      EXPECT_NEAR(mean, riemann, 1e-4 * t->Mean().x + 1e-3 * riemann) << i << " " << j;
    }
  EXPECT_NEAR(cells, t->Mean().x, 1e-5 * t->Mean().x);
}

// The density over the square: the samples' histogram over the texels against Pdf (chi-square),
// Sample's pdf equals Pdf, and Pdf integrates to 1.
TEST(LightTexture, SamplerMatchesItsDensity) {
  const auto t = WindowTexture();
  const int w = t->Width(), h = t->Height(), n = 200000;
  std::vector<double> counts(size_t(w * h), 0);
  Rng rng(7);
  for (int i = 0; i < n; ++i) {
    float pdf;
    const Vec2f uv = t->Sample({rng.Uniform(), rng.Uniform()}, pdf);
    ASSERT_TRUE(uv.x >= 0 && uv.x <= 1 && uv.y >= 0 && uv.y <= 1);
    ASSERT_GT(pdf, 0);
    ASSERT_EQ(pdf, t->Pdf(uv));
    const int x = std::min(int(uv.x * w), w - 1), y = std::min(int((1 - uv.y) * h), h - 1);
    counts[size_t(y * w + x)] += 1;
  }
  double chi2 = 0, integral = 0;
  int dof = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double p = t->Pdf({(x + 0.5f) / w, 1 - (y + 0.5f) / h}) / (w * h);
      integral += p;
      const double expected = p * n, observed = counts[size_t(y * w + x)];
      if (expected == 0) {
        EXPECT_EQ(observed, 0) << x << " " << y;
        continue;
      }
      chi2 += (observed - expected) * (observed - expected) / expected;
      ++dof;
    }
  EXPECT_NEAR(integral, 1, 1e-5);
  EXPECT_GT(test::Chi2PValue(chi2, dof), 1e-3) << "chi2 " << chi2 << " dof " << dof;
  // Zero density only where the 3x3 neighbourhood is black: the black column's left texels.
  for (int y = 0; y < h; ++y) {
    EXPECT_EQ(t->Pdf({0.5f / w, 1 - (y + 0.5f) / h}), 0);
    EXPECT_GT(t->Pdf({1.5f / w, 1 - (y + 0.5f) / h}), 0);
  }
}

// ---- The light ----

const Vec3f kScale{2, 3, 4};

AreaLight TexturedRectangle(bool twoSided = false) {
  const Vec3f corner{-0.6f, 1, -0.3f}, eu{1.2f, 0, 0}, ev{0, 0.1f, 0.6f};
  AreaLight light({corner, corner + eu, corner + eu + ev, corner + ev}, kScale, twoSided, "textured");
  light.SetTexture(WindowTexture());
  return light;
}

TEST(TexturedLight, OnlyRectanglesTakeATexture) {
  AreaLight triangle({{0, 1, 0}, {1, 1, 0}, {0, 1, 1}}, Vec3f{1}, false);
  EXPECT_THROW(triangle.SetTexture(WindowTexture()), std::invalid_argument);
  AreaLight disk = AreaLight::Disk({0, 1, 0}, {0, -1, 0}, 0.5f, Vec3f{1}, false);
  EXPECT_THROW(disk.SetTexture(WindowTexture()), std::invalid_argument);
  const AreaLight light = TexturedRectangle();
  EXPECT_EQ(light.TextureCells().size(), size_t(LightTexture::CellsPerSide * LightTexture::CellsPerSide));
  EXPECT_NEAR(light.MeanRadiance().y, kScale.y * light.Texture()->Mean().y, 1e-6f);
  // The cells tile the light: their areas add up, their radiance is the scale times the means.
  float area = 0;
  Vec3f power{0};
  for (const AreaLight& cell : light.TextureCells()) {
    area += cell.Area();
    power += cell.Radiance() * cell.Area();
  }
  EXPECT_NEAR(area, light.Area(), 1e-5f * light.Area());
  // A hard shadow aims at the brightest cell: the window at the top right (u and v near 1).
  const Vec2f aim = light.UvAt(light.PointSeenFrom({0, 0, 0}));
  EXPECT_GT(aim.x, 2.0f / 3) << aim.x;
  EXPECT_GT(aim.y, 2.0f / 3) << aim.y;
  EXPECT_NEAR(power.z / area, light.MeanRadiance().z, 1e-3f * light.MeanRadiance().z);
}

struct TexturedCase {
  const char* name;
  Vec3f p;
  bool twoSided;
};
const TexturedCase kTexturedCases[] = {
    {"Below", {0.1f, 0, 0.2f}, false},
    {"Near", {0.3f, 0.85f, 0.1f}, false},
    {"Grazing", {2.5f, 0.9f, 0.3f}, false},
    {"TwoSidedBehind", {-0.2f, 1.6f, -0.4f}, true},
};
constexpr int kTexturedChi2Tests = 2 * int(sizeof(kTexturedCases) / sizeof(kTexturedCases[0]));

class TexturedLightTest : public testing::TestWithParam<TexturedCase> {};

test::SphereDomain DomainOf(const AreaLight& light, Vec3f p) {
  // A cap about the direction to the centre that holds the whole rectangle.
  const Vec3f axis = Normalize(light.Centroid() - p);
  double half = 0;
  for (const Vec3f& v : light.Vertices())
    half = std::max(half, double(std::acos(Clamp(Dot(Normalize(v - p), axis), -1, 1))));
  return test::SphereDomain::Cap(axis, std::min(half * 1.05 + 1e-3, 3.14159));
}

TEST_P(TexturedLightTest, SamplesCarryTheRadianceThereAndConsistentPdfs) {
  const TexturedCase& c = GetParam();
  const AreaLight light = TexturedRectangle(c.twoSided);
  const LightFromPoint view(light, c.p);
  Rng rng(5);
  int mismatches = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto s = light.Sample(c.p, {rng.Uniform(), rng.Uniform()});
    if (!s) continue;
    ASSERT_NEAR(Dot(s->point - light.Centroid(), light.Normal()), 0, 1e-5f) << c.name;
    const Vec3f expected = kScale * light.Texture()->Radiance(light.UvAt(s->point));
    ASSERT_NEAR(s->radiance.y, expected.y, 1e-5f * (1 + expected.y)) << c.name;
    const float pdf = light.PDF(c.p, s->wi);
    if (!(std::abs(s->pdf - pdf) <= 1e-3f * pdf)) ++mismatches;
    ASSERT_NEAR(view.PDF(s->wi), pdf, 1e-6f * pdf) << c.name;
  }
  EXPECT_LE(mismatches, 2) << c.name;
}

TEST_P(TexturedLightTest, PdfIntegratesToOne) {
  const TexturedCase& c = GetParam();
  const AreaLight light = TexturedRectangle(c.twoSided);
  const double integral = test::IntegrateAdaptive([&](Vec3f w) { return double(light.PDF(c.p, Normalize(w))); },
                                                  DomainOf(light, c.p), 41, 41);
  EXPECT_NEAR(integral, 1, 2e-3) << c.name;
}

TEST_P(TexturedLightTest, Chi2SampleMatchesPdf) {
  const TexturedCase& c = GetParam();
  const AreaLight light = TexturedRectangle(c.twoSided);
  const LightFromPoint view(light, c.p);
  for (const bool fromPoint : {false, true}) {
    test::Chi2Options opt;
    opt.numTests = kTexturedChi2Tests;
    const test::Chi2Result r = test::Chi2Test(
        [&](Rng& rng) -> std::optional<Vec3f> {
          const Vec2f u{rng.Uniform(), rng.Uniform()};
          const auto s = fromPoint ? view.Sample(u) : light.Sample(c.p, u);
          if (!s) return std::nullopt;
          return s->wi;
        },
        [&](Vec3f w) { return double(light.PDF(c.p, Normalize(w))); }, DomainOf(light, c.p), opt);
    EXPECT_TRUE(r.passed) << c.name << (fromPoint ? " (LightFromPoint)" : "") << ": " << r.message;
  }
}

INSTANTIATE_TEST_SUITE_P(Lights, TexturedLightTest, testing::ValuesIn(kTexturedCases),
                         [](const testing::TestParamInfo<TexturedCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace penumbra
