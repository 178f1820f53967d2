// Valid glTF that penumbra renders by degrading gracefully (docs/scenes.md, "glTF 2.0"):
// textures that cannot be decoded, KHR_texture_transform, KHR_mesh_quantization,
// EXT_texture_webp, accessors without a bufferView, sparse accessors and unknown
// extensions. Every file is written here, small enough to read in the test.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/test_support.h"
#include "penumbra/image/srgb.h"
#include "penumbra/render/surface.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/error.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kFloat = 5126;

std::string Base64(const std::vector<uint8_t>& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t n = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += digits[n >> 18 & 63];
    out += digits[n >> 12 & 63];
    out += i + 1 < bytes.size() ? digits[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

std::vector<uint8_t> FileBytes(const std::string& path) {
  const std::string s = test::ReadAll(path);
  return {s.begin(), s.end()};
}

// A glTF document with one buffer (written as a data: URI) that bufferViews are appended to.
struct GltfFile {
  json doc = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", json::array()}}}}};
  std::vector<uint8_t> bin;

  // Appends 'values' to the buffer (4-byte aligned) as a new bufferView; returns its index.
  template <typename T>
  int View(const std::vector<T>& values, int byteStride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", values.size() * sizeof(T)}};
    if (byteStride) view["byteStride"] = byteStride;
    bin.resize(bin.size() + values.size() * sizeof(T));
    std::memcpy(bin.data() + bin.size() - values.size() * sizeof(T), values.data(), values.size() * sizeof(T));
    doc["bufferViews"].push_back(view);
    return int(doc["bufferViews"].size()) - 1;
  }
  int Accessor(json accessor) {
    doc["accessors"].push_back(std::move(accessor));
    return int(doc["accessors"].size()) - 1;
  }
  // A mesh of one primitive on a new root node (with 'node' merged into it).
  void AddMesh(json primitive, json node = json::object()) {
    doc["meshes"].push_back(
        {{"name", "mesh" + std::to_string(doc["meshes"].size())}, {"primitives", json::array({primitive})}});
    node["mesh"] = doc["meshes"].size() - 1;
    node["name"] = "node" + std::to_string(doc["nodes"].size());
    doc["nodes"].push_back(node);
    doc["scenes"][0]["nodes"].push_back(doc["nodes"].size() - 1);
  }
  void Write(const std::string& path) {
    if (!bin.empty())
      doc["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + Base64(bin)}}};
    std::ofstream(path) << doc.dump(1);
  }
};

// The triangle most tests use: corners (0,0,0), (1,0,0), (0,1,0), uv = (x, y).
const std::vector<float> kTrianglePositions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
const std::vector<float> kTriangleUvs = {0, 0, 1, 0, 0, 1};

json FloatAccessor(int view, int count, const char* type) {
  return {{"bufferView", view}, {"componentType", kFloat}, {"count", count}, {"type", type}};
}

// The 2x2 tests/data/scenes/checker.png (make_test_scenes.py): top row (255, 128, 0) and
// (0, 64, 255), bottom row (10, 200, 30) and (255, 255, 255) (sRGB).
float SrgbToLinear8(int v) {
  const double c = v / 255.0;
  return float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}
Vec3f Checker(int r, int g, int b) { return {SrgbToLinear8(r), SrgbToLinear8(g), SrgbToLinear8(b)}; }
const Vec3f kTopRight = Checker(0, 64, 255), kBottomLeft = Checker(10, 200, 30);

::testing::AssertionResult Near(Vec3f a, Vec3f b, float tol) {
  if (std::abs(a.x - b.x) <= tol && std::abs(a.y - b.y) <= tol && std::abs(a.z - b.z) <= tol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << a.x << ", " << a.y << ", " << a.z << ") != (" << b.x << ", " << b.y
                                       << ", " << b.z << ")";
}

// The non-empty lines of what 'load' writes to stderr.
std::vector<std::string> StderrLines(const std::function<void()>& load) {
  ::testing::internal::CaptureStderr();
  load();
  const std::string err = ::testing::internal::GetCapturedStderr();
  std::vector<std::string> lines;
  size_t start = 0;
  for (size_t end; (end = err.find('\n', start)) != std::string::npos; start = end + 1)
    if (end > start) lines.push_back(err.substr(start, end - start));
  if (start < err.size()) lines.push_back(err.substr(start));
  return lines;
}

// What the camera sees at barycentrics (u, v) of triangle t, looking down -z.
SurfacePoint SeenAt(const Scene& scene, uint32_t t, float u, float v) {
  const uint32_t* idx = &scene.mesh.indices[3 * t];
  const Vec3f p =
      scene.mesh.positions[idx[0]] * (1 - u - v) + scene.mesh.positions[idx[1]] * u + scene.mesh.positions[idx[2]] * v;
  Ray ray;
  ray.origin = p + Vec3f{0, 0, 1};
  ray.direction = {0, 0, -1};
  RayHit hit;
  hit.t = 1;
  hit.triangle = t;
  hit.u = u;
  hit.v = v;
  return ResolveSurface(scene, ray, hit);
}

// 'file' must fail to load with an InputError naming it and containing 'hint'.
void ExpectError(const std::string& file, const std::string& hint) {
  try {
    const Scene scene = LoadGltf(file);
    ADD_FAILURE() << file << ": loaded " << scene.mesh.TriangleCount() << " triangles instead of failing";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(hint), std::string::npos) << what;
  }
}

class GltfFeatures : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("penumbra_gltf_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // One textured triangle: material 0 reads texture 0 through 'textureInfo' (index 0 added)
  // for every texture slot penumbra reads, unless 'baseColorOnly'.
  GltfFile TexturedTriangle(json textureInfo, bool baseColorOnly = false) {
    GltfFile f;
    const int pos = f.Accessor(FloatAccessor(f.View(kTrianglePositions), 3, "VEC3"));
    const int uv0 = f.Accessor(FloatAccessor(f.View(kTriangleUvs), 3, "VEC2"));
    // TEXCOORD_1 is TEXCOORD_0 mirrored in u.
    const int uv1 = f.Accessor(FloatAccessor(f.View(std::vector<float>{1, 0, 0, 0, 1, 1}), 3, "VEC2"));
    f.AddMesh({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv0}, {"TEXCOORD_1", uv1}}}, {"material", 0}});
    textureInfo["index"] = 0;
    json material = {{"name", "textured"},
                     {"pbrMetallicRoughness",
                      {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}, {"baseColorTexture", textureInfo}}}};
    if (!baseColorOnly) {
      material["pbrMetallicRoughness"]["metallicRoughnessTexture"] = textureInfo;
      material["normalTexture"] = textureInfo;
      material["emissiveTexture"] = textureInfo;
    }
    f.doc["materials"] = {material};
    // Nearest, repeat: every lookup is one texel of the checker.
    f.doc["samplers"] = {{{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 10497}, {"wrapT", 10497}}};
    f.doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
    f.doc["images"] = {{{"uri", "data:image/png;base64," + Base64(FileBytes(test::DataPath("scenes/checker.png")))}}};
    return f;
  }

  fs::path dir_;
};

