// glTF 2.0 through tinygltf: node hierarchy, triangle meshes, perspective cameras,
// metallic-roughness materials with KHR_materials_specular and
// KHR_materials_emissive_strength, and textures (with KHR_texture_transform, and
// EXT_texture_webp's fallback image). Vertex data may be quantized (KHR_mesh_quantization),
// sparse or without a bufferView. What a renderer can do without (an image that cannot be
// decoded, an unknown optional extension) is ignored with one warning each.

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string_view>

#include <sys/stat.h>

#include "penumbra/scene/gltf_accessors.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/scene/mesh_builder.h"
#include "penumbra/util/error.h"
#include "penumbra/util/input_file.h"
#include "penumbra/util/log.h"
#include "penumbra/util/path.h"

namespace penumbra {

namespace {

// EXT_texture_webp counts as supported: its fallback image is used (without one the
// texture is ignored with a warning; penumbra decodes no WebP).
const std::set<std::string> SupportedExtensions = {"KHR_materials_emissive_strength", "KHR_materials_specular",
                                                   "KHR_texture_transform", "KHR_mesh_quantization",
                                                   "EXT_texture_webp"};

// tinygltf's image decoder (stb_image), made tolerant: an image that cannot be decoded (a
// WebP, a corrupt or unknown format) is left empty and its error kept, instead of failing the
// whole file; GltfReader::ReadTextures then warns and the materials use their factors alone.
struct ImageDecoder {
  const tinygltf::Model* model = nullptr;  // the model being loaded, for bounds checks
  std::map<int, std::string> failures;     // image index -> why it was not decoded

  static bool Decode(tinygltf::Image* image, int index, std::string* err, std::string* warn, int, int,
                     const unsigned char* bytes, int size, void* self) {
    ImageDecoder& decoder = *static_cast<ImageDecoder*>(self);
    // tinygltf 2.7.0 hands over an image's bufferView without checking it against its buffer.
    bool inBuffer = image->bufferView < 0;
    const uintptr_t first = reinterpret_cast<uintptr_t>(bytes);
    for (const tinygltf::Buffer& b : decoder.model->buffers) {
      const uintptr_t begin = reinterpret_cast<uintptr_t>(b.data.data()), end = begin + b.data.size();
      inBuffer = inBuffer || (size >= 0 && first >= begin && first <= end && size_t(size) <= end - first);
    }
    if (!inBuffer) {
      *err += "image[" + std::to_string(index) + "]: its bufferView reads past the end of its buffer\n";
      return false;
    }
    // Width and height in the JSON are no glTF 2.0 properties: pass 0 so none is required.
    // No options: tinygltf's default, every image expanded to RGBA.
    std::string why;
    if (tinygltf::LoadImageData(image, index, &why, warn, 0, 0, bytes, size, nullptr)) return true;
    why = why.substr(0, why.find_first_of(".\n"));  // its first sentence: "Unknown image format"
    decoder.failures[index] = why;
    image->image.clear();
    return true;
  }
};

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, std::string file, std::string warnings,
             std::map<int, std::string> undecodedImages)
      : model_(model), accessors_(model, file), file_(std::move(file)), warnings_(std::move(warnings)),
        undecodedImages_(std::move(undecodedImages)) {}

  Scene Read();

 private:
  [[noreturn]] void Fail(const std::string& problem) const { throw InputError(file_, problem); }
  void CheckExtensions() const;
  void ReadTextures(Scene& scene);
  void ReadMaterials(Scene& scene) const;
  TextureRef ReadTextureRef(int textureIndex, int texCoord, const tinygltf::ExtensionMap& extensions,
                            const std::string& what) const;
  void VisitNode(Scene& scene, int nodeIndex, const Transform& parent, std::vector<int>& path);
  void AddMesh(Scene& scene, const tinygltf::Node& node, const Transform& worldFromObject);
  void AddCamera(Scene& scene, const tinygltf::Node& node, const Transform& worldFromCamera) const;

  const tinygltf::Model& model_;
  GltfAccessors accessors_;
  std::string file_;
  std::string warnings_;                        // tinygltf's
  std::map<int, std::string> undecodedImages_;  // from ImageDecoder
  std::vector<int> sceneTexture_;               // glTF texture index -> Scene::textures index, -1 = ignored
  size_t droppedTriangles_ = 0;
};

