#include "penumbra/view/display_image.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "penumbra/image/error_image.h"
#include "penumbra/image/srgb.h"

namespace penumbra {

DisplayKind DisplayKindOf(ViewAov aov) {
  switch (aov) {
    case ViewAov::Colour:
    case ViewAov::Unshadowed: return DisplayKind::Radiance;
    case ViewAov::Albedo: return DisplayKind::Reflectance;
    case ViewAov::Normal: return DisplayKind::Vector;
    case ViewAov::Probabilities: return DisplayKind::Reflectance;
    case ViewAov::RatioRaw:
    case ViewAov::RatioDenoised: return DisplayKind::UnitScalar;
    case ViewAov::Noise:
    case ViewAov::FilterRadius:
    case ViewAov::HistoryLength:
    case ViewAov::Depth: return DisplayKind::Scalar;
  }
  return DisplayKind::Radiance;
}

namespace {

float MeanOfChannels(const Image& image, size_t pixel) {
  const int n = image.Channels();
  const float* p = image.Data() + pixel * n;
  float sum = 0;
  for (int c = 0; c < n; ++c) sum += p[c];
  return sum / float(n);
}

uint8_t Unit8(float v) { return uint8_t(std::lround(Clamp(std::isfinite(v) ? v : 0, 0, 1) * 255)); }

}  // namespace

std::pair<float, float> FiniteRange(const Image& image, bool skipZero) {
  float lo = INFINITY, hi = -INFINITY;
  for (size_t k = 0; k < image.PixelCount(); ++k) {
    const float v = MeanOfChannels(image, k);
    if (!std::isfinite(v) || (skipZero && v == 0)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) return {0, 1};
  if (!(hi > lo)) hi = lo + 1;
  return {lo, hi};
}

Vec3f FalseColour(float value, float lo, float hi) {
  return Magma(std::isfinite(value) ? (value - lo) / (hi - lo) : 0);
}

uint8_t EncodeSrgb8(float linear) {
  if (!std::isfinite(linear)) linear = 0;
  return uint8_t(std::lround(LinearToSrgb(Clamp(linear, 0, 1)) * 255));
}

DisplayImage ToDisplay(const Image& image, DisplayKind kind, float exposure) {
  DisplayImage out;
  ToDisplay(image, kind, exposure, out);
  return out;
}

void ToDisplay(const Image& image, DisplayKind kind, float exposure, DisplayImage& out) {
  out.width = image.Width();
  out.height = image.Height();
  out.rgba.resize(image.PixelCount() * 4);
  const float scale = std::exp2(exposure);
  std::pair<float, float> range{0, 1};
  if (kind == DisplayKind::Scalar) range = FiniteRange(image, true);
  // Rows in parallel: at 1920x1080 the encoding is a noticeable share of a frame.
  tbb::parallel_for(tbb::blocked_range<int>(0, out.height, 16), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < out.width; ++x) {
        const size_t k = size_t(y) * out.width + x;
        uint8_t* o = &out.rgba[4 * k];
        const Vec3f v = image.Rgb(x, y);
        o[3] = 255;
        switch (kind) {
          case DisplayKind::Radiance:
            for (int c = 0; c < 3; ++c) o[c] = EncodeSrgb8(v[c] * scale);
            break;
          case DisplayKind::Reflectance:
            for (int c = 0; c < 3; ++c) o[c] = EncodeSrgb8(v[c]);
            break;
          case DisplayKind::Vector:
            for (int c = 0; c < 3; ++c) o[c] = Unit8(0.5f * v[c] + 0.5f);
            break;
          case DisplayKind::UnitScalar:
          case DisplayKind::Scalar: {
            const float value = MeanOfChannels(image, k);
            // Depth's background (infinite) and pixels without a value stay black.
            const bool skip = kind == DisplayKind::Scalar && (value == 0 || !std::isfinite(value));
            const Vec3f colour = skip ? Vec3f{0} : FalseColour(value, range.first, range.second);
            for (int c = 0; c < 3; ++c) o[c] = Unit8(colour[c]);
            break;
          }
        }
      }
  });
}

Image DecodeDisplay(const DisplayImage& display) {
  Image image(display.width, display.height, 3);
  for (size_t k = 0; k < image.PixelCount(); ++k)
    for (int c = 0; c < 3; ++c) image.Data()[3 * k + c] = SrgbToLinear(display.rgba[4 * k + c] / 255.0f);
  return image;
}

}  // namespace penumbra