// ------------------------------------------------------------------------------ textures

TEST_F(GltfFeatures, UndecodableTextureWarnsOnceAndUsesTheFactor) {
  GltfFile f = TexturedTriangle(json::object(), true);
  f.doc["images"] = {{{"uri", "data:image/png;base64," + Base64({'n', 'o', 't', ' ', 'a', ' ', 'P', 'N', 'G'})}}};
  f.Write(Path("bad_image.gltf"));
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(Path("bad_image.gltf")); });
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_NE(lines[0].find(Path("bad_image.gltf")), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("texture 0 ignored"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("could not be decoded"), std::string::npos) << lines[0];
  EXPECT_EQ(scene.mesh.TriangleCount(), 1u);
  EXPECT_TRUE(scene.textures.empty());
  EXPECT_FALSE(scene.materials[0].baseColorTexture.Valid());
  EXPECT_TRUE(Near(SeenAt(scene, 0, 0.25f, 0.25f).albedo, Vec3f(0.5f), 1e-6f));  // the factor alone
}

TEST_F(GltfFeatures, MissingTextureFileWarnsOnceAndUsesTheFactor) {
  // tests/data/broken/missing_texture.gltf names no_such_texture.png, which does not exist.
  const std::string path = test::DataPath("broken/missing_texture.gltf");
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(path); });
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_NE(lines[0].find(path), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("cannot read the file 'no_such_texture.png'"), std::string::npos) << lines[0];
  EXPECT_EQ(scene.mesh.TriangleCount(), 1u);
  EXPECT_FALSE(scene.materials[0].baseColorTexture.Valid());
  EXPECT_TRUE(Near(scene.materials[0].baseColor, Vec3f(1), 0));
}

