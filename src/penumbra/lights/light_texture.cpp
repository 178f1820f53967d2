#include "penumbra/lights/light_texture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "penumbra/math/constants.h"

namespace penumbra {

namespace {

// Where a coordinate in texels (texel centres at i + 0.5) falls: the texel below and the weight
// of the one above, both clamped to the image.
struct Tap {
  int lo, hi;
  float t;
};
Tap TapAt(float s, int size) {
  const float f = std::floor(s);
  const int i = int(f);
  return {std::clamp(i, 0, size - 1), std::clamp(i + 1, 0, size - 1), s - f};
}

}  // namespace

Vec3f LightTexture::Radiance(Vec2f uv) const {
  const Tap x = TapAt(uv.x * float(width_) - 0.5f, width_), y = TapAt((1 - uv.y) * float(height_) - 0.5f, height_);
  const Vec3f top = At(x.lo, y.lo) * (1 - x.t) + At(x.hi, y.lo) * x.t;
  const Vec3f bottom = At(x.lo, y.hi) * (1 - x.t) + At(x.hi, y.hi) * x.t;
  return top * (1 - y.t) + bottom * y.t;
}

LightTexture::LightTexture(int width, int height, std::vector<Vec3f> texels)
    : width_(width), height_(height), texels_(std::move(texels)) {
  if (width_ < 1 || height_ < 1) throw std::invalid_argument("the light texture is empty");
  if (texels_.size() != size_t(width_) * size_t(height_))
    throw std::invalid_argument("the light texture's texels do not match its size");
  double sum[3] = {0, 0, 0};
  for (size_t i = 0; i < texels_.size(); ++i) {
    const Vec3f t = texels_[i];
    if (!IsFinite(t) || t.x < 0 || t.y < 0 || t.z < 0)
      throw std::invalid_argument("the light texture has a negative or non-finite texel at (" +
                                  std::to_string(i % size_t(width_)) + ", " + std::to_string(i / size_t(width_)) + ")");
    for (int c = 0; c < 3; ++c) sum[c] += t[c];
  }
  const double count = double(width_) * double(height_);
  mean_ = {float(sum[0] / count), float(sum[1] / count), float(sum[2] / count)};
  cellsU_ = std::min(CellsPerSide, width_);
  cellsV_ = std::min(CellsPerSide, height_);
  for (int j = 0; j < cellsV_; ++j)
    for (int i = 0; i < cellsU_; ++i) cellMeans_.push_back(ComputeCellMean(i, j));

  // Sampling weights: each texel's 3x3 neighbourhood's largest luminance.
  const int w = width_, h = height_;
  rowCdf_.assign(size_t(h) + 1, 0.0f);
  columnCdf_.assign(size_t(h) * size_t(w + 1), 0.0f);
  density_.assign(size_t(w) * size_t(h), 0.0f);
  double total = 0;
  for (int y = 0; y < h; ++y) {
    double row = 0;
    for (int x = 0; x < w; ++x) {
      float weight = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          weight = std::max(weight, Luminance(At(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1))));
      density_[size_t(y) * size_t(w) + size_t(x)] = weight;
      row += weight;
      columnCdf_[size_t(y) * size_t(w + 1) + size_t(x) + 1] = float(row);
    }
    total += row;
    rowCdf_[size_t(y) + 1] = float(total);
  }
  for (float& d : density_) d = total > 0 ? float(double(d) * count / total) : 0.0f;
}

namespace {

// The points where the bilinear radiance's pieces meet along one axis within [lo, hi] (texel
// centres (i + 0.5) / size), with lo and hi themselves, in order.
std::vector<float> PieceBounds(float lo, float hi, int size) {
  std::vector<float> bounds{lo};
  for (int i = 0; i < size; ++i) {
    const float centre = (float(i) + 0.5f) / float(size);
    if (centre > lo && centre < hi) bounds.push_back(centre);
  }
  bounds.push_back(hi);
  return bounds;
}

}  // namespace

Vec3f LightTexture::ComputeCellMean(int i, int j) const {
  const int nu = cellsU_, nv = cellsV_;
  // Between texel centres the radiance is bilinear (constant beyond the outer ones), so on each
  // piece its mean is its value at the piece's centre: the sum is exact.
  const std::vector<float> us = PieceBounds(float(i) / float(nu), float(i + 1) / float(nu), width_);
  // v = 1 is the top row: the centres along v are (1 - (y + 0.5) / height), the same set.
  const std::vector<float> vs = PieceBounds(float(j) / float(nv), float(j + 1) / float(nv), height_);
  double sum[3] = {0, 0, 0};
  for (size_t b = 0; b + 1 < vs.size(); ++b)
    for (size_t a = 0; a + 1 < us.size(); ++a) {
      const double area = double(us[a + 1] - us[a]) * double(vs[b + 1] - vs[b]);
      const Vec3f r = Radiance({(us[a] + us[a + 1]) / 2, (vs[b] + vs[b + 1]) / 2});
      for (int c = 0; c < 3; ++c) sum[c] += area * r[c];
    }
  const double area = double(us.back() - us.front()) * double(vs.back() - vs.front());
  return {float(sum[0] / area), float(sum[1] / area), float(sum[2] / area)};
}

int LightTexture::TexelIndex(Vec2f uv) const {
  const int w = Width(), h = Height();
  const float u = Clamp(uv.x, 0, 1), v = Clamp(uv.y, 0, 1);
  const int x = std::clamp(int(std::floor(u * float(w))), 0, w - 1);
  const int y = std::clamp(int(std::floor((1 - v) * float(h))), 0, h - 1);
  return y * w + x;
}

float LightTexture::Pdf(Vec2f uv) const {
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return 0;
  return density_[size_t(TexelIndex(uv))];  // (TexelIndex clamps to the image)
}

Vec2f LightTexture::Sample(Vec2f u, float& pdf) const {
  const int w = Width(), h = Height();
  const float total = rowCdf_.back();
  if (!(total > 0)) {
    pdf = 0;
    return {0.5f, 0.5f};
  }
  // The row by u.y, then the texel along it by u.x, each reused as the position inside.
  auto pick = [](const float* cdf, int count, float target, float& fraction) {
    const int i = std::clamp(int(std::upper_bound(cdf + 1, cdf + count + 1, target) - (cdf + 1)), 0, count - 1);
    const float width = cdf[i + 1] - cdf[i];
    fraction = width > 0 ? Clamp((target - cdf[i]) / width, 0, OneMinusEpsilon) : 0.5f;
    return i;
  };
  float fy, fx;
  const int y = pick(rowCdf_.data(), h, u.y * total, fy);
  const float* row = &columnCdf_[size_t(y) * size_t(w + 1)];
  const int x = pick(row, w, u.x * row[w], fx);
  pdf = density_[size_t(y) * size_t(w) + size_t(x)];
  return {(float(x) + fx) / float(w), 1 - (float(y) + fy) / float(h)};
}

}  // namespace penumbra
