#include "penumbra/scene/scene.h"

#include <stdexcept>
#include <string>

#include "penumbra/scene/loaders.h"
#include "penumbra/util/error.h"
#include "penumbra/util/path.h"

namespace penumbra {

void Scene::ComputeBounds() {
  if (mesh.positions.empty()) {
    boundsMin = boundsMax = Vec3f{0};
    return;
  }
  boundsMin = boundsMax = mesh.positions[0];
  for (const Vec3f& p : mesh.positions) {
    boundsMin = Min(boundsMin, p);
    boundsMax = Max(boundsMax, p);
  }
}

Scene LoadScene(const std::string& path) {
  const std::string ext = LowercaseExtension(path);
  Scene scene;
  if (ext == ".gltf" || ext == ".glb") scene = LoadGltf(path);
  else if (ext == ".obj") scene = LoadObj(path);
  else if (ext == ".json") scene = LoadJsonScene(path);
  else throw InputError(path, "unknown scene format '" + ext + "' (expected .gltf, .glb, .obj or .json)");
  scene.ComputeBounds();
  if (scene.mesh.TriangleCount() == 0) throw InputError(path, "the scene has no triangles");
  return scene;
}

Scene WithFirstLights(const Scene& scene, int k) {
  if (k < 1 || size_t(k) > scene.lights.size())
    throw std::invalid_argument("--lights: " + std::to_string(k) + " is not between 1 and the scene's " +
                                std::to_string(scene.lights.size()) + " lights");
  Scene out = scene;
  out.lights.erase(out.lights.begin() + k, out.lights.end());
  for (int32_t& l : out.mesh.triangleLight)
    if (l >= k) l = -1;
  return out;
}

}  // namespace penumbra
