// How the viewer shows images (view/display_image.h): radiance exactly as WritePng encodes
// it, every 8-bit code surviving DecodeDisplay, false colour over the finite range.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "penumbra/image/error_image.h"
#include "penumbra/image/image_io.h"
#include "penumbra/view/display_image.h"

namespace penumbra {
namespace {

TEST(DisplayImage, RadianceIsThePngOfTheCli) {
  Image image(17, 3, 3);
  for (size_t k = 0; k < image.PixelCount() * 3; ++k) image.Data()[k] = 0.013f * float(k) - 0.05f;
  image.Data()[5] = NAN;
  image.Data()[7] = INFINITY;
  const DisplayImage shown = ToDisplay(image, DisplayKind::Radiance, 0.5f);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "penumbra_display_image_test.png";
  WritePng(file.string(), image, PngOptions{0.5f});
  // The PNG's codes, read back through the same decoding.
  const Image png = ReadPng(file.string());
  std::filesystem::remove(file);
  const Image decoded = DecodeDisplay(shown);
  for (size_t k = 0; k < png.PixelCount() * 3; ++k) EXPECT_EQ(decoded.Data()[k], png.Data()[k]) << k;
  for (size_t k = 0; k < shown.rgba.size(); k += 4) EXPECT_EQ(shown.rgba[k + 3], 255);
}

TEST(DisplayImage, EveryCodeSurvivesDecoding) {
  DisplayImage image{256, 1, std::vector<uint8_t>(256 * 4)};
  for (int c = 0; c < 256; ++c) image.rgba[4 * c] = image.rgba[4 * c + 1] = image.rgba[4 * c + 2] = uint8_t(c);
  const Image linear = DecodeDisplay(image);
  const DisplayImage again = ToDisplay(linear, DisplayKind::Reflectance, 0);
  for (int c = 0; c < 256; ++c) EXPECT_EQ(again.rgba[4 * c], c);
}

TEST(DisplayImage, FalseColourSpansTheFiniteRange) {
  Image depth(4, 1, 1);
  depth.At(0, 0, 0) = 2;
  depth.At(1, 0, 0) = 6;
  depth.At(2, 0, 0) = INFINITY;  // the background
  depth.At(3, 0, 0) = 4;
  const auto [lo, hi] = FiniteRange(depth, true);
  EXPECT_EQ(lo, 2);
  EXPECT_EQ(hi, 6);
  const DisplayImage shown = ToDisplay(depth, DisplayKind::Scalar, 0);
  auto code = [](float v) { return uint8_t(std::lround(v * 255)); };
  EXPECT_EQ(shown.rgba[0], code(Magma(0).x));
  EXPECT_EQ(shown.rgba[4], code(Magma(1).x));
  EXPECT_EQ(shown.rgba[12], code(Magma(0.5f).x));
  EXPECT_EQ(shown.rgba[8], 0);  // no colour for the background
  // A ratio is shown on [0, 1] whatever its range.
  Image ratio(2, 1, 3);
  for (int c = 0; c < 3; ++c) ratio.At(0, 0, c) = 0.25f, ratio.At(1, 0, c) = 0.5f;
  const DisplayImage r = ToDisplay(ratio, DisplayKind::UnitScalar, 3);
  EXPECT_EQ(r.rgba[0], code(Magma(0.25f).x));
  EXPECT_EQ(r.rgba[5], code(Magma(0.5f).y));
  EXPECT_EQ(FiniteRange(Image(2, 2, 1), true), std::make_pair(0.0f, 1.0f));
}

TEST(DisplayImage, NormalsAreHalfPlusHalf) {
  Image n(1, 1, 3);
  n.SetRgb(0, 0, {0, 1, -1});
  const DisplayImage shown = ToDisplay(n, DisplayKind::Vector, 0);
  EXPECT_EQ(shown.rgba[0], 128);
  EXPECT_EQ(shown.rgba[1], 255);
  EXPECT_EQ(shown.rgba[2], 0);
}

}  // namespace
}  // namespace penumbra