double Number(const tinygltf::Value& v, double fallback) { return v.IsNumber() ? v.GetNumberAsDouble() : fallback; }

Wrap WrapOf(int mode) {
  switch (mode) {
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Wrap::ClampToEdge;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Wrap::MirroredRepeat;
    default: return Wrap::Repeat;
  }
}

void GltfReader::ReadTextures(Scene& scene) {
  for (size_t i = 0; i < model_.textures.size(); ++i) {
    const tinygltf::Texture& t = model_.textures[i];
    // A texture penumbra cannot use is ignored: the materials keep their factors alone.
    auto ignore = [&](const std::string& why) {
      Warn(file_ + ": texture " + std::to_string(i) + " ignored (" + why + "); its materials use their factors alone");
      sceneTexture_.push_back(-1);
    };
    // EXT_texture_webp: 'source' is the fallback image; without one there is only the WebP.
    if (t.source < 0) {
      ignore(t.extensions.count("EXT_texture_webp") ? "only an EXT_texture_webp image, which penumbra cannot decode"
                                                    : "no image source");
      continue;
    }
    if (t.source >= int(model_.images.size())) Fail("texture " + std::to_string(i) + " has no valid image source");
    const tinygltf::Image& image = model_.images[t.source];
    const std::string name = "image " + std::to_string(t.source) + (image.uri.empty() ? "" : " ('" + image.uri + "')");
    // tinygltf only warns when an image file cannot be read; say so rather than
    // "could not be decoded", which suggests a corrupt file. tinygltf takes a data: URI of a
    // type it does not know (image/webp, image/ktx2) for a file name: do not quote it whole.
    if (image.image.empty() && warnings_.find("Failed to load external 'uri' for image[" + std::to_string(t.source) +
                                              "]") != std::string::npos) {
      ignore(image.uri.rfind("data:", 0) == 0
                 ? "image " + std::to_string(t.source) + " is a data: URI of a type penumbra cannot decode"
                 : "cannot read the file '" + image.uri + "' (missing?)");
      continue;
    }
    if (auto it = undecodedImages_.find(t.source); it != undecodedImages_.end()) {
      ignore(name + " could not be decoded: " + it->second);
      continue;
    }
    if (image.width <= 0 || image.height <= 0 || image.image.empty()) {
      ignore(name + " could not be decoded");
      continue;
    }
    const size_t pixels = size_t(image.width) * image.height;
    const size_t bytesPerChannel = image.bits / 8;
    if (image.component < 1 || image.component > 4 || (image.bits != 8 && image.bits != 16) ||
        image.image.size() < pixels * image.component * bytesPerChannel) {
      ignore(name + " has an unsupported pixel format");
      continue;
    }
    // Expand to 8-bit RGBA (16-bit images keep their high byte).
    std::vector<uint8_t> rgba(pixels * 4);
    for (size_t p = 0; p < pixels; ++p) {
      uint8_t c[4] = {0, 0, 0, 255};
      for (int k = 0; k < image.component; ++k)
        c[k] = image.image[(p * image.component + k) * bytesPerChannel + (bytesPerChannel - 1)];
      if (image.component <= 2) {  // grey or grey + alpha
        c[3] = image.component == 2 ? c[1] : 255;
        c[1] = c[2] = c[0];
      }
      std::memcpy(&rgba[p * 4], c, 4);
    }
    Wrap wrapU = Wrap::Repeat, wrapV = Wrap::Repeat;
    bool nearest = false;
    if (t.sampler >= 0 && t.sampler < int(model_.samplers.size())) {
      const tinygltf::Sampler& s = model_.samplers[t.sampler];
      wrapU = WrapOf(s.wrapS);
      wrapV = WrapOf(s.wrapT);
      nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    }
    sceneTexture_.push_back(int(scene.textures.size()));
    scene.textures.emplace_back(image.width, image.height, std::move(rgba), wrapU, wrapV, nearest);
  }
}

