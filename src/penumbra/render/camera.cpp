#include "penumbra/render/camera.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "penumbra/util/error.h"

namespace penumbra {

CameraRays::CameraRays(const Camera& camera, int width, int height)
    : origin_(camera.position), forward_(camera.forward) {
  const float tanHalf = std::tan(camera.yfov / 2);
  const float aspect = float(width) / float(height);
  right_ = camera.right * (tanHalf * aspect);
  up_ = camera.up * tanHalf;
  invWidth_ = 1.0f / width;
  invHeight_ = 1.0f / height;
}

Ray CameraRays::Generate(float x, float y) const {
  const float xNdc = 2 * x * invWidth_ - 1;
  const float yNdc = 1 - 2 * y * invHeight_;
  Ray r;
  r.origin = origin_;
  r.direction = Normalize(forward_ + right_ * xNdc + up_ * yNdc);
  r.tnear = 0;
  return r;
}

void CameraRays::GenerateBlock(int x0, int y0, int w, int h, Vec2f subpixel, RayPacket16& out) const {
  out.origin = origin_;
  out.count = w * h;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const float xNdc = 2 * (float(x0 + i) + subpixel.x) * invWidth_ - 1;
      const float yNdc = 1 - 2 * (float(y0 + j) + subpixel.y) * invHeight_;
      const Vec3f d = Normalize(forward_ + right_ * xNdc + up_ * yNdc);
      const int lane = j * w + i;
      out.dx[lane] = d.x;
      out.dy[lane] = d.y;
      out.dz[lane] = d.z;
    }
}

Camera DefaultCamera(const Scene& scene) {
  Camera c;
  c.name = "default";
  const Vec3f centre = (scene.boundsMin + scene.boundsMax) * 0.5f;
  const float radius = std::max(Length(scene.boundsMax - scene.boundsMin) * 0.5f, 1e-3f);
  c.yfov = 0.8f;
  c.position = centre + Vec3f{0, 0, radius / std::sin(c.yfov / 2)};
  c.forward = {0, 0, -1};
  c.up = {0, 1, 0};
  c.right = {1, 0, 0};
  return c;
}

Camera SelectCamera(const Scene& scene, int index) {
  if (index >= 0) {
    if (index >= int(scene.cameras.size()))
      throw std::invalid_argument("camera " + std::to_string(index) + " does not exist (the scene has " +
                                  std::to_string(scene.cameras.size()) + ")");
    return scene.cameras[index];
  }
  return scene.cameras.empty() ? DefaultCamera(scene) : scene.cameras.front();
}

Camera SelectSceneCamera(const Scene& scene, int index, const std::string& sceneFile) {
  try {
    return SelectCamera(scene, index);
  } catch (const std::invalid_argument& e) {
    throw InputError(sceneFile, std::string("--camera: ") + e.what());
  }
}

}  // namespace penumbra
