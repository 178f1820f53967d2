// penumbra's JSON scene file (docs/scenes.md). Example:
// {
//   "mesh": "room.gltf",
//   "camera": {"eye": [0, 1, 3], "target": [0, 1, 0], "up": [0, 1, 0], "yfov_deg": 40},
//   "resolution": [640, 480],
//   "replace_lights": false,
//   "lights": [
//     {"type": "quad", "center": [0, 2, 0], "edge_u": [0.5, 0, 0], "edge_v": [0, 0, 0.5], "radiance": [10, 10, 10]},
//     {"type": "quad", "corner": [2, 2, 0], "edge_u": [0, 0, 1], "edge_v": [1, 0, 0], "radiance": [4, 4, 4],
//      "texture": "window.png"},
//     {"type": "polygon", "vertices": [[0, 2, 0], [1, 2, 0], [0, 2, 1]], "radiance": [5, 5, 5], "two_sided": true},
//     {"type": "disk", "center": [1, 2, 0], "normal": [0, -1, 0], "radius": 0.3, "radiance": [8, 8, 8]},
//     {"type": "sphere", "center": [-1, 1, 0], "radius": 0.2, "radiance": [20, 20, 20]},
//     {"type": "tube", "p0": [-1, 2, -1], "p1": [1, 2, -1], "radius": 0.05, "radiance": [30, 30, 30]}
//   ]
// }

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "penumbra/image/image_io.h"
#include "penumbra/scene/light_surface.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/scene/mesh_builder.h"
#include "penumbra/util/error.h"
#include "penumbra/util/input_file.h"
#include "penumbra/util/path.h"

namespace penumbra {

namespace {

using nlohmann::json;

class JsonSceneReader {
 public:
  explicit JsonSceneReader(std::string file) : file_(std::move(file)) {}
  Scene Read();

 private:
  [[noreturn]] void Fail(const std::string& problem) const { throw InputError(file_, problem); }
  Vec3f ReadVec3(const json& j, const std::string& what) const;
  float ReadPositive(const json& j, const std::string& what) const;
  void CheckKeys(const json& object, const std::vector<std::string>& allowed, const std::string& what) const;
  void AddLight(Scene& scene, const json& j, size_t index) const;
  std::shared_ptr<const LightTexture> ReadLightTexture(const json& j, const std::string& what) const;
  std::string file_;
};

Vec3f JsonSceneReader::ReadVec3(const json& j, const std::string& what) const {
  if (!j.is_array() || j.size() != 3) Fail(what + " must be an array of 3 numbers");
  Vec3f v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) Fail(what + " must be an array of 3 numbers");
    v[i] = j[i].get<float>();
  }
  if (!IsFinite(v)) Fail(what + " is not finite");
  return v;
}

