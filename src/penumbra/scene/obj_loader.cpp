// Wavefront OBJ + MTL through tinyobjloader. Material mapping (docs/scenes.md):
//   Kd -> baseColor (map_Kd: base colour texture), Ke -> emission (map_Ke: emissive texture),
//   PBR extension: Pr -> roughness, Pm -> metallic (map_Pr/map_Pm ignored), norm -> normal map;
//   classic materials (no Pr/Pm): metallic 0, roughness = sqrt(alpha) with the Blinn-Phong
//   equivalence alpha = sqrt(2 / (Ns + 2)), specular 0 when Ks is black, else 1.
// OBJ's v axis points up the image; it is flipped to glTF's convention.

#include <tiny_obj_loader.h>

#include <cmath>
#include <filesystem>
#include <map>

#include <stb/stb_image.h>

#include "penumbra/scene/loaders.h"
#include "penumbra/scene/mesh_builder.h"
#include "penumbra/util/error.h"
#include "penumbra/util/log.h"

namespace penumbra {

namespace {

int LoadTextureFile(Scene& scene, std::map<std::string, int>& cache, const std::filesystem::path& dir,
                    const std::string& name, const std::string& objFile) {
  if (name.empty()) return -1;
  const std::string path = (dir / name).string();
  if (auto it = cache.find(path); it != cache.end()) return it->second;
  int w = 0, h = 0, channels = 0;
  stbi_uc* pixels = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (!pixels) throw InputError(objFile, "texture '" + path + "' is missing or unreadable");
  std::vector<uint8_t> rgba(pixels, pixels + size_t(w) * h * 4);
  stbi_image_free(pixels);
  scene.textures.emplace_back(w, h, std::move(rgba));
  const int index = int(scene.textures.size()) - 1;
  cache[path] = index;
  return index;
}

}  // namespace

Scene LoadObj(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "no such file");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  config.mtl_search_path = dir.string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string err = reader.Error();
    while (!err.empty() && err.back() == '\n') err.pop_back();
    throw InputError(path, "not a valid OBJ file: " + (err.empty() ? std::string("unknown error") : err));
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  // Fix: tinyobjloader only warns about faces that name vertices past the end of the file
  // and drops such quads and polygons, so the scene loaded without them (a triangle got the
  // error below). Make every out-of-range vertex index an error.
  if (reader.Warning().find("Vertex indices out of bounds") != std::string::npos ||
      reader.Warning().find("Face with invalid vertex index") != std::string::npos)
    throw InputError(path, "a face has a vertex index out of range (the file has " +
                               std::to_string(attrib.vertices.size() / 3) + " vertices)");
  if (!reader.Warning().empty()) {
    std::string w = reader.Warning();
    while (!w.empty() && w.back() == '\n') w.pop_back();
    Warn(path + ": " + w);
  }

  Scene scene;
  scene.sourcePath = path;
  std::map<std::string, int> textureCache;
  for (const tinyobj::material_t& src : reader.GetMaterials()) {
    Material m;
    m.name = src.name;
    m.baseColor = Vec3f(src.diffuse[0], src.diffuse[1], src.diffuse[2]);
    m.emission = Vec3f(src.emission[0], src.emission[1], src.emission[2]);
    const bool pbr = src.roughness > 0 || src.metallic > 0;
    if (pbr) {
      m.roughness = Clamp(src.roughness, 0, 1);
      m.metallic = Clamp(src.metallic, 0, 1);
      m.specular = 1;
    } else {
      const float ns = std::max(float(src.shininess), 0.0f);
      m.roughness = std::sqrt(std::sqrt(2 / (ns + 2)));
      m.metallic = 0;
      m.specular = (src.specular[0] > 0 || src.specular[1] > 0 || src.specular[2] > 0) ? 1.0f : 0.0f;
    }
    const float values[] = {m.baseColor.x, m.baseColor.y, m.baseColor.z, m.emission.x, m.emission.y, m.emission.z,
                            m.roughness, m.metallic};
    for (float v : values)
      if (!std::isfinite(v) || v < 0) throw InputError(path, "material '" + m.name + "' has a negative or non-finite value");
    m.baseColorTexture.texture = LoadTextureFile(scene, textureCache, dir, src.diffuse_texname, path);
    m.emissiveTexture.texture = LoadTextureFile(scene, textureCache, dir, src.emissive_texname, path);
    m.normalTexture.texture = LoadTextureFile(scene, textureCache, dir, src.normal_texname, path);
    m.doubleSided = true;  // OBJ has no notion of sidedness; see docs/scenes.md
    scene.materials.push_back(m);
  }
  Material fallback;
  fallback.name = "obj-default";
  fallback.baseColor = Vec3f(0.8f);
  fallback.metallic = 0;
  fallback.specular = 0;
  fallback.doubleSided = true;
  scene.materials.push_back(fallback);
  const uint32_t fallbackMaterial = uint32_t(scene.materials.size() - 1);

  size_t dropped = 0;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const uint32_t object = uint32_t(scene.objectNames.size());
    scene.objectNames.push_back(shape.name.empty() ? "object" + std::to_string(object) : shape.name);
    // One primitive per material used by the shape; corners are unwelded.
    std::map<int, PrimitiveData> byMaterial;
    const auto& ids = shape.mesh.indices;
    const size_t faces = shape.mesh.num_face_vertices.size();
    bool allNormals = true;
    for (const auto& id : ids) allNormals = allNormals && id.normal_index >= 0;
    for (size_t f = 0; f < faces; ++f) {
      if (shape.mesh.num_face_vertices[f] != 3) continue;
      const int mat = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
      PrimitiveData& data = byMaterial[mat];
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t id = ids[3 * f + k];
        if (id.vertex_index < 0 || size_t(3 * id.vertex_index + 2) >= attrib.vertices.size())
          throw InputError(path, "shape '" + shape.name + "': vertex index out of range");
        data.positions.push_back({attrib.vertices[3 * id.vertex_index], attrib.vertices[3 * id.vertex_index + 1],
                                  attrib.vertices[3 * id.vertex_index + 2]});
        if (allNormals) {
          if (size_t(3 * id.normal_index + 2) >= attrib.normals.size())
            throw InputError(path, "shape '" + shape.name + "': normal index out of range");
          data.normals.push_back({attrib.normals[3 * id.normal_index], attrib.normals[3 * id.normal_index + 1],
                                  attrib.normals[3 * id.normal_index + 2]});
        }
        if (id.texcoord_index >= 0 && size_t(2 * id.texcoord_index + 1) < attrib.texcoords.size())
          data.uv0.push_back({attrib.texcoords[2 * id.texcoord_index], 1 - attrib.texcoords[2 * id.texcoord_index + 1]});
        else
          data.uv0.push_back({0, 0});
        data.indices.push_back(uint32_t(data.indices.size()));
      }
    }
    for (auto& [mat, data] : byMaterial) {
      if (mat >= int(scene.materials.size()) - 1) throw InputError(path, "material index out of range");
      const uint32_t material = mat < 0 ? fallbackMaterial : uint32_t(mat);
      dropped += AppendPrimitive(scene, data, Transform{}, material, object, path, "shape '" + shape.name + "'");
    }
  }
  if (dropped) Warn(path + ": dropped " + std::to_string(dropped) + " zero-area triangles");
  BuildEmissiveLights(scene, path);
  return scene;
}

}  // namespace penumbra
