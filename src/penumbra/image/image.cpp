#include "penumbra/image/image.h"

namespace penumbra {

Vec3f Image::MeanRgb() const {
  double sum[3] = {0, 0, 0};
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const Vec3f v = Rgb(x, y);
      sum[0] += v.x;
      sum[1] += v.y;
      sum[2] += v.z;
    }
  const double n = double(PixelCount());
  return {float(sum[0] / n), float(sum[1] / n), float(sum[2] / n)};
}

}  // namespace penumbra
