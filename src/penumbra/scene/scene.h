#pragma once
// The scene as the renderer sees it: every mesh flattened into one world-space triangle
// soup with per-triangle material, object and light ids; glTF metallic-roughness
// materials; pinhole cameras; and polygonal area lights.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "penumbra/lights/area_light.h"
#include "penumbra/math/vec.h"
#include "penumbra/scene/texture.h"

namespace penumbra {

// An affine map of texture coordinates, uv' = x * u + y * v + offset: KHR_texture_transform's
// T * R * S (identity without the extension). Affine, so it commutes with barycentric
// interpolation: applying it to the interpolated uv equals interpolating transformed corners.
struct UvTransform {
  Vec2f x{1, 0}, y{0, 1}, offset{0, 0};
  Vec2f Apply(Vec2f uv) const { return x * uv.x + y * uv.y + offset; }
};

struct TextureRef {
  int texture = -1;       // index into Scene::textures, -1 = none
  int texCoord = 0;       // TEXCOORD_n set (0 or 1)
  float scale = 1;        // normal map scale
  UvTransform transform;  // applied to TEXCOORD_n before the lookup
  bool Valid() const { return texture >= 0; }
};

// glTF 2.0 metallic-roughness material with KHR_materials_specular and
// KHR_materials_emissive_strength folded in.
struct Material {
  std::string name = "default";
  Vec3f baseColor{1};
  float metallic = 1, roughness = 1;
  float specular = 1;      // KHR_materials_specular specularFactor
  Vec3f specularColor{1};  // KHR_materials_specular specularColorFactor
  Vec3f emission{0};       // emissiveFactor x emissiveStrength, W sr^-1 m^-2
  bool doubleSided = false;
  TextureRef baseColorTexture, metallicRoughnessTexture, normalTexture, emissiveTexture;
};

struct Camera {
  std::string name = "camera";
  Vec3f position{0, 0, 0};
  Vec3f forward{0, 0, -1}, up{0, 1, 0}, right{1, 0, 0};  // orthonormal, right-handed
  float yfov = 0.8f;                                     // radians
  std::optional<float> aspect;                           // width / height, if the file gives one
};

// All triangles of the scene in world space. Vertex attributes are per corner
// (3 per triangle) so that flattening instances never has to re-index.
struct TriangleMesh {
  std::vector<Vec3f> positions;  // indexed by 'indices'
  std::vector<Vec3f> normals;    // per vertex, unit
  std::vector<Vec3f> tangents;   // per vertex, unit, orthogonal to the normal
  std::vector<float> bitangentSigns;
  std::vector<Vec2f> uv0, uv1;    // per vertex
  std::vector<uint32_t> indices;  // 3 per triangle
  std::vector<uint32_t> triangleMaterial;
  std::vector<uint32_t> triangleObject;
  std::vector<int32_t> triangleLight;  // index into Scene::lights, or -1

  size_t TriangleCount() const { return indices.size() / 3; }
  size_t VertexCount() const { return positions.size(); }
};

struct Scene {
  std::string sourcePath;
  TriangleMesh mesh;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<std::string> objectNames;
  std::vector<Camera> cameras;
  std::vector<AreaLight> lights;
  std::optional<std::pair<int, int>> resolution;  // from a JSON scene file

  Vec3f boundsMin{0}, boundsMax{0};
  void ComputeBounds();
};

// The scene lit by its first k lights: lights k and above removed, their triangles plain
// (non-emitting) geometry. The mesh and everything else are the same, so an EmbreeScene of the
// original serves the copy. Throws std::invalid_argument unless 1 <= k <= the light count.
Scene WithFirstLights(const Scene& scene, int k);

}  // namespace penumbra