// KHR_texture_transform (its README, "Overview"): uv' = T * R * S * (u, v, 1) with
//   T = [1 0 offset.x; 0 1 offset.y],  R = [cos r  sin r; -sin r  cos r],  S = diag(scale),
// so u' = offset.x + cos r * scale.x * u + sin r * scale.y * v,
//    v' = offset.y - sin r * scale.x * u + cos r * scale.y * v
// (the sign the README's example needs: offset [0, 1], rotation pi/2, scale 0.5 maps the
// unit square onto the image's lower-left quadrant). Its texCoord replaces the textureInfo's.
UvTransform ReadTextureTransform(const tinygltf::Value& ext, int& texCoord,
                                 const std::function<void(const std::string&)>& fail) {
  auto vec2 = [&](const char* key, Vec2f fallback) {
    if (!ext.Has(key)) return fallback;
    const tinygltf::Value& v = ext.Get(key);
    if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
      fail(std::string("KHR_texture_transform ") + key + " must be two numbers");
    return Vec2f{float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble())};
  };
  const Vec2f offset = vec2("offset", {0, 0}), scale = vec2("scale", {1, 1});
  float rotation = 0;
  if (ext.Has("rotation")) {
    if (!ext.Get("rotation").IsNumber()) fail("KHR_texture_transform rotation must be a number");
    rotation = float(ext.Get("rotation").GetNumberAsDouble());
  }
  if (ext.Has("texCoord")) {
    if (!ext.Get("texCoord").IsInt()) fail("KHR_texture_transform texCoord must be an integer");
    texCoord = ext.Get("texCoord").GetNumberAsInt();
  }
  const float c = std::cos(rotation), s = std::sin(rotation);
  UvTransform f;
  f.x = {c * scale.x, -s * scale.x};  // the image of (1, 0): column 0 of R * S
  f.y = {s * scale.y, c * scale.y};   // the image of (0, 1): column 1
  f.offset = offset;
  if (!std::isfinite(f.x.x) || !std::isfinite(f.x.y) || !std::isfinite(f.y.x) || !std::isfinite(f.y.y) ||
      !std::isfinite(offset.x) || !std::isfinite(offset.y))
    fail("KHR_texture_transform is not finite");
  return f;
}

TextureRef GltfReader::ReadTextureRef(int textureIndex, int texCoord, const tinygltf::ExtensionMap& extensions,
                                      const std::string& what) const {
  TextureRef ref;
  if (textureIndex < 0) return ref;
  if (textureIndex >= int(model_.textures.size())) Fail(what + ": texture index out of range");
  if (auto it = extensions.find("KHR_texture_transform"); it != extensions.end())
    ref.transform = ReadTextureTransform(it->second, texCoord, [&](const std::string& p) { Fail(what + ": " + p); });
  if (texCoord < 0 || texCoord > 1) {
    Warn(file_ + ": " + what + ": texture " + std::to_string(textureIndex) + " ignored (it reads TEXCOORD_" +
         std::to_string(texCoord) + "; penumbra reads TEXCOORD_0 and TEXCOORD_1); the factor is used alone");
    return ref;
  }
  ref.texture = sceneTexture_[textureIndex];  // -1 if the texture was ignored
  ref.texCoord = texCoord;
  return ref;
}

