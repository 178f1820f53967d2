#pragma once
// Float images with named channels, in linear Rec.709 (colour) or raw units (AOVs).

#include <string>
#include <vector>

#include "penumbra/math/vec.h"
#include "penumbra/util/pixel_memory.h"

namespace penumbra {

class Image {
 public:
  Image() = default;
  Image(int width, int height, int channels = 3)
      : width_(width), height_(height), channels_(channels), data_(size_t(width) * height * channels, 0.0f) {}

  int Width() const { return width_; }
  int Height() const { return height_; }
  int Channels() const { return channels_; }
  size_t PixelCount() const { return size_t(width_) * height_; }
  float& At(int x, int y, int c) { return data_[(size_t(y) * width_ + x) * channels_ + c]; }
  float At(int x, int y, int c) const { return data_[(size_t(y) * width_ + x) * channels_ + c]; }
  Vec3f Rgb(int x, int y) const {
    const float* p = &data_[(size_t(y) * width_ + x) * channels_];
    return {p[0], channels_ > 1 ? p[1] : p[0], channels_ > 2 ? p[2] : p[0]};
  }
  void SetRgb(int x, int y, Vec3f v) {
    float* p = &data_[(size_t(y) * width_ + x) * channels_];
    p[0] = v.x;
    if (channels_ > 1) p[1] = v.y;
    if (channels_ > 2) p[2] = v.z;
  }
  float* Data() { return data_.data(); }
  const float* Data() const { return data_.data(); }
  // Per-channel mean over all pixels.
  Vec3f MeanRgb() const;

 private:
  int width_ = 0, height_ = 0, channels_ = 0;
  PixelVector<float> data_;
};

// A named layer for multi-layer EXR output: "" is the main RGB, others become
// "name.R", "name.G", ... (or "name.Z" for one channel, "name.X/Y/Z" for vectors).
struct ImageLayer {
  std::string name;
  const Image* image;
  bool vector = false;  // channels X, Y, Z instead of R, G, B
};

}  // namespace penumbra
