#include "penumbra/scene/scene.h"

#include <filesystem>

#include "penumbra/scene/loaders.h"
#include "penumbra/util/error.h"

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
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  Scene scene;
  if (ext == ".gltf" || ext == ".glb") scene = LoadGltf(path);
  else if (ext == ".obj") scene = LoadObj(path);
  else if (ext == ".json") scene = LoadJsonScene(path);
  else throw InputError(path, "unknown scene format '" + ext + "' (expected .gltf, .glb, .obj or .json)");
  scene.ComputeBounds();
  if (scene.mesh.TriangleCount() == 0) throw InputError(path, "the scene has no triangles");
  return scene;
}

}  // namespace penumbra