void GltfReader::ReadMaterials(Scene& scene) const {
  for (size_t i = 0; i < model_.materials.size(); ++i) {
    const tinygltf::Material& src = model_.materials[i];
    const std::string what = "material " + std::to_string(i) + " ('" + src.name + "')";
    Material m;
    m.name = src.name.empty() ? "material" + std::to_string(i) : src.name;
    const auto& pbr = src.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4)
      m.baseColor = Vec3f(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2]));
    m.metallic = float(pbr.metallicFactor);
    m.roughness = float(pbr.roughnessFactor);
    if (src.emissiveFactor.size() == 3)
      m.emission = Vec3f(float(src.emissiveFactor[0]), float(src.emissiveFactor[1]), float(src.emissiveFactor[2]));
    m.doubleSided = src.doubleSided;
    auto textureRef = [&](const auto& info) {
      return ReadTextureRef(info.index, info.texCoord, info.extensions, what);
    };
    m.baseColorTexture = textureRef(pbr.baseColorTexture);
    m.metallicRoughnessTexture = textureRef(pbr.metallicRoughnessTexture);
    m.normalTexture = textureRef(src.normalTexture);
    m.normalTexture.scale = float(src.normalTexture.scale);
    m.emissiveTexture = textureRef(src.emissiveTexture);

    if (auto it = src.extensions.find("KHR_materials_emissive_strength"); it != src.extensions.end())
      m.emission = m.emission * float(Number(it->second.Get("emissiveStrength"), 1.0));
    if (auto it = src.extensions.find("KHR_materials_specular"); it != src.extensions.end()) {
      m.specular = float(Number(it->second.Get("specularFactor"), 1.0));
      const tinygltf::Value& color = it->second.Get("specularColorFactor");
      if (color.IsArray() && color.ArrayLen() == 3)
        m.specularColor =
            Vec3f(float(Number(color.Get(0), 1)), float(Number(color.Get(1), 1)), float(Number(color.Get(2), 1)));
    }
    const float values[] = {m.baseColor.x,     m.baseColor.y, m.baseColor.z,     m.metallic,
                            m.roughness,       m.specular,    m.specularColor.x, m.specularColor.y,
                            m.specularColor.z, m.emission.x,  m.emission.y,      m.emission.z};
    for (float v : values)
      if (!std::isfinite(v) || v < 0) Fail(what + ": factors must be finite and non-negative");
    if (m.metallic > 1 || m.roughness > 1) Fail(what + ": metallicFactor and roughnessFactor must be in [0, 1]");
    scene.materials.push_back(m);
  }
  // Primitives without a material use the glTF default material.
  Material fallback;
  fallback.name = "gltf-default";
  scene.materials.push_back(fallback);
}

void GltfReader::AddCamera(Scene& scene, const tinygltf::Node& node, const Transform& worldFromCamera) const {
  const tinygltf::Camera& src = model_.cameras[node.camera];
  if (src.type != "perspective") {
    Warn(file_ + ": camera '" + src.name + "' is not perspective; skipped");
    return;
  }
  Camera c;
  c.name =
      src.name.empty() ? (node.name.empty() ? "camera" + std::to_string(scene.cameras.size()) : node.name) : src.name;
  c.position = worldFromCamera.Point({0, 0, 0});
  c.forward = Normalize(worldFromCamera.Vector({0, 0, -1}));
  const Vec3f up = worldFromCamera.Vector({0, 1, 0});
  c.right = Normalize(Cross(c.forward, up));
  c.up = Cross(c.right, c.forward);
  c.yfov = float(src.perspective.yfov);
  if (!(c.yfov > 0 && c.yfov < 3.14159f)) Fail("camera '" + c.name + "': yfov must be in (0, pi)");
  if (src.perspective.aspectRatio > 0) c.aspect = float(src.perspective.aspectRatio);
  if (!IsFinite(c.position) || !IsFinite(c.forward) || !IsFinite(c.right))
    Fail("camera '" + c.name + "': degenerate transform");
  scene.cameras.push_back(c);
}

