#include "penumbra/temporal/reprojection.h"

#include <cmath>

namespace penumbra {

CameraProjection::CameraProjection(const Camera& camera, int width, int height)
    : origin_(camera.position), forward_(camera.forward), right_(camera.right), up_(camera.up) {
  const float tanHalf = std::tan(camera.yfov / 2);
  const float aspect = float(width) / float(height);
  xScale_ = float(width) / (2 * tanHalf * aspect);
  yScale_ = float(height) / (2 * tanHalf);
  width_ = float(width);
  height_ = float(height);
}

std::optional<Vec2f> CameraProjection::RasterOfDirection(Vec3f d) const {
  const float z = Dot(d, forward_);
  if (!(z > 0)) return std::nullopt;
  return Vec2f{width_ / 2 + Dot(d, right_) / z * xScale_, height_ / 2 - Dot(d, up_) / z * yScale_};
}

std::optional<Vec2f> CameraProjection::Raster(Vec3f point) const { return RasterOfDirection(point - origin_); }

bool SameView(const Camera& a, const Camera& b) {
  auto same = [](Vec3f p, Vec3f q) { return p.x == q.x && p.y == q.y && p.z == q.z; };
  return same(a.position, b.position) && same(a.forward, b.forward) && same(a.up, b.up) && same(a.right, b.right) &&
         a.yfov == b.yfov;
}

}  // namespace penumbra
