// Wavefront OBJ + MTL through tinyobjloader. Material mapping (docs/scenes.md):
//   Kd -> baseColor (map_Kd: base colour texture), Ke -> emission (map_Ke: emissive texture),
//   PBR extension: Pr -> roughness, Pm -> metallic (map_Pr/map_Pm ignored), norm -> normal map;
//   classic materials (no Pr/Pm): metallic 0, roughness = sqrt(alpha) with the Blinn-Phong
//   equivalence alpha = sqrt(2 / (Ns + 2)), specular 0 when Ks is black, else 1.
// OBJ's v axis points up the image; it is flipped to glTF's convention.

#include <tiny_obj_loader.h>

#include <sys/stat.h>

#include <climits>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include <stb/stb_image.h>

#include "penumbra/scene/loaders.h"
#include "penumbra/scene/mesh_builder.h"
#include "penumbra/util/error.h"
#include "penumbra/util/input_file.h"
#include "penumbra/util/log.h"
#include "penumbra/util/parse_number.h"

namespace penumbra {

namespace {

int LoadTextureFile(Scene& scene, std::map<std::string, int>& cache, const std::filesystem::path& dir,
                    const std::string& name, const std::string& objFile) {
  if (name.empty()) return -1;
  const std::string path = (dir / name).string();
  if (auto it = cache.find(path); it != cache.end()) return it->second;
  int w = 0, h = 0, channels = 0;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(objFile, "texture '" + path + "' is missing");
  const std::vector<unsigned char> file = ReadInputFile(path);
  stbi_uc* pixels = file.size() > size_t(INT_MAX)
                        ? nullptr
                        : stbi_load_from_memory(file.data(), int(file.size()), &w, &h, &channels, 4);
  if (!pixels) throw InputError(objFile, "texture '" + path + "' is missing or unreadable");
  std::vector<uint8_t> rgba(pixels, pixels + size_t(w) * h * 4);
  stbi_image_free(pixels);
  scene.textures.emplace_back(w, h, std::move(rgba));
  const int index = int(scene.textures.size()) - 1;
  cache[path] = index;
  return index;
}

// The numbers of one OBJ or MTL line, checked as tinyobjloader does not: it reads "nan",
// "inf" and other non-numbers as 0 and wraps face indices beyond the range of int.
class LineChecker {
 public:
  LineChecker(const std::string& file, size_t line) : file_(file), line_(line) {}
  void Finite(const std::string& token) const {
    if (!ParseFiniteNumber(token)) Fail("'" + token + "' is not a finite number");
  }
  // A face corner "v", "v/vt", "v//vn" or "v/vt/vn": indices within the range of int.
  void Corner(std::string_view token) const {
    for (size_t start = 0; start <= token.size();) {
      const size_t slash = std::min(token.find('/', start), token.size());
      const std::string_view part = token.substr(start, slash - start);
      if (!part.empty() && !ParseInteger<int>(part))
        Fail("face index '" + std::string(part) + "' is not an integer within +-" + std::to_string(INT_MAX));
      start = slash + 1;
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& problem) const {
    throw InputError(file_, "line " + std::to_string(line_) + ": " + problem);
  }
  const std::string& file_;
  size_t line_;
};

// Calls check(keyword, tokens, checker) for every line of 'text'.
template <typename Check>
void ForEachLine(const std::string& text, const std::string& file, Check check) {
  std::istringstream lines(text);
  std::string line;
  for (size_t number = 1; std::getline(lines, line); ++number) {
    std::istringstream words(line);
    std::string keyword, word;
    words >> keyword;
    if (keyword.empty() || keyword[0] == '#') continue;
    std::vector<std::string> tokens;
    while (words >> word && word[0] != '#') tokens.push_back(word);
    check(keyword, tokens, LineChecker(file, number));
  }
}

void CheckObjNumbers(const std::string& text, const std::string& file) {
  ForEachLine(text, file,
              [](const std::string& keyword, const std::vector<std::string>& tokens, const LineChecker& check) {
                if (keyword == "v" || keyword == "vn" || keyword == "vt")
                  for (const std::string& t : tokens) check.Finite(t);
                else if (keyword == "f" || keyword == "l" || keyword == "p")
                  for (const std::string& t : tokens) check.Corner(t);
              });
}

void CheckMtlNumbers(const std::string& text, const std::string& file) {
  static const std::set<std::string> numeric = {"Ka", "Kd", "Ks", "Ke", "Kt", "Tf",  "Ns",    "Ni",     "d",
                                                "Tr", "Pr", "Pm", "Ps", "Pc", "Pcr", "aniso", "anisor", "illum"};
  ForEachLine(text, file,
              [](const std::string& keyword, const std::vector<std::string>& tokens, const LineChecker& check) {
                if (!numeric.count(keyword) || (!tokens.empty() && tokens[0] == "spectral")) return;
                for (size_t i = !tokens.empty() && tokens[0] == "xyz" ? 1 : 0; i < tokens.size(); ++i)
                  check.Finite(tokens[i]);
              });
}

// mtllib files, read through ReadInputText (no FIFO, folder or device; the size cap) and
// checked as above.
class MtlReader : public tinyobj::MaterialReader {
 public:
  MtlReader(std::filesystem::path dir, std::string objFile) : dir_(std::move(dir)), objFile_(std::move(objFile)) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* names, std::string* warn, std::string* err) override {
    const std::string path = (dir_ / name).string();
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
      *warn += "material library '" + path + "' not found\n";
      return false;
    }
    std::string text;
    try {
      text = ReadInputText(path);
      CheckMtlNumbers(text, path);
    } catch (const InputError& e) {
      throw InputError(objFile_, std::string("mtllib: ") + e.what());
    }
    std::istringstream in(text);
    tinyobj::LoadMtl(names, materials, &in, warn, err);
    return true;
  }