float JsonSceneReader::ReadPositive(const json& j, const std::string& what) const {
  if (!j.is_number()) Fail(what + " must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || !(v > 0) || v > 1e30) Fail(what + " must be a positive, finite number");
  return float(v);
}

void JsonSceneReader::CheckKeys(const json& object, const std::vector<std::string>& allowed,
                                const std::string& what) const {
  if (!object.is_object()) Fail(what + " must be an object");
  for (const auto& [key, value] : object.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) Fail(what + ": unknown key '" + key + "'");
}

std::shared_ptr<const LightTexture> JsonSceneReader::ReadLightTexture(const json& j, const std::string& what) const {
  if (!j.is_string() || j.get<std::string>().empty()) Fail(what + " must be an image file name (.png or .exr)");
  const std::filesystem::path image = std::filesystem::path(file_).parent_path() / j.get<std::string>();
  const std::string extension = LowercaseExtension(image);
  if (extension != ".png" && extension != ".exr") Fail(what + ": '" + image.string() + "' is not a .png or .exr file");
  try {
    const Image pixels = ReadImage(image.string());
    std::vector<Vec3f> texels;
    for (int y = 0; y < pixels.Height(); ++y)
      for (int x = 0; x < pixels.Width(); ++x) texels.push_back(pixels.Rgb(x, y));
    return std::make_shared<const LightTexture>(pixels.Width(), pixels.Height(), std::move(texels));
  } catch (const std::exception& e) {
    Fail(what + ": " + e.what());
  }
}

void JsonSceneReader::AddLight(Scene& scene, const json& j, size_t index) const {
  const std::string what = "lights[" + std::to_string(index) + "]";
  if (!j.is_object()) Fail(what + " must be an object");
  if (!j.contains("type") || !j["type"].is_string())
    Fail(what + ": needs a \"type\" (quad, polygon, disk, sphere or tube)");
  const std::string type = j["type"];
  if (type != "quad" && j.is_object() && j.contains("texture")) Fail(what + ": only a quad light takes a \"texture\"");
  if (type == "quad")
    CheckKeys(j, {"type", "name", "corner", "center", "edge_u", "edge_v", "radiance", "two_sided", "texture"}, what);
  else if (type == "polygon") CheckKeys(j, {"type", "name", "vertices", "radiance", "two_sided"}, what);
  else if (type == "disk") CheckKeys(j, {"type", "name", "center", "normal", "radius", "radiance", "two_sided"}, what);
  else if (type == "sphere") CheckKeys(j, {"type", "name", "center", "radius", "radiance"}, what);
  else if (type == "tube") CheckKeys(j, {"type", "name", "p0", "p1", "radius", "radiance"}, what);
  else Fail(what + ": unknown light type '" + type + "' (quad, polygon, disk, sphere or tube)");
  auto need = [&](const char* key) -> const json& {
    if (!j.contains(key)) Fail(what + ": a " + type + " light needs \"" + key + "\"");
    return j[key];
  };
  std::vector<Vec3f> vertices;
  if (type == "quad") {
    if (!j.contains("edge_u") || !j.contains("edge_v")) Fail(what + ": a quad needs edge_u and edge_v");
    const Vec3f eu = ReadVec3(j["edge_u"], what + ".edge_u"), ev = ReadVec3(j["edge_v"], what + ".edge_v");
    Vec3f corner;
    if (j.contains("corner") == j.contains("center")) Fail(what + ": a quad needs exactly one of corner and center");
    if (j.contains("corner")) corner = ReadVec3(j["corner"], what + ".corner");
    else corner = ReadVec3(j["center"], what + ".center") - (eu + ev) * 0.5f;
    // Emits along edge_u x edge_v.
    vertices = {corner, corner + eu, corner + eu + ev, corner + ev};
  } else if (type == "polygon") {
    if (!j.contains("vertices") || !j["vertices"].is_array()) Fail(what + ": a polygon needs a vertices array");
    for (size_t i = 0; i < j["vertices"].size(); ++i)
      vertices.push_back(ReadVec3(j["vertices"][i], what + ".vertices[" + std::to_string(i) + "]"));
  }
  const Vec3f radiance = ReadVec3(need("radiance"), what + ".radiance");
  bool twoSided = false;
  if (j.contains("two_sided")) {
    if (!j["two_sided"].is_boolean()) Fail(what + ".two_sided must be true or false");
    twoSided = j["two_sided"];
  }
  std::string name = "json-light" + std::to_string(index);
  if (j.contains("name")) {
    if (!j["name"].is_string()) Fail(what + ".name must be a string");
    name = j["name"];
  }
  std::optional<AreaLight> light;
  try {
    if (type == "disk")
      light = AreaLight::Disk(ReadVec3(need("center"), what + ".center"), ReadVec3(need("normal"), what + ".normal"),
                              ReadPositive(need("radius"), what + ".radius"), radiance, twoSided, name);
    else if (type == "tube")
      light = AreaLight::Tube(ReadVec3(need("p0"), what + ".p0"), ReadVec3(need("p1"), what + ".p1"),
                              ReadPositive(need("radius"), what + ".radius"), radiance, name);
    else if (type == "sphere")
      light = AreaLight::Sphere(ReadVec3(need("center"), what + ".center"),
                                ReadPositive(need("radius"), what + ".radius"), radiance, name);
    else light = AreaLight(vertices, radiance, twoSided, name);
    if (j.contains("texture")) light->SetTexture(ReadLightTexture(j["texture"], what + ".texture"));
  } catch (const std::invalid_argument& e) {
    Fail(what + ": " + e.what());
  }

  // The light is also geometry: the camera sees it and it blocks other lights.
  AddExplicitLight(scene, std::move(*light), file_);
}

Scene JsonSceneReader::Read() {
  const std::string text = ReadInputText(file_);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    Fail(std::string("not valid JSON: ") + e.what());
  }
  CheckKeys(root, {"mesh", "camera", "resolution", "lights", "replace_lights", "comment"}, "scene");

  Scene scene;
  if (root.contains("mesh")) {
    if (!root["mesh"].is_string()) Fail("\"mesh\" must be a file name");
    const std::filesystem::path mesh = std::filesystem::path(file_).parent_path() / root["mesh"].get<std::string>();
    // The extension is compared case-insensitively, as LoadScene does, so that a scene.JSON
    // naming itself is caught (it would recurse until the stack overflowed).
    if (LowercaseExtension(mesh) == ".json") Fail("\"mesh\" must name a glTF or OBJ file, not another JSON scene");
    // Errors in the mesh file also name this scene file (the user may never have typed the
    // mesh's name).
    try {
      scene = LoadScene(mesh.string());
    } catch (const InputError& e) {
      Fail(std::string("\"mesh\": ") + e.what());
    }
  }
  scene.sourcePath = file_;

  if (root.contains("replace_lights")) {
    if (!root["replace_lights"].is_boolean()) Fail("\"replace_lights\" must be true or false");
    if (root["replace_lights"].get<bool>()) {
      // Emissive geometry stays visible but no longer lights the scene.
      scene.lights.clear();
      for (auto& l : scene.mesh.triangleLight) l = -1;
      for (auto& m : scene.materials) m.emission = Vec3f(0);
    }
  }
  if (root.contains("lights")) {
    if (!root["lights"].is_array()) Fail("\"lights\" must be an array");
    for (size_t i = 0; i < root["lights"].size(); ++i) AddLight(scene, root["lights"][i], i);
  }

  if (root.contains("camera")) {
    const json& c = root["camera"];
    CheckKeys(c, {"eye", "target", "up", "yfov_deg", "yfov", "name"}, "camera");
    if (!c.contains("eye") || !c.contains("target")) Fail("camera needs eye and target");
    Camera cam;
    cam.name = c.contains("name") && c["name"].is_string() ? c["name"].get<std::string>() : "json-camera";
    cam.position = ReadVec3(c["eye"], "camera.eye");
    const Vec3f target = ReadVec3(c["target"], "camera.target");
    const Vec3f up = c.contains("up") ? ReadVec3(c["up"], "camera.up") : Vec3f{0, 1, 0};
    if (!(Length(target - cam.position) > 0)) Fail("camera eye and target coincide");
    cam.forward = Normalize(target - cam.position);
    const Vec3f right = Cross(cam.forward, up);
    if (!(Length(right) > 1e-6f)) Fail("camera up is parallel to the view direction");
    cam.right = Normalize(right);
    cam.up = Cross(cam.right, cam.forward);
    if (c.contains("yfov_deg") && c["yfov_deg"].is_number()) cam.yfov = c["yfov_deg"].get<float>() * 3.14159265f / 180;
    else if (c.contains("yfov") && c["yfov"].is_number()) cam.yfov = c["yfov"].get<float>();
    else if (c.contains("yfov_deg") || c.contains("yfov")) Fail("camera yfov must be a number");
    if (!(cam.yfov > 0 && cam.yfov < 3.14159f)) Fail("camera yfov must be between 0 and 180 degrees");
    // The JSON camera comes first: it is the default.
    scene.cameras.insert(scene.cameras.begin(), cam);
  }
  if (root.contains("resolution")) {
    const json& r = root["resolution"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number_integer() || !r[1].is_number_integer())
      Fail("\"resolution\" must be [width, height]");
    // Read as 64-bit: converting straight to int would wrap 4294967297 round to 1.
    const int64_t w = r[0].get<int64_t>(), h = r[1].get<int64_t>();
    if (w < 1 || h < 1 || w > 16384 || h > 16384) Fail("resolution must be between 1 and 16384 pixels a side");
    scene.resolution = std::make_pair(int(w), int(h));
  }
  return scene;
}

}  // namespace

Scene LoadJsonScene(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "no such file");
  return JsonSceneReader(path).Read();
}

}  // namespace penumbra
