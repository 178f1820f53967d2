#include "penumbra/image/metrics.h"

#include <cmath>
#include <stdexcept>

namespace penumbra {

namespace {

void CheckSizes(const Image& a, const Image& b, const PixelMask& mask) {
  if (a.Width() != b.Width() || a.Height() != b.Height())
    throw std::invalid_argument("images differ in size: " + std::to_string(a.Width()) + "x" +
                                std::to_string(a.Height()) + " vs " + std::to_string(b.Width()) + "x" +
                                std::to_string(b.Height()));
  if (!mask.empty() && mask.size() != a.PixelCount()) throw std::invalid_argument("mask size differs from image size");
}

template <typename F>
double MaskedChannelMean(const Image& a, const PixelMask& mask, F&& term) {
  double sum = 0;
  size_t count = 0;
  for (int y = 0; y < a.Height(); ++y)
    for (int x = 0; x < a.Width(); ++x) {
      const size_t i = size_t(y) * a.Width() + x;
      if (!mask.empty() && !mask[i]) continue;
      for (int c = 0; c < 3; ++c) sum += term(x, y, c);
      count += 3;
    }
  return count ? sum / double(count) : 0.0;
}

}  // namespace

PixelMask MaskOutEmitters(const Image& emission) {
  PixelMask mask(emission.PixelCount(), 1);
  for (int y = 0; y < emission.Height(); ++y)
    for (int x = 0; x < emission.Width(); ++x)
      if (MaxComponent(emission.Rgb(x, y)) > 0) mask[size_t(y) * emission.Width() + x] = 0;
  return mask;
}

Vec3f MaskedMean(const Image& image, const PixelMask& mask) {
  CheckSizes(image, image, mask);
  double sum[3] = {0, 0, 0};
  size_t count = 0;
  for (int y = 0; y < image.Height(); ++y)
    for (int x = 0; x < image.Width(); ++x) {
      if (!mask.empty() && !mask[size_t(y) * image.Width() + x]) continue;
      const Vec3f v = image.Rgb(x, y);
      sum[0] += v.x;
      sum[1] += v.y;
      sum[2] += v.z;
      ++count;
    }
  if (!count) return Vec3f{0};
  return {float(sum[0] / count), float(sum[1] / count), float(sum[2] / count)};
}

double RelativeMse(const Image& test, const Image& reference, const PixelMask& mask, double epsilon) {
  CheckSizes(test, reference, mask);
  return MaskedChannelMean(test, mask, [&](int x, int y, int c) {
    const double a = test.Rgb(x, y)[c], b = reference.Rgb(x, y)[c];
    return (a - b) * (a - b) / (b * b + epsilon);
  });
}

double Mse(const Image& test, const Image& reference, const PixelMask& mask) {
  CheckSizes(test, reference, mask);
  return MaskedChannelMean(test, mask, [&](int x, int y, int c) {
    const double d = double(test.Rgb(x, y)[c]) - reference.Rgb(x, y)[c];
    return d * d;
  });
}

PixelErrors ComputePixelErrors(const Image& test, const Image& reference, const PixelMask& mask, double epsilon) {
  CheckSizes(test, reference, mask);
  double squared[3] = {0, 0, 0}, relSquared[3] = {0, 0, 0}, relAbsolute[3] = {0, 0, 0};
  PixelErrors e;
  for (int y = 0; y < test.Height(); ++y)
    for (int x = 0; x < test.Width(); ++x) {
      if (!mask.empty() && !mask[size_t(y) * test.Width() + x]) continue;
      const Vec3f a = test.Rgb(x, y), b = reference.Rgb(x, y);
      for (int c = 0; c < 3; ++c) {
        const double d = double(a[c]) - b[c], bc = b[c];
        squared[c] += d * d;
        relSquared[c] += d * d / (bc * bc + epsilon);
        relAbsolute[c] += std::abs(d) / (std::abs(bc) + epsilon);
      }
      ++e.pixels;
    }
  const double n = e.pixels ? double(e.pixels) : 1.0;
  for (int c = 0; c < 3; ++c) {
    e.mse.channel[c] = squared[c] / n;
    e.rmse.channel[c] = std::sqrt(e.mse.channel[c]);
    e.relMse.channel[c] = relSquared[c] / n;
    e.mrae.channel[c] = relAbsolute[c] / n;
  }
  for (ChannelMetric* m : {&e.mse, &e.relMse, &e.mrae})
    m->overall = (m->channel[0] + m->channel[1] + m->channel[2]) / 3;
  e.rmse.overall = std::sqrt(e.mse.overall);
  return e;
}

}  // namespace penumbra
