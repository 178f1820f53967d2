#pragma once
// Pinhole camera rays with Blender Cycles' raster convention (validation README):
// pixel (i, j) covers raster (i + u, j + v), row 0 at the top,
//   x_ndc = 2 (i + u) / W - 1,  y_ndc = 1 - 2 (j + v) / H,
//   d = normalize(forward + x_ndc tan(yfov/2) (W/H) right + y_ndc tan(yfov/2) up).

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/math/ray.h"
#include "penumbra/scene/scene.h"

namespace penumbra {

class CameraRays {
 public:
  CameraRays(const Camera& camera, int width, int height);
  // The ray through raster position (x, y) in pixels (x to the right, y down).
  Ray Generate(float x, float y) const;
  // Generate's rays through pixels [x0, x0 + w) x [y0, y0 + h) (w h <= 16) at the same
  // sub-pixel position of each, row by row, as one packet (the same floats as Generate).
  void GenerateBlock(int x0, int y0, int w, int h, Vec2f subpixel, RayPacket16& out) const;

 private:
  Vec3f origin_, forward_, right_, up_;
  float invWidth_, invHeight_;
};

// A camera that frames the scene's bounds from +z, for scenes without one.
Camera DefaultCamera(const Scene& scene);
// The camera the user asked for: index into scene.cameras, or the first, or a default.
// Throws std::invalid_argument when the index does not exist.
Camera SelectCamera(const Scene& scene, int index);
// The same for a scene read from 'sceneFile': a missing index is an InputError naming the file
// and --camera (the command-line programs' form).
Camera SelectSceneCamera(const Scene& scene, int index, const std::string& sceneFile);

}  // namespace penumbra
