#include "penumbra/scene/texture.h"

#include "penumbra/image/srgb.h"

#include <array>
#include <cmath>

namespace penumbra {

namespace {

const std::array<float, 256>& SrgbTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = SrgbToLinear(i / 255.0f);
    return t;
  }();
  return table;
}

int WrapIndex(int i, int n, Wrap wrap) {
  switch (wrap) {
    case Wrap::ClampToEdge: return i < 0 ? 0 : (i >= n ? n - 1 : i);
    case Wrap::MirroredRepeat: {
      const int period = 2 * n;
      int m = i % period;
      if (m < 0) m += period;
      return m < n ? m : period - 1 - m;
    }
    case Wrap::Repeat:
    default: {
      int m = i % n;
      return m < 0 ? m + n : m;
    }
  }
}

}  // namespace

Texture::Texture(int width, int height, std::vector<uint8_t> rgba, Wrap wrapU, Wrap wrapV, bool nearest)
    : width_(width), height_(height), rgba_(std::move(rgba)), wrapU_(wrapU), wrapV_(wrapV), nearest_(nearest) {}

Texel Texture::Fetch(int x, int y, bool srgb) const {
  x = WrapIndex(x, width_, wrapU_);
  y = WrapIndex(y, height_, wrapV_);
  const uint8_t* p = &rgba_[(size_t(y) * width_ + x) * 4];
  if (srgb) {
    const auto& t = SrgbTable();
    return {t[p[0]], t[p[1]], t[p[2]], p[3] / 255.0f};
  }
  return {p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f, p[3] / 255.0f};
}

Texel Texture::Lookup(Vec2f uv, bool srgb) const {
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = {0, 0};
  // Reduce the coordinates first so that huge uv values cannot overflow the integer conversion.
  auto reduce = [](float f, int n, Wrap wrap) {
    return wrap == Wrap::ClampToEdge ? Clamp(f, -1.0f, float(n)) : std::fmod(f, float(2 * n));
  };
  const float fx = reduce(uv.x * width_ - 0.5f, width_, wrapU_), fy = reduce(uv.y * height_ - 0.5f, height_, wrapV_);
  if (nearest_) return Fetch(int(std::floor(fx + 0.5f)), int(std::floor(fy + 0.5f)), srgb);
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float tx = fx - x0f, ty = fy - y0f;
  const int x0 = int(x0f), y0 = int(y0f);
  const Texel a = Fetch(x0, y0, srgb), b = Fetch(x0 + 1, y0, srgb);
  const Texel c = Fetch(x0, y0 + 1, srgb), d = Fetch(x0 + 1, y0 + 1, srgb);
  auto mix = [&](float va, float vb, float vc, float vd) {
    return (va * (1 - tx) + vb * tx) * (1 - ty) + (vc * (1 - tx) + vd * tx) * ty;
  };
  return {mix(a.r, b.r, c.r, d.r), mix(a.g, b.g, c.g, d.g), mix(a.b, b.b, c.b, d.b), mix(a.a, b.a, c.a, d.a)};
}

Texel Texture::MeanOverTriangle(Vec2f a, Vec2f b, Vec2f c, bool srgb) const {
  constexpr int n = 16;  // n^2 stratified samples
  Texel sum{0, 0, 0, 0};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      // Uniform point in the triangle from the square (square-root parameterisation).
      const float su = std::sqrt((i + 0.5f) / n), sv = (j + 0.5f) / n;
      const float wa = 1 - su, wb = su * (1 - sv), wc = su * sv;
      const Texel t = Lookup(a * wa + b * wb + c * wc, srgb);
      sum.r += t.r;
      sum.g += t.g;
      sum.b += t.b;
      sum.a += t.a;
    }
  const float inv = 1.0f / (n * n);
  return {sum.r * inv, sum.g * inv, sum.b * inv, sum.a * inv};
}

}  // namespace penumbra