 private:
  std::filesystem::path dir_;
  std::string objFile_;
};

}  // namespace

Scene LoadObj(const std::string& path) {
  const std::string text = ReadInputText(path);
  CheckObjNumbers(text, path);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warning, err;
  std::istringstream in(text);
  MtlReader mtl(dir, path);
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &err, &in, &mtl, /*triangulate=*/true,
                        /*default_vcols_fallback=*/false)) {
    while (!err.empty() && err.back() == '\n') err.pop_back();
    throw InputError(path, "not a valid OBJ file: " + (err.empty() ? std::string("unknown error") : err));
  }
  // tinyobjloader only warns about faces that name vertices past the end of the file and
  // drops such quads and polygons (a triangle gets the error below): every out-of-range
  // vertex index is an error here, and the same for normals and texture coordinates.
  if (warning.find("Vertex indices out of bounds") != std::string::npos ||
      warning.find("Face with invalid vertex index") != std::string::npos)
    throw InputError(path, "a face has a vertex index out of range (the file has " +
                               std::to_string(attrib.vertices.size() / 3) + " vertices)");
  if (warning.find("Vertex normal indices out of bounds") != std::string::npos)
    throw InputError(path, "a face has a normal index out of range (the file has " +
                               std::to_string(attrib.normals.size() / 3) + " normals)");
  if (warning.find("Vertex texcoord indices out of bounds") != std::string::npos)
    throw InputError(path, "a face has a texture coordinate index out of range (the file has " +
                               std::to_string(attrib.texcoords.size() / 2) + " texture coordinates)");
  if (!warning.empty()) {
    std::string w = warning;
    while (!w.empty() && w.back() == '\n') w.pop_back();
    Warn(path + ": " + w);
  }

  Scene scene;
  scene.sourcePath = path;
  std::map<std::string, int> textureCache;
  for (const tinyobj::material_t& src : materials) {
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
    const float values[] = {m.baseColor.x, m.baseColor.y, m.baseColor.z, m.emission.x,
                            m.emission.y,  m.emission.z,  m.roughness,   m.metallic};
    for (float v : values)
      if (!std::isfinite(v) || v < 0)
        throw InputError(path, "material '" + m.name + "' has a negative or non-finite value");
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
  for (const tinyobj::shape_t& shape : shapes) {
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
        if (id.texcoord_index >= 0 && size_t(2 * id.texcoord_index + 1) >= attrib.texcoords.size())
          throw InputError(path, "shape '" + shape.name + "': texture coordinate index out of range");
        if (id.texcoord_index >= 0)
          data.uv0.push_back(
              {attrib.texcoords[2 * id.texcoord_index], 1 - attrib.texcoords[2 * id.texcoord_index + 1]});
        else data.uv0.push_back({0, 0});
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