void GltfReader::AddMesh(Scene& scene, const tinygltf::Node& node, const Transform& worldFromObject) {
  const tinygltf::Mesh& mesh = model_.meshes[node.mesh];
  const uint32_t object = uint32_t(scene.objectNames.size());
  scene.objectNames.push_back(node.name.empty() ? (mesh.name.empty() ? "object" + std::to_string(object) : mesh.name)
                                                : node.name);
  for (size_t p = 0; p < mesh.primitives.size(); ++p) {
    const tinygltf::Primitive& prim = mesh.primitives[p];
    const std::string what = "mesh '" + mesh.name + "' primitive " + std::to_string(p);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      Warn(file_ + ": " + what + " is not made of triangles; skipped");
      continue;
    }
    auto attribute = [&](const char* name) {
      const auto it = prim.attributes.find(name);
      return it == prim.attributes.end() ? -1 : it->second;
    };
    if (attribute("POSITION") < 0) {  // valid glTF (an extension may supply the positions)
      Warn(file_ + ": " + what + " has no POSITION attribute; skipped");
      continue;
    }

    PrimitiveData data;
    auto toVec3 = [](const std::vector<float>& f) {
      std::vector<Vec3f> v(f.size() / 3);
      for (size_t i = 0; i < v.size(); ++i) v[i] = {f[3 * i], f[3 * i + 1], f[3 * i + 2]};
      return v;
    };
    auto toVec2 = [](const std::vector<float>& f) {
      std::vector<Vec2f> v(f.size() / 2);
      for (size_t i = 0; i < v.size(); ++i) v[i] = {f[2 * i], f[2 * i + 1]};
      return v;
    };
    data.positions = toVec3(accessors_.Floats(attribute("POSITION"), 3, what + " POSITION"));
    if (attribute("NORMAL") >= 0) data.normals = toVec3(accessors_.Floats(attribute("NORMAL"), 3, what + " NORMAL"));
    if (attribute("TEXCOORD_0") >= 0)
      data.uv0 = toVec2(accessors_.Floats(attribute("TEXCOORD_0"), 2, what + " TEXCOORD_0"));
    if (attribute("TEXCOORD_1") >= 0)
      data.uv1 = toVec2(accessors_.Floats(attribute("TEXCOORD_1"), 2, what + " TEXCOORD_1"));
    if (attribute("TANGENT") >= 0) {
      const std::vector<float> t = accessors_.Floats(attribute("TANGENT"), 4, what + " TANGENT");
      for (size_t i = 0; i + 3 < t.size(); i += 4) {
        const Vec3f v{t[i], t[i + 1], t[i + 2]};
        if (!IsFinite(v) || !std::isfinite(t[i + 3])) Fail(what + ": tangent is not finite");
        data.tangents.push_back(v);
        data.bitangentSigns.push_back(t[i + 3]);
      }
    }

    // Indices, then strips and fans unrolled into triangle lists.
    std::vector<uint32_t> raw;
    if (prim.indices >= 0) raw = accessors_.Indices(prim.indices, data.positions.size(), what + " indices");
    else
      for (uint32_t i = 0; i < data.positions.size(); ++i) raw.push_back(i);
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (raw.size() % 3 != 0) Fail(what + ": triangle index count is not a multiple of 3");
      data.indices = std::move(raw);
    } else {
      for (size_t i = 2; i < raw.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN) data.indices.insert(data.indices.end(), {raw[0], raw[i - 1], raw[i]});
        else if (i % 2 == 0) data.indices.insert(data.indices.end(), {raw[i - 2], raw[i - 1], raw[i]});
        else data.indices.insert(data.indices.end(), {raw[i - 1], raw[i - 2], raw[i]});
      }
    }

    if (prim.material >= int(model_.materials.size())) Fail(what + ": material index out of range");
    const uint32_t material = prim.material < 0 ? uint32_t(scene.materials.size() - 1) : uint32_t(prim.material);
    droppedTriangles_ += AppendPrimitive(scene, data, worldFromObject, material, object, file_, what);
  }
}

void GltfReader::VisitNode(Scene& scene, int nodeIndex, const Transform& parent, std::vector<int>& path) {
  if (nodeIndex < 0 || nodeIndex >= int(model_.nodes.size()))
    Fail("node index " + std::to_string(nodeIndex) + " out of range");
  for (int p : path)
    if (p == nodeIndex) Fail("node hierarchy has a cycle through node " + std::to_string(nodeIndex));
  const tinygltf::Node& node = model_.nodes[nodeIndex];
  Transform local;
  if (node.matrix.size() == 16) {
    local = Transform::FromColumnMajor(node.matrix.data());
  } else {
    const double t[3] = {node.translation.size() == 3 ? node.translation[0] : 0,
                         node.translation.size() == 3 ? node.translation[1] : 0,
                         node.translation.size() == 3 ? node.translation[2] : 0};
    const double r[4] = {node.rotation.size() == 4 ? node.rotation[0] : 0,
                         node.rotation.size() == 4 ? node.rotation[1] : 0,
                         node.rotation.size() == 4 ? node.rotation[2] : 0,
                         node.rotation.size() == 4 ? node.rotation[3] : 1};
    const double s[3] = {node.scale.size() == 3 ? node.scale[0] : 1, node.scale.size() == 3 ? node.scale[1] : 1,
                         node.scale.size() == 3 ? node.scale[2] : 1};
    local = Transform::FromTRS(t, r, s);
  }
  if (!local.IsFinite()) Fail("node " + std::to_string(nodeIndex) + " has a non-finite transform");
  const Transform world = parent * local;
  if (node.mesh >= 0) {
    if (node.mesh >= int(model_.meshes.size())) Fail("node " + std::to_string(nodeIndex) + ": mesh index out of range");
    AddMesh(scene, node, world);
  }
  if (node.camera >= 0) {
    if (node.camera >= int(model_.cameras.size()))
      Fail("node " + std::to_string(nodeIndex) + ": camera index out of range");
    AddCamera(scene, node, world);
  }
  path.push_back(nodeIndex);
  for (int child : node.children) VisitNode(scene, child, world, path);
  path.pop_back();
}

