#pragma once
// Reprojection for temporal accumulation: where a world point of this frame was on the
// previous frame's image. The inverse of CameraRays (render/camera.h): a point p seen
// from a camera (origin o, orthonormal forward f, right r, up u, vertical field of view
// yfov) lies at
//   x_ndc = (p - o).r / ((p - o).f tan(yfov/2) W/H),  y_ndc = (p - o).u / ((p - o).f tan(yfov/2)),
//   raster x = (x_ndc + 1) W / 2,  y = (1 - y_ndc) H / 2.

#include <optional>

#include "penumbra/math/vec.h"
#include "penumbra/scene/scene.h"

namespace penumbra {

class CameraProjection {
 public:
  CameraProjection(const Camera& camera, int width, int height);
  // The raster position (pixels, x right, y down) of a point; nullopt behind the camera.
  std::optional<Vec2f> Raster(Vec3f point) const;
  // The raster position of a direction (a point at infinity: the background).
  std::optional<Vec2f> RasterOfDirection(Vec3f direction) const;

 private:
  Vec3f origin_, forward_, right_, up_;
  float xScale_, yScale_;  // W / (2 tan(yfov/2) W/H), H / (2 tan(yfov/2))
  float width_, height_;
};

// Whether two cameras are the same (every field equal): then every pixel is its own
// history and accumulation is exact.
bool SameView(const Camera& a, const Camera& b);

}  // namespace penumbra