TEST_F(GltfFeatures, WebpWithFallbackUsesTheFallbackSilently) {
  GltfFile f = TexturedTriangle(json::object(), true);
  // Image 1 is a WebP (a RIFF header penumbra cannot decode); texture 0's source is the PNG.
  f.doc["images"].push_back({{"uri", "texture.webp"}, {"mimeType", "image/webp"}});
  std::ofstream(Path("texture.webp")) << "RIFF....WEBPVP8 (not really)";
  f.doc["textures"][0]["extensions"] = {{"EXT_texture_webp", {{"source", 1}}}};
  f.doc["extensionsUsed"] = {"EXT_texture_webp"};
  f.Write(Path("webp_fallback.gltf"));
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(Path("webp_fallback.gltf")); });
  EXPECT_TRUE(lines.empty()) << ::testing::PrintToString(lines);
  ASSERT_TRUE(scene.materials[0].baseColorTexture.Valid());
  ASSERT_EQ(scene.textures.size(), 1u);
  EXPECT_EQ(scene.textures[0].Width(), 2);
  // uv (0.75, 0.25): the checker's top-right texel, times the factor 0.5.
  EXPECT_TRUE(Near(SeenAt(scene, 0, 0.75f, 0.25f).albedo, kTopRight * 0.5f, 1e-6f));
}

TEST_F(GltfFeatures, DataUriOfAnUnknownTypeWarnsWithoutQuotingIt) {
  GltfFile f = TexturedTriangle(json::object(), true);
  f.doc["images"] = {{{"uri", "data:image/ktx2;base64," + std::string(4000, 'A')}}};
  f.Write(Path("ktx2.gltf"));
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(Path("ktx2.gltf")); });
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_NE(lines[0].find("image 0 is a data: URI of a type penumbra cannot decode"), std::string::npos) << lines[0];
  EXPECT_LT(lines[0].size(), 400u);
  EXPECT_FALSE(scene.materials[0].baseColorTexture.Valid());
}

TEST_F(GltfFeatures, WebpOnlyWarnsOnceAndUsesTheFactor) {
  GltfFile f = TexturedTriangle(json::object(), true);
  f.doc["images"] = {{{"uri", "texture.webp"}, {"mimeType", "image/webp"}}};
  std::ofstream(Path("texture.webp")) << "RIFF....WEBPVP8 (not really)";
  f.doc["textures"] = {{{"extensions", {{"EXT_texture_webp", {{"source", 0}}}}}}};
  f.doc["extensionsUsed"] = {"EXT_texture_webp"};
  f.doc["extensionsRequired"] = {"EXT_texture_webp"};
  f.Write(Path("webp_only.gltf"));
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(Path("webp_only.gltf")); });
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_NE(lines[0].find(Path("webp_only.gltf")), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("EXT_texture_webp"), std::string::npos) << lines[0];
  EXPECT_EQ(scene.mesh.TriangleCount(), 1u);
  EXPECT_FALSE(scene.materials[0].baseColorTexture.Valid());
  EXPECT_TRUE(Near(SeenAt(scene, 0, 0.75f, 0.25f).albedo, Vec3f(0.5f), 1e-6f));
}

TEST_F(GltfFeatures, TexCoordBeyondOneWarnsAndUsesTheFactor) {
  GltfFile f = TexturedTriangle({{"texCoord", 2}}, true);
  f.Write(Path("texcoord2.gltf"));
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(Path("texcoord2.gltf")); });
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_NE(lines[0].find("TEXCOORD_2"), std::string::npos) << lines[0];
  EXPECT_FALSE(scene.materials[0].baseColorTexture.Valid());
}