// glTF 2.0 sec. 3.12: a file that requires an extension the loader does not support must
// not be loaded; an extension it merely uses can be ignored (one warning for each).
void GltfReader::CheckExtensions() const {
  for (const std::string& ext : model_.extensionsRequired)
    if (!SupportedExtensions.count(ext)) Fail("requires the unsupported extension " + ext);
  // extensionsUsed should list them all; the objects penumbra reads are searched as well.
  std::set<std::string> used(model_.extensionsUsed.begin(), model_.extensionsUsed.end());
  auto add = [&](const tinygltf::ExtensionMap& extensions) {
    for (const auto& entry : extensions) used.insert(entry.first);
  };
  for (const tinygltf::Material& m : model_.materials) {
    add(m.extensions);
    add(m.pbrMetallicRoughness.extensions);
    add(m.pbrMetallicRoughness.baseColorTexture.extensions);
    add(m.pbrMetallicRoughness.metallicRoughnessTexture.extensions);
    add(m.normalTexture.extensions);
    add(m.occlusionTexture.extensions);
    add(m.emissiveTexture.extensions);
  }
  for (const tinygltf::Texture& t : model_.textures) add(t.extensions);
  for (const tinygltf::Mesh& mesh : model_.meshes) {
    add(mesh.extensions);
    for (const tinygltf::Primitive& p : mesh.primitives) add(p.extensions);
  }
  for (const std::string& ext : used)
    if (!SupportedExtensions.count(ext)) Warn(file_ + ": ignoring the extension " + ext + " (not supported)");
}

Scene GltfReader::Read() {
  CheckExtensions();
  Scene scene;
  scene.sourcePath = file_;
  ReadTextures(scene);
  ReadMaterials(scene);

  std::vector<int> roots;
  if (!model_.scenes.empty()) {
    const int s = model_.defaultScene >= 0 ? model_.defaultScene : 0;
    if (s >= int(model_.scenes.size())) Fail("default scene index out of range");
    roots = model_.scenes[s].nodes;
  } else {
    // No scenes: every node that is nobody's child is a root.
    std::vector<bool> isChild(model_.nodes.size(), false);
    for (const auto& n : model_.nodes)
      for (int c : n.children)
        if (c >= 0 && c < int(isChild.size())) isChild[c] = true;
    for (size_t i = 0; i < model_.nodes.size(); ++i)
      if (!isChild[i]) roots.push_back(int(i));
  }
  // glTF gives a node at most one parent. Without this check a chain of n nodes that
  // each list the next one twice as a child is visited 2^n times and the loader hangs
  // (VisitNode's cycle check does not see it: there is no cycle).
  std::vector<int> parents(model_.nodes.size(), 0);
  for (const auto& n : model_.nodes)
    for (int c : n.children)
      if (c >= 0 && c < int(parents.size()) && ++parents[c] > 1)
        Fail("node " + std::to_string(c) + " has more than one parent (glTF allows one)");
  std::vector<int> path;
  for (int root : roots) VisitNode(scene, root, Transform{}, path);
  if (droppedTriangles_) Warn(file_ + ": dropped " + std::to_string(droppedTriangles_) + " zero-area triangles");
  BuildEmissiveLights(scene, file_);
  return scene;
}

