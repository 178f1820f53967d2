#pragma once
// 8-bit RGBA textures, decoded to linear float at lookup: colour textures through the
// sRGB transfer function, data textures (metallic-roughness, normals) as they are.

#include <cstdint>
#include <vector>

#include "penumbra/math/vec.h"

namespace penumbra {

enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };

struct Texel {
  float r = 0, g = 0, b = 0, a = 1;
};

class Texture {
 public:
  Texture(int width, int height, std::vector<uint8_t> rgba, Wrap wrapU = Wrap::Repeat, Wrap wrapV = Wrap::Repeat,
          bool nearest = false);
  int Width() const { return width_; }
  int Height() const { return height_; }
  // Bilinear (or nearest) lookup at uv, with glTF's convention: v = 0 is the top row.
  Texel Lookup(Vec2f uv, bool srgb) const;
  // Mean of the texture over a triangle in uv space, by stratified barycentric sampling.
  Texel MeanOverTriangle(Vec2f a, Vec2f b, Vec2f c, bool srgb) const;

 private:
  Texel Fetch(int x, int y, bool srgb) const;
  int width_, height_;
  std::vector<uint8_t> rgba_;
  Wrap wrapU_, wrapV_;
  bool nearest_;
};

}  // namespace penumbra