TEST_F(GltfFeatures, EmbeddedImagePastItsBufferIsAnError) {
  // tinygltf 2.7.0 hands an image's bufferView to the decoder unchecked: penumbra checks it.
  GltfFile f = TexturedTriangle(json::object(), true);
  const int view = f.View(std::vector<uint8_t>{1, 2, 3, 4});
  f.doc["bufferViews"][view]["byteLength"] = 4000;
  f.doc["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
  f.Write(Path("image_past_buffer.gltf"));
  ExpectError(Path("image_past_buffer.gltf"), "bufferView reads past the end of its buffer");
}

// ------------------------------------------------------------------------------ KHR_texture_transform

TEST_F(GltfFeatures, TextureTransformOffsetMovesTheSampledColour) {
  // Offset (0.5, 0): uv (0.25, 0.25), in the top-left texel, samples (0.75, 0.25), the
  // top-right one; uv (0.25, 0.7) in the bottom-left texel samples the bottom-right one.
  GltfFile f = TexturedTriangle({{"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0}}}}}}}, true);
  f.doc["extensionsUsed"] = {"KHR_texture_transform"};
  f.doc["extensionsRequired"] = {"KHR_texture_transform"};
  f.Write(Path("offset.gltf"));
  const Scene scene = LoadGltf(Path("offset.gltf"));
  EXPECT_TRUE(Near(SeenAt(scene, 0, 0.25f, 0.25f).albedo, kTopRight * 0.5f, 1e-6f));
  EXPECT_TRUE(Near(SeenAt(scene, 0, 0.25f, 0.7f).albedo, Checker(255, 255, 255) * 0.5f, 1e-6f));
}

TEST_F(GltfFeatures, TextureTransformRotationScaleOffsetOnEveryTexture) {
  // The extension README's example: offset (0, 1), rotation pi/2, scale 0.5 map the unit
  // square onto the lower-left quadrant: (u, v) -> (0.5 v, 1 - 0.5 u). uv (0.75, 0.25) ->
  // (0.125, 0.625): bottom-left. Rotated the other way it would be (-0.125, 1.375), which
  // repeats to the top-right texel; untransformed it is the top-right texel too.
  const json transform = {{"offset", {0, 1}}, {"rotation", 1.57079632679}, {"scale", {0.5, 0.5}}};
  GltfFile f = TexturedTriangle({{"extensions", {{"KHR_texture_transform", transform}}}});
  f.doc["materials"][0]["emissiveFactor"] = {1, 1, 1};
  f.doc["extensionsUsed"] = {"KHR_texture_transform"};
  f.Write(Path("rotation.gltf"));
  const Scene scene = LoadGltf(Path("rotation.gltf"));
  const Material& m = scene.materials[0];
  for (const TextureRef* ref :
       {&m.baseColorTexture, &m.metallicRoughnessTexture, &m.normalTexture, &m.emissiveTexture}) {
    ASSERT_TRUE(ref->Valid());
    const Vec2f uv = ref->transform.Apply({0.75f, 0.25f});
    EXPECT_NEAR(uv.x, 0.125f, 1e-6f);
    EXPECT_NEAR(uv.y, 0.625f, 1e-6f);
  }
  EXPECT_TRUE(Near(SeenAt(scene, 0, 0.75f, 0.25f).albedo, kBottomLeft * 0.5f, 1e-6f));
  // The emissive texture's mean over the triangle: its transformed uvs lie in the lower-left
  // quadrant, all of it the bottom-left texel, so the light has that texel's colour.
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_TRUE(Near(scene.lights[0].Radiance(), kBottomLeft, 1e-5f));
}

TEST_F(GltfFeatures, TextureTransformTexCoordOverridesTheTextureInfo) {
  // texCoord 1 in the extension wins over the textureInfo's 0. TEXCOORD_1 mirrors u, so
  // barycentrics giving uv0 (0.75, 0.25) give uv1 (0.25, 0.25): the top-left texel.
  GltfFile f =
      TexturedTriangle({{"texCoord", 0}, {"extensions", {{"KHR_texture_transform", {{"texCoord", 1}}}}}}, true);
  f.doc["extensionsUsed"] = {"KHR_texture_transform"};
  f.Write(Path("texcoord_override.gltf"));
  const Scene scene = LoadGltf(Path("texcoord_override.gltf"));
  EXPECT_EQ(scene.materials[0].baseColorTexture.texCoord, 1);
  EXPECT_TRUE(Near(SeenAt(scene, 0, 0.75f, 0.25f).albedo, Checker(255, 128, 0) * 0.5f, 1e-6f));
}

TEST_F(GltfFeatures, TextureTransformWithWrongTypesIsAnError) {
  GltfFile f = TexturedTriangle({{"extensions", {{"KHR_texture_transform", {{"offset", "left"}}}}}}, true);
  f.Write(Path("bad_transform.gltf"));
  try {
    LoadGltf(Path("bad_transform.gltf"));
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("KHR_texture_transform offset must be two numbers"), std::string::npos)
        << e.what();
  }
}

// ------------------------------------------------------------------------------ KHR_mesh_quantization

struct Quantized {
  int componentType;
  bool normalized;
  int maxValue;  // of the integer type: 127, 255, 32767 or 65535
  bool isSigned;
};

template <typename T>
std::vector<T> Quantize(const std::vector<float>& values, float factor, size_t components, size_t paddedTo) {
  std::vector<T> out;
  for (size_t i = 0; i < values.size(); i += components) {
    for (size_t c = 0; c < components; ++c) out.push_back(T(std::lround(values[i + c] * factor)));
    for (size_t c = components; c < paddedTo; ++c) out.push_back(0);  // 4-byte aligned elements
  }
  return out;
}

TEST_F(GltfFeatures, QuantizedPositionsEqualTheFloatOnesWithinTheStep) {
  // A triangle in [-1, 1] (signed types) or [0, 1] (unsigned), quantized to every integer
  // type, normalized (decoded by the glTF 2.0 sec. 3.11 rules) or not (the node's scale
  // 1 / max dequantizes, as optimisers do). World positions must be within half a step.
  const std::vector<float> signedTriangle = {-1, -0.5f, 0.25f, 0.8f, -0.3f, -1, 0.1f, 1, 0.6f};
  const std::vector<float> unsignedTriangle = {0, 0.2f, 0.9f, 1, 0.35f, 0.05f, 0.4f, 1, 0.5f};
  // clang-format off
  const Quantized types[] = {{kByte, true, 127, true},           {kByte, false, 127, true},
                             {kUnsignedByte, true, 255, false},  {kUnsignedByte, false, 255, false},
                             {kShort, true, 32767, true},        {kShort, false, 32767, true},
                             {kUnsignedShort, true, 65535, false}, {kUnsignedShort, false, 65535, false}};
  // clang-format on
  for (const Quantized& q : types) {
    SCOPED_TRACE("componentType " + std::to_string(q.componentType) + (q.normalized ? " normalized" : ""));
    const std::vector<float>& expected = q.isSigned ? signedTriangle : unsignedTriangle;
    GltfFile f;
    int view;
    if (q.componentType == kByte) view = f.View(Quantize<int8_t>(expected, q.maxValue, 3, 4), 4);
    else if (q.componentType == kUnsignedByte) view = f.View(Quantize<uint8_t>(expected, q.maxValue, 3, 4), 4);
    else if (q.componentType == kShort) view = f.View(Quantize<int16_t>(expected, q.maxValue, 3, 4), 8);
    else view = f.View(Quantize<uint16_t>(expected, q.maxValue, 3, 4), 8);
    const int pos = f.Accessor({{"bufferView", view},
                                {"componentType", q.componentType},
                                {"normalized", q.normalized},
                                {"count", 3},
                                {"type", "VEC3"}});
    const float s = q.normalized ? 1 : 1.0f / q.maxValue;
    f.AddMesh({{"attributes", {{"POSITION", pos}}}}, {{"scale", {s, s, s}}});
    f.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
    f.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
    f.Write(Path("quantized.gltf"));
    const Scene scene = LoadGltf(Path("quantized.gltf"));
    ASSERT_EQ(scene.mesh.TriangleCount(), 1u);
    const float halfStep = 0.5f / q.maxValue + 1e-6f;
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(Near(scene.mesh.positions[scene.mesh.indices[k]],
                       {expected[3 * k], expected[3 * k + 1], expected[3 * k + 2]}, halfStep))
          << "corner " << k;
  }
}

TEST_F(GltfFeatures, QuantizedNormalsTangentsAndTexCoords) {
  // Normals and tangents as normalized BYTE / SHORT, texture coordinates as normalized
  // UNSIGNED_SHORT (TEXCOORD_0) and as unnormalized UNSIGNED_BYTE dequantized by
  // KHR_texture_transform's scale (TEXCOORD_1), the way gltfpack writes them.
  GltfFile f;
  const int pos = f.Accessor(FloatAccessor(f.View(kTrianglePositions), 3, "VEC3"));
  const float r = 1 / std::sqrt(2.0f);
  const std::vector<float> normals = {0, 0, 1, 0, r, r, r, 0, r};
  const int nrm = f.Accessor({{"bufferView", f.View(Quantize<int8_t>(normals, 127, 3, 4), 4)},
                              {"componentType", kByte},
                              {"normalized", true},
                              {"count", 3},
                              {"type", "VEC3"}});
  const std::vector<float> tangents = {1, 0, 0, -1, 1, 0, 0, -1, 0, 1, 0, 1};
  const int tan = f.Accessor({{"bufferView", f.View(Quantize<int16_t>(tangents, 32767, 4, 4))},
                              {"componentType", kShort},
                              {"normalized", true},
                              {"count", 3},
                              {"type", "VEC4"}});
  const std::vector<float> uvs = {0.1f, 0.2f, 0.9f, 0.3f, 0.5f, 1};
  const int uv0 = f.Accessor({{"bufferView", f.View(Quantize<uint16_t>(uvs, 65535, 2, 2))},
                              {"componentType", kUnsignedShort},
                              {"normalized", true},
                              {"count", 3},
                              {"type", "VEC2"}});
  const int uv1 = f.Accessor({{"bufferView", f.View(Quantize<uint8_t>(uvs, 200, 2, 4), 4)},
                              {"componentType", kUnsignedByte},
                              {"count", 3},
                              {"type", "VEC2"}});
  f.AddMesh(
      {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TANGENT", tan}, {"TEXCOORD_0", uv0}, {"TEXCOORD_1", uv1}}},
       {"material", 0}});
  const json dequantize = {{"KHR_texture_transform", {{"scale", {1 / 200.0, 1 / 200.0}}}}};
  const json baseColorTexture = {{"index", 0}, {"texCoord", 1}, {"extensions", dequantize}};
  f.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", baseColorTexture}}}}});
  f.doc["textures"] = {{{"source", 0}}};
  f.doc["images"] = {{{"uri", "data:image/png;base64," + Base64(FileBytes(test::DataPath("scenes/checker.png")))}}};
  f.doc["extensionsUsed"] = {"KHR_mesh_quantization", "KHR_texture_transform"};
  f.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
  f.Write(Path("quantized_attributes.gltf"));
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(Path("quantized_attributes.gltf")); });
  EXPECT_TRUE(lines.empty()) << ::testing::PrintToString(lines);
  ASSERT_EQ(scene.mesh.TriangleCount(), 1u);
  const TriangleMesh& m = scene.mesh;
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("corner " + std::to_string(k));
    const uint32_t i = m.indices[k];
    EXPECT_TRUE(Near(m.normals[i], {normals[3 * k], normals[3 * k + 1], normals[3 * k + 2]}, 1.0f / 127));
    // Tangents are made orthogonal to the normal; where they already are, they stay.
    if (k == 0) {
      EXPECT_TRUE(Near(m.tangents[i], {1, 0, 0}, 1.0f / 32767));
    }
    EXPECT_EQ(m.bitangentSigns[i], tangents[4 * k + 3]);
    EXPECT_NEAR(m.uv0[i].x, uvs[2 * k], 0.5f / 65535 + 1e-6f);
    EXPECT_NEAR(m.uv0[i].y, uvs[2 * k + 1], 0.5f / 65535 + 1e-6f);
    // TEXCOORD_1 stays integer in the mesh; the texture transform scales it at lookup.
    const Vec2f uv1Seen = scene.materials[0].baseColorTexture.transform.Apply(m.uv1[i]);
    EXPECT_NEAR(uv1Seen.x, uvs[2 * k], 0.5f / 200 + 1e-6f);
    EXPECT_NEAR(uv1Seen.y, uvs[2 * k + 1], 0.5f / 200 + 1e-6f);
  }
}