// Checks the GLB container before tinygltf reads it. tinygltf 2.7.0 checks the BIN
// chunk's length against the file without its 8-byte chunk header, so a BIN chunk that
// claims up to 8 bytes more than the file holds is read past the end of the file data;
// and its message for a truncated file is only "Invalid glTF binary.".
void CheckGlbContainer(const std::string& path, const std::vector<unsigned char>& file) {
  auto fail = [&](const std::string& problem) { throw InputError(path, "not a valid GLB file: " + problem); };
  const uint64_t fileSize = file.size();
  auto u32 = [](const unsigned char* b) {  // little-endian, as GLB stores it
    return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
  };
  if (fileSize < 12) fail("truncated: shorter than the 12-byte header");
  const unsigned char* header = file.data();
  if (u32(header) != 0x46546C67) fail("it does not start with 'glTF'");
  const uint64_t length = u32(header + 8);
  if (length > fileSize)
    fail("truncated: the header says " + std::to_string(length) + " bytes, the file has " + std::to_string(fileSize));
  for (uint64_t offset = 12; offset < length;) {
    if (offset + 8 > length) fail("truncated chunk header at byte " + std::to_string(offset));
    const unsigned char* chunk = file.data() + offset;
    const uint64_t chunkLength = u32(chunk);
    const uint32_t type = u32(chunk + 4);
    const std::string name = type == 0x4E4F534A ? "JSON chunk" : (type == 0x004E4942 ? "BIN chunk" : "chunk");
    if (offset + 8 + chunkLength > length)
      fail(name + " of " + std::to_string(chunkLength) + " bytes at byte " + std::to_string(offset) +
           " runs past the end of the file (truncated?)");
    offset += 8 + chunkLength;
  }
}

// An external buffer of a glTF document (glTF 2.0 sec. 3.6.1.1): the file its uri names
// and the bytes it declares.
struct ExternalBuffer {
  int index = 0;
  FileId id;
  uint64_t byteLength = 0;
};

