// The comparison report behind `penumbra compare`: metric names, thresholds, input checks,
// the error image and its colour map.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "../support/test_support.h"
#include "penumbra/image/comparison.h"
#include "penumbra/image/error_image.h"
#include "penumbra/util/error.h"

namespace penumbra {
namespace {

using test::Constant;

TEST(CompareReport, ConstantOffsetFigures) {
  const Image reference = Constant(16, 12, Vec3f(0.5f)), candidate = Constant(16, 12, Vec3f(0.6f));
  CompareOptions options;
  options.flip = FlipVariant::Ldr;
  const ComparisonReport r = CompareImages(candidate, reference, {}, options);
  EXPECT_EQ(r.pixels, 16u * 12u);
  EXPECT_NEAR(r.errors.rmse.overall, 0.1, 1e-6);
  EXPECT_NEAR(r.errors.relMse.overall, 0.01 / 0.26, 1e-6);
  EXPECT_NEAR(r.errors.mrae.overall, 0.1 / 0.51, 1e-6);
  EXPECT_LT(r.ssim.overall, 1.0);
  EXPECT_GT(r.flip.mean, 0.0);
  EXPECT_EQ(r.flipMap.Width(), 16);

  const nlohmann::json j = nlohmann::json::parse(ComparisonJson(r, "c.png", "r.png"));
  EXPECT_EQ(j["width"], 16);
  EXPECT_NEAR(j["rmse"]["G"].get<double>(), 0.1, 1e-6);
  EXPECT_EQ(j["flip"]["variant"], "ldr");
  EXPECT_FALSE(j.contains("threshold"));
  const std::string table = ComparisonTable(r, "c.png", "r.png");
  for (const char* row : {"RMSE", "MSE", "relMSE", "MRAE", "SSIM", "LDR-FLIP", "overall"})
    EXPECT_NE(table.find(row), std::string::npos) << row;
}

TEST(CompareReport, IdenticalImagesAreAPerfectMatch) {
  Image a(20, 10, 3);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) a.SetRgb(x, y, {0.1f * x, 0.05f * y, 4.0f});
  const ComparisonReport r = CompareImages(a, a, {});
  EXPECT_EQ(r.errors.rmse.overall, 0.0);
  EXPECT_NEAR(r.ssim.overall, 1.0, 1e-6);
  EXPECT_EQ(r.flip.mean, 0.0);
  EXPECT_GE(r.exposures, 2);
  for (Metric m : {Metric::Rmse, Metric::Mse, Metric::RelMse, Metric::Mrae, Metric::Flip})
    EXPECT_TRUE(TestThreshold(r, m, 0).pass) << MetricName(m);
  EXPECT_TRUE(TestThreshold(r, Metric::Ssim, 0.999).pass);
}

TEST(CompareReport, MetricNamesAndThresholds) {
  for (const char* name : {"rmse", "mse", "relmse", "mrae", "ssim", "flip"})
    EXPECT_STREQ(MetricName(ParseMetric(name)), name);
  EXPECT_THROW(ParseMetric("psnr"), std::invalid_argument);
  EXPECT_NO_THROW(CheckThreshold(Metric::Flip, 0.1));
  EXPECT_NO_THROW(CheckThreshold(Metric::Ssim, -0.5));
  EXPECT_NO_THROW(CheckThreshold(Metric::RelMse, 12));
  EXPECT_THROW(CheckThreshold(Metric::Flip, 1.5), std::invalid_argument);
  EXPECT_THROW(CheckThreshold(Metric::Ssim, 2), std::invalid_argument);
  EXPECT_THROW(CheckThreshold(Metric::Rmse, -0.1), std::invalid_argument);
  EXPECT_THROW(CheckThreshold(Metric::Mse, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_TRUE(PassesThreshold(Metric::Flip, 0.1, 0.1));
  EXPECT_FALSE(PassesThreshold(Metric::Flip, 0.11, 0.1));
  EXPECT_TRUE(PassesThreshold(Metric::Ssim, 0.95, 0.9));
  EXPECT_FALSE(PassesThreshold(Metric::Ssim, 0.85, 0.9));
  EXPECT_EQ(DefaultFlipVariant("a/b.EXR"), FlipVariant::Hdr);
  EXPECT_EQ(DefaultFlipVariant("a/b.Png"), FlipVariant::Ldr);
}

TEST(CompareReport, InputChecksNameTheFile) {
  auto message = [](const Image& a, const Image& b) {
    try {
      CheckComparable(a, "cand.exr", b, "ref.exr");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(Image(4, 4, 3), Image(4, 4, 3)), "no error");
  EXPECT_EQ(message(Image(4, 4, 3), Image(5, 4, 3)),
            "cand.exr: is 4x4 but the reference ref.exr is 5x4: images of different sizes cannot be compared");
  Image nan(4, 4, 3);
  nan.At(2, 3, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(message(Image(4, 4, 3), nan), "ref.exr: pixel (2, 3) is NaN: cannot compare");
  Image inf(4, 4, 3);
  inf.At(0, 1, 0) = std::numeric_limits<float>::infinity();
  EXPECT_EQ(message(inf, Image(4, 4, 3)), "cand.exr: pixel (0, 1) is infinite: cannot compare");
}

TEST(CompareErrorImage, SizeLegendAndColours) {
  Image map(40, 10, 1);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 40; ++x) map.At(x, y, 0) = x / 39.0f;
  PixelMask mask(400, 1);
  mask[5] = 0;
  const Image picture = ErrorImage(map, "FLIP MEAN 0.5", mask);
  ASSERT_EQ(picture.Width(), 40);
  ASSERT_EQ(picture.Height(), 10 + ErrorImageLegendHeight(40));
  EXPECT_EQ(ErrorImageLegendHeight(40), 24);
  EXPECT_EQ(ErrorImageLegendHeight(1920), 96);
  // The map's pixels are magma (display values, stored linear for WritePng).
  EXPECT_LT(Luminance(picture.Rgb(0, 3)), 1e-3f);                // 0: near black
  EXPECT_GT(Luminance(picture.Rgb(39, 3)), 0.6f);                // 1: pale yellow
  EXPECT_NEAR(picture.At(5, 0, 0), picture.At(5, 0, 2), 1e-6f);  // masked out: grey
  // The legend strip holds a bright colour bar and white text.
  float brightest = 0;
  for (int y = 10; y < picture.Height(); ++y) brightest = std::max(brightest, picture.At(20, y, 1));
  EXPECT_GT(brightest, 0.2f);
}

TEST(CompareErrorImage, MagmaEndsAndGrowsInLightness) {
  EXPECT_NEAR(Magma(0).x, 0.001462f, 1e-6f);
  EXPECT_NEAR(Magma(1).y, 0.991438f, 1e-6f);
  float previous = -1;
  for (int i = 0; i <= 100; ++i) {
    const float l = Luminance(Magma(i / 100.0f));
    EXPECT_GT(l, previous) << i;
    previous = l;
  }
}

}  // namespace
}  // namespace penumbra