// ------------------------------------------------------------------------------ accessors

TEST_F(GltfFeatures, AccessorWithoutBufferViewIsZerosAndSparseOverridesIt) {
  // Primitive 0: POSITION has no bufferView; its sparse values give all three corners (the
  // rest of the base would be zeros). TEXCOORD_0 has no bufferView and no sparse: zeros.
  // Primitive 1: POSITION from a bufferView of three corners with corner 1 replaced
  // sparsely (UNSIGNED_BYTE indices), and indices whose element 2 is replaced sparsely.
  GltfFile f;
  const int sparseIdx = f.View(std::vector<uint16_t>{0, 1, 2, 0});  // 3 used, padded
  const int sparseVal = f.View(std::vector<float>{0, 0, -1, 2, 0, -1, 0, 2, -1});
  const int pos0 = f.Accessor({{"componentType", kFloat},
                               {"count", 4},
                               {"type", "VEC3"},
                               {"sparse",
                                {{"count", 3},
                                 {"indices", {{"bufferView", sparseIdx}, {"componentType", kUnsignedShort}}},
                                 {"values", {{"bufferView", sparseVal}}}}}});
  const int uv0 = f.Accessor({{"componentType", kFloat}, {"count", 4}, {"type", "VEC2"}});
  const int idx0 = f.Accessor({{"bufferView", f.View(std::vector<uint16_t>{0, 1, 2, 0})},
                               {"componentType", kUnsignedShort},
                               {"count", 3},
                               {"type", "SCALAR"}});
  f.AddMesh({{"attributes", {{"POSITION", pos0}, {"TEXCOORD_0", uv0}}}, {"indices", idx0}});

  const int base = f.View(std::vector<float>{0, 0, 5, 9, 9, 9, 0, 1, 5, 7, 7, 7});
  const int oneIdx = f.View(std::vector<uint8_t>{1, 0, 0, 0});
  const int oneVal = f.View(std::vector<float>{1, 0, 5});
  const int pos1 = f.Accessor({{"bufferView", base},
                               {"componentType", kFloat},
                               {"count", 4},
                               {"type", "VEC3"},
                               {"sparse",
                                {{"count", 1},
                                 {"indices", {{"bufferView", oneIdx}, {"componentType", kUnsignedByte}}},
                                 {"values", {{"bufferView", oneVal}}}}}});
  // Base indices (0, 1, 3); sparse element 2 := 2.
  const int idxBase = f.View(std::vector<uint32_t>{0, 1, 3});
  const int idxSparseIdx = f.View(std::vector<uint32_t>{2});
  const int idxSparseVal = f.View(std::vector<uint32_t>{2});
  const int idx1 = f.Accessor({{"bufferView", idxBase},
                               {"componentType", 5125},
                               {"count", 3},
                               {"type", "SCALAR"},
                               {"sparse",
                                {{"count", 1},
                                 {"indices", {{"bufferView", idxSparseIdx}, {"componentType", 5125}}},
                                 {"values", {{"bufferView", idxSparseVal}}}}}});
  f.AddMesh({{"attributes", {{"POSITION", pos1}}}, {"indices", idx1}});
  f.Write(Path("sparse.gltf"));
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(Path("sparse.gltf")); });
  EXPECT_TRUE(lines.empty()) << ::testing::PrintToString(lines);
  ASSERT_EQ(scene.mesh.TriangleCount(), 2u);
  const TriangleMesh& m = scene.mesh;
  const Vec3f first[3] = {{0, 0, -1}, {2, 0, -1}, {0, 2, -1}};
  const Vec3f second[3] = {{0, 0, 5}, {1, 0, 5}, {0, 1, 5}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(Near(m.positions[m.indices[k]], first[k], 0)) << "corner " << k;
    EXPECT_EQ(m.uv0[m.indices[k]].x, 0.0f);
    EXPECT_EQ(m.uv0[m.indices[k]].y, 0.0f);
    EXPECT_TRUE(Near(m.positions[m.indices[3 + k]], second[k], 0)) << "corner " << k;
  }
}