// A uri as tinygltf 2.7.0 decodes it before opening the file (dlib::urldecode: '+' is a
// space, %XX a byte).
std::string DecodeUri(const std::string& uri) {
  auto hex = [](char c) {
    return c >= '0' && c <= '9' ? c - '0'
                                : (c >= 'a' && c <= 'f' ? c - 'a' + 10 : (c >= 'A' && c <= 'F' ? c - 'A' + 10 : 0));
  };
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%' && i + 2 < uri.size()) {
      out += char(hex(uri[i + 1]) << 4 | hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// The JSON of a glTF file: the whole .gltf, or a .glb's JSON chunk (CheckGlbContainer has
// checked its length).
std::string_view GltfJson(const std::vector<unsigned char>& file, bool binary) {
  const char* text = reinterpret_cast<const char*>(file.data());
  if (!binary) return {text, file.size()};
  if (file.size() < 20) return {};
  const uint64_t length =
      uint64_t(file[12]) | uint64_t(file[13]) << 8 | uint64_t(file[14]) << 16 | uint64_t(file[15]) << 24;
  return {text + 20, size_t(std::min<uint64_t>(length, file.size() - 20))};
}

// The document's buffers that are files, in order, found as tinygltf finds them (the uri
// decoded, then beside the glTF file, then in the working folder; the first that exists).
// JSON that tinygltf would refuse yields none: its error is reported, not ours.
std::vector<ExternalBuffer> ExternalBuffers(std::string_view jsonText, const std::string& baseDir) {
  using nlohmann::json;
  // Only the top-level "buffers" are kept, and of a data: URI only its scheme.
  const json::parser_callback_t keepBuffers = [](int depth, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::key && depth == 1) return parsed == "buffers";
    if (event == json::parse_event_t::value && parsed.is_string() &&
        parsed.get_ref<const std::string&>().rfind("data:", 0) == 0)
      parsed = "data:";
    return true;
  };
  const json doc = json::parse(jsonText.begin(), jsonText.end(), keepBuffers, false);
  std::vector<ExternalBuffer> buffers;
  if (!doc.is_object() || !doc.contains("buffers") || !doc["buffers"].is_array()) return buffers;
  for (size_t i = 0; i < doc["buffers"].size(); ++i) {
    const json& b = doc["buffers"][i];
    if (!b.is_object() || !b.contains("uri") || !b["uri"].is_string() || !b.contains("byteLength") ||
        !b["byteLength"].is_number_unsigned())
      continue;
    const std::string uri = DecodeUri(b["uri"].get<std::string>());
    if (uri.empty() || uri.rfind("data:", 0) == 0) continue;
    for (const std::string& folder : {baseDir, std::string(".")}) {
      const std::string path = folder.empty() ? uri : (folder.back() == '/' ? folder + uri : folder + "/" + uri);
      struct stat st {};
      if (::stat(path.c_str(), &st) != 0) continue;
      buffers.push_back({int(i), {st.st_dev, st.st_ino}, b["byteLength"].get<uint64_t>()});
      break;
    }
  }
  return buffers;
}

// tinygltf's file access for the buffers and images a glTF file names: through InputFile,
// so that a FIFO, folder or device is refused (tinygltf's own FileExists fopen()s the path,
// which blocks on a FIFO). A buffer reads its byteLength bytes and no more: glTF 2.0 sec.
// 3.6.1.1 lets the file be longer ("MUST be greater than or equal to"), so a file larger
// than the size cap is fine, and one shorter is an error naming both sizes; anything else
// (an image) is read whole, within the cap. The first error is kept and reported by
// LoadGltf, naming the file.
struct GltfFiles {
  std::vector<ExternalBuffer> buffers;  // not yet read, in the document's order
  std::optional<InputError> error;

  static bool Exists(const std::string& path, void*) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0;
  }
  static std::string Expand(const std::string& path, void*) { return path; }
  static bool Read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* self) {
    auto& files = *static_cast<GltfFiles*>(self);
    try {
      *out = files.ReadFile(path);
      return true;
    } catch (const InputError& e) {
      if (!files.error) files.error = e;
      *err = e.what();
      return false;
    }
  }
  static bool Write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    *err = "penumbra writes no glTF files";
    return false;
  }

  std::vector<unsigned char> ReadFile(const std::string& path) {
    InputFile file(path, AnyFileSize);
    // tinygltf reads the buffers in order, before any image: the first buffer not yet read
    // that names this file is the one asked for.
    const auto buffer =
        std::find_if(buffers.begin(), buffers.end(), [&](const ExternalBuffer& b) { return b.id == file.Id(); });
    if (buffer == buffers.end()) {
      file.CheckSize(MaxInputFileBytes);
      return file.Read(file.Size());
    }
    const ExternalBuffer b = *buffer;
    buffers.erase(buffer);
    const std::string name = "buffer " + std::to_string(b.index);
    const std::string what = name + "'s byteLength of " + ByteCount(b.byteLength);
    if (b.byteLength == 0) throw InputError(path, name + " declares a byteLength of 0 (glTF 2.0 requires at least 1)");
    if (b.byteLength > file.Size()) throw InputError(path, "is " + ByteCount(file.Size()) + ", shorter than " + what);
    if (b.byteLength > MaxInputFileBytes)
      throw InputError(path,
                       what + " is more than the " + ByteCount(MaxInputFileBytes) + " penumbra reads from one file");
    return file.Read(b.byteLength);
  }
};

}  // namespace

Scene LoadGltf(const std::string& path) {
  const std::vector<unsigned char> file = ReadInputFile(path);
  tinygltf::TinyGLTF loader;
  GltfFiles files;
  loader.SetFsCallbacks({GltfFiles::Exists, GltfFiles::Expand, GltfFiles::Read, GltfFiles::Write, &files});
  tinygltf::Model model;
  ImageDecoder images;
  images.model = &model;
  loader.SetImageLoader(ImageDecoder::Decode, &images);
  std::string err, warn;
  // The extension is compared case-insensitively, like LoadScene does (a .GLB file is binary
  // glTF, not JSON).
  const bool binary = LowercaseExtension(path) == ".glb";
  if (binary) CheckGlbContainer(path, file);
  const std::string baseDir = std::filesystem::path(path).parent_path().string();
  files.buffers = ExternalBuffers(GltfJson(file, binary), baseDir);
  // MaxInputFileBytes (2 GiB) fits tinygltf's unsigned int length.
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, file.data(), unsigned(file.size()), baseDir)
                         : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(file.data()),
                                                      unsigned(file.size()), baseDir);
  // A buffer or image that is not a readable regular file: the error names it.
  if (files.error) throw InputError(path, files.error->what());
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(path, "not a valid glTF file: " + (err.empty() ? std::string("unknown error") : err));
  }
  return GltfReader(model, path, warn, std::move(images.failures)).Read();
}

}  // namespace penumbra