TEST_F(GltfFeatures, BrokenSparseAccessorsAreErrors) {
  auto write = [&](const std::string& name, int sparseCount, uint16_t index, size_t count) {
    GltfFile f;
    const int idx = f.View(std::vector<uint16_t>{index, 0});
    const int val = f.View(std::vector<float>{0, 0, 0});
    const int pos = f.Accessor({{"componentType", kFloat},
                                {"count", count},
                                {"type", "VEC3"},
                                {"sparse",
                                 {{"count", sparseCount},
                                  {"indices", {{"bufferView", idx}, {"componentType", kUnsignedShort}}},
                                  {"values", {{"bufferView", val}}}}}});
    f.AddMesh({{"attributes", {{"POSITION", pos}}}});
    f.Write(Path(name));
    return Path(name);
  };
  ExpectError(write("index.gltf", 1, 7, 3), "sparse index 7 out of range (3 elements)");
  ExpectError(write("count.gltf", 4, 0, 3), "sparse count 4 is not between 1 and the accessor's count");
  ExpectError(write("values.gltf", 2, 0, 3), "sparse values: accessor reads past the end of its buffer");
  // Without a bufferView, a count in the JSON must not become gigabytes of zeros.
  ExpectError(write("huge.gltf", 1, 0, size_t(1) << 40), "without a bufferView");
}

TEST_F(GltfFeatures, PrimitiveWithoutPositionsIsSkippedWithAWarning) {
  GltfFile f = TexturedTriangle(json::object(), true);
  f.AddMesh({{"attributes", {{"TEXCOORD_0", 1}}}});
  f.Write(Path("no_position.gltf"));
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(Path("no_position.gltf")); });
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_NE(lines[0].find("mesh 'mesh1' primitive 0 has no POSITION attribute; skipped"), std::string::npos)
      << lines[0];
  EXPECT_EQ(scene.mesh.TriangleCount(), 1u);
}

// ------------------------------------------------------------------------------ extensions

TEST_F(GltfFeatures, UnknownOptionalExtensionsWarnOnceEach) {
  GltfFile f = TexturedTriangle(json::object(), true);
  f.doc["materials"][0]["extensions"] = {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1}}}};
  f.doc["meshes"][0]["extensions"] = {{"EXT_penumbra_mesh_thing", json::object()}};
  f.doc["materials"].push_back({{"name", "second"}, {"extensions", {{"KHR_materials_clearcoat", json::object()}}}});
  f.doc["extensionsUsed"] = {"KHR_materials_clearcoat"};  // the mesh extension is not even listed
  f.Write(Path("unknown.gltf"));
  Scene scene;
  const auto lines = StderrLines([&] { scene = LoadGltf(Path("unknown.gltf")); });
  ASSERT_EQ(lines.size(), 2u) << ::testing::PrintToString(lines);
  for (const std::string& line : lines) EXPECT_NE(line.find(Path("unknown.gltf")), std::string::npos) << line;
  EXPECT_NE(lines[0].find("ignoring the extension EXT_penumbra_mesh_thing"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("ignoring the extension KHR_materials_clearcoat"), std::string::npos) << lines[1];
  EXPECT_EQ(scene.mesh.TriangleCount(), 1u);
  EXPECT_TRUE(scene.materials[0].baseColorTexture.Valid());
  EXPECT_TRUE(Near(scene.materials[0].baseColor, Vec3f(0.5f), 0));
}

TEST_F(GltfFeatures, UnknownRequiredExtensionIsAnErrorNamingIt) {
  GltfFile f = TexturedTriangle(json::object(), true);
  f.doc["materials"][0]["extensions"] = {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1}}}};
  f.doc["extensionsUsed"] = {"KHR_materials_clearcoat", "KHR_texture_transform"};
  f.doc["extensionsRequired"] = {"KHR_materials_clearcoat", "KHR_texture_transform"};
  f.Write(Path("required.gltf"));
  ExpectError(Path("required.gltf"), "requires the unsupported extension KHR_materials_clearcoat");
}

}  // namespace
}  // namespace penumbra
