// Scene loaders on valid and broken input. The data comes from tests/data/make_test_scenes.py,
// whose comments work out every expected number used here.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <typeinfo>
#include <vector>

#include "../support/test_support.h"
#include "penumbra/scene/light_surface.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/scene/texture.h"
#include "penumbra/util/error.h"

namespace penumbra {
namespace {

using test::DataPath;

constexpr float kTol = 1e-5f;

::testing::AssertionResult Near(Vec3f actual, Vec3f expected, float tol = kTol) {
  if (std::abs(actual.x - expected.x) <= tol && std::abs(actual.y - expected.y) <= tol &&
      std::abs(actual.z - expected.z) <= tol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << actual.x << ", " << actual.y << ", " << actual.z << ") != ("
                                       << expected.x << ", " << expected.y << ", " << expected.z << ")";
}

// The sRGB decoding written out independently of penumbra's table.
float Srgb8ToLinear(int v) {
  const double c = v / 255.0;
  return float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}

int ObjectIndex(const Scene& scene, const std::string& name) {
  for (size_t i = 0; i < scene.objectNames.size(); ++i)
    if (scene.objectNames[i] == name) return int(i);
  ADD_FAILURE() << "no object named " << name;
  return -1;
}

int MaterialIndex(const Scene& scene, const std::string& name) {
  for (size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].name == name) return int(i);
  ADD_FAILURE() << "no material named " << name;
  return -1;
}

std::vector<size_t> TrianglesOf(const Scene& scene, int object) {
  std::vector<size_t> out;
  for (size_t t = 0; t < scene.mesh.TriangleCount(); ++t)
    if (int(scene.mesh.triangleObject[t]) == object) out.push_back(t);
  return out;
}

// The distinct corner positions of an object's triangles.
std::vector<Vec3f> CornersOf(const Scene& scene, const std::string& object) {
  std::vector<Vec3f> out;
  for (size_t t : TrianglesOf(scene, ObjectIndex(scene, object)))
    for (int k = 0; k < 3; ++k) {
      const Vec3f p = scene.mesh.positions[scene.mesh.indices[3 * t + k]];
      bool seen = false;
      for (const Vec3f& q : out) seen = seen || Near(p, q, 1e-6f);
      if (!seen) out.push_back(p);
    }
  return out;
}

::testing::AssertionResult HasCorner(const std::vector<Vec3f>& corners, Vec3f p) {
  for (const Vec3f& c : corners)
    if (Near(c, p)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "no corner at (" << p.x << ", " << p.y << ", " << p.z << ")";
}

// Mesh invariants every loader must keep.
void ExpectConsistentMesh(const Scene& scene) {
  const TriangleMesh& m = scene.mesh;
  const size_t v = m.VertexCount(), t = m.TriangleCount();
  EXPECT_EQ(m.indices.size(), 3 * t);
  EXPECT_EQ(m.normals.size(), v);
  EXPECT_EQ(m.tangents.size(), v);
  EXPECT_EQ(m.bitangentSigns.size(), v);
  EXPECT_EQ(m.uv0.size(), v);
  EXPECT_EQ(m.uv1.size(), v);
  EXPECT_EQ(m.triangleMaterial.size(), t);
  EXPECT_EQ(m.triangleObject.size(), t);
  EXPECT_EQ(m.triangleLight.size(), t);
  for (uint32_t i : m.indices) EXPECT_LT(i, v);
  for (uint32_t mat : m.triangleMaterial) EXPECT_LT(mat, scene.materials.size());
  for (uint32_t obj : m.triangleObject) EXPECT_LT(obj, scene.objectNames.size());
  for (int32_t l : m.triangleLight) EXPECT_TRUE(l >= -1 && l < int32_t(scene.lights.size()));
  for (const Vec3f& n : m.normals) EXPECT_NEAR(Length(n), 1.0f, 1e-4f);
}

// ------------------------------------------------------------------------------ glTF

// Everything hierarchy.gltf and hierarchy.glb must share.
void ExpectHierarchy(const Scene& scene) {
  ExpectConsistentMesh(scene);
  // 2 (indexed quad) + 1 (non-indexed triangle) + 2 (emitter quad).
  ASSERT_EQ(scene.mesh.TriangleCount(), 5u);
  ASSERT_EQ(scene.objectNames.size(), 3u);

  // Indexed quad under root (TRS) and child_matrix (matrix).
  const std::vector<Vec3f> quad = CornersOf(scene, "child_matrix");
  EXPECT_EQ(quad.size(), 4u);
  EXPECT_TRUE(HasCorner(quad, {1, 4, 0}));
  EXPECT_TRUE(HasCorner(quad, {1, 6, 0}));
  EXPECT_TRUE(HasCorner(quad, {-1, 6, 0}));
  EXPECT_TRUE(HasCorner(quad, {-1, 4, 0}));
  for (size_t t : TrianglesOf(scene, ObjectIndex(scene, "child_matrix")))
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(Near(scene.mesh.normals[scene.mesh.indices[3 * t + k]], {0, 0, 1}));

  // Non-indexed triangle without normals, three levels deep: flat normal, corners in order.
  const std::vector<size_t> bare = TrianglesOf(scene, ObjectIndex(scene, "grandchild"));
  ASSERT_EQ(bare.size(), 1u);
  const uint32_t* idx = &scene.mesh.indices[3 * bare[0]];
  EXPECT_TRUE(Near(scene.mesh.positions[idx[0]], {1, 4, -2}));
  EXPECT_TRUE(Near(scene.mesh.positions[idx[1]], {1, 10, -2}));
  EXPECT_TRUE(Near(scene.mesh.positions[idx[2]], {1, 4, 0}));
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(Near(scene.mesh.normals[idx[k]], {1, 0, 0}));

  // Emitter quad, translated.
  const std::vector<Vec3f> lamp = CornersOf(scene, "light");
  EXPECT_EQ(lamp.size(), 4u);
  for (Vec3f p : {Vec3f{-0.5f, 3, -0.5f}, Vec3f{0.5f, 3, -0.5f}, Vec3f{0.5f, 3, 0.5f}, Vec3f{-0.5f, 3, 0.5f}})
    EXPECT_TRUE(HasCorner(lamp, p));

  // Camera under root (T, S) and camera_node (T, R).
  ASSERT_EQ(scene.cameras.size(), 1u);
  const Camera& cam = scene.cameras[0];
  EXPECT_EQ(cam.name, "main");
  EXPECT_TRUE(Near(cam.position, {1, 0, 10}));
  EXPECT_TRUE(Near(cam.forward, {-1, 0, 0}));
  EXPECT_TRUE(Near(cam.up, {0, 1, 0}));
  EXPECT_TRUE(Near(cam.right, {0, 0, -1}));
  EXPECT_FLOAT_EQ(cam.yfov, 0.7f);
  ASSERT_TRUE(cam.aspect.has_value());
  EXPECT_FLOAT_EQ(*cam.aspect, 1.5f);

  // Materials: the three of the file, then the glTF default.
  ASSERT_EQ(scene.materials.size(), 4u);
  const Material& textured = scene.materials[MaterialIndex(scene, "textured")];
  EXPECT_TRUE(Near(textured.baseColor, {1, 1, 1}));
  EXPECT_FLOAT_EQ(textured.metallic, 0.0f);
  EXPECT_FLOAT_EQ(textured.roughness, 0.5f);
  EXPECT_FLOAT_EQ(textured.specular, 1.0f);  // no KHR_materials_specular: the default
  EXPECT_TRUE(textured.doubleSided);
  EXPECT_EQ(textured.baseColorTexture.texture, 0);
  EXPECT_EQ(textured.baseColorTexture.texCoord, 0);
  EXPECT_FALSE(textured.emissiveTexture.Valid());

  const Material& lambert = scene.materials[MaterialIndex(scene, "lambert")];
  EXPECT_TRUE(Near(lambert.baseColor, {0.5f, 0.25f, 0.125f}));
  EXPECT_FLOAT_EQ(lambert.metallic, 0.0f);
  EXPECT_FLOAT_EQ(lambert.roughness, 1.0f);
  EXPECT_FLOAT_EQ(lambert.specular, 0.0f);  // pure Lambert
  EXPECT_TRUE(Near(lambert.emission, {0, 0, 0}));
  EXPECT_FALSE(lambert.doubleSided);
  EXPECT_FALSE(lambert.baseColorTexture.Valid());

  const Material& emitter = scene.materials[MaterialIndex(scene, "emitter")];
  EXPECT_TRUE(Near(emitter.emission, {8, 4, 2}));  // emissiveFactor (1, 0.5, 0.25) x strength 8
  EXPECT_TRUE(Near(emitter.baseColor, {0, 0, 0}));
  EXPECT_FALSE(emitter.doubleSided);

  const Material& fallback = scene.materials.back();
  EXPECT_EQ(fallback.name, "gltf-default");
  EXPECT_TRUE(Near(fallback.baseColor, {1, 1, 1}));
  EXPECT_FLOAT_EQ(fallback.metallic, 1.0f);
  EXPECT_FLOAT_EQ(fallback.roughness, 1.0f);

  // Per-triangle materials follow the objects.
  for (size_t t : TrianglesOf(scene, ObjectIndex(scene, "grandchild")))
    EXPECT_EQ(int(scene.mesh.triangleMaterial[t]), MaterialIndex(scene, "lambert"));

  // The emissive quad (two triangles) is one rectangular light facing along its winding.
  ASSERT_EQ(scene.lights.size(), 1u);
  const AreaLight& light = scene.lights[0];
  EXPECT_EQ(light.Vertices().size(), 4u);
  EXPECT_TRUE(light.IsRectangle());
  EXPECT_TRUE(Near(light.Normal(), {0, -1, 0}));
  EXPECT_TRUE(Near(light.Radiance(), {8, 4, 2}));
  EXPECT_NEAR(light.Area(), 1.0f, 1e-5f);
  EXPECT_FALSE(light.TwoSided());
  EXPECT_TRUE(Near(light.Centroid(), {0, 3, 0}));
  for (const Vec3f& v : light.Vertices()) EXPECT_TRUE(HasCorner(lamp, v));
  for (size_t t = 0; t < scene.mesh.TriangleCount(); ++t) {
    const bool isLamp = int(scene.mesh.triangleObject[t]) == ObjectIndex(scene, "light");
    EXPECT_EQ(scene.mesh.triangleLight[t], isLamp ? 0 : -1) << "triangle " << t;
  }

  // The base colour texture: 2x2, decoded through sRGB at texel centres (nearest, clamp).
  ASSERT_EQ(scene.textures.size(), 1u);
  const Texture& tex = scene.textures[0];
  EXPECT_EQ(tex.Width(), 2);
  EXPECT_EQ(tex.Height(), 2);
  const Texel t00 = tex.Lookup({0.25f, 0.25f}, true);  // top-left: (255, 128, 0, 255)
  EXPECT_NEAR(t00.r, 1.0f, 1e-6f);
  EXPECT_NEAR(t00.g, Srgb8ToLinear(128), 1e-6f);
  EXPECT_NEAR(t00.g, 0.2158605f, 1e-6f);
  EXPECT_NEAR(t00.b, 0.0f, 1e-6f);
  EXPECT_NEAR(t00.a, 1.0f, 1e-6f);
  const Texel t10 = tex.Lookup({0.75f, 0.25f}, true);  // top-right: (0, 64, 255, 255)
  EXPECT_NEAR(t10.r, 0.0f, 1e-6f);
  EXPECT_NEAR(t10.g, Srgb8ToLinear(64), 1e-6f);
  EXPECT_NEAR(t10.b, 1.0f, 1e-6f);
  const Texel t01 = tex.Lookup({0.25f, 0.75f}, true);  // bottom-left: (10, 200, 30, 255)
  EXPECT_NEAR(t01.r, Srgb8ToLinear(10), 1e-6f);
  EXPECT_NEAR(t01.g, Srgb8ToLinear(200), 1e-6f);
  EXPECT_NEAR(t01.b, Srgb8ToLinear(30), 1e-6f);
  const Texel t11 = tex.Lookup({0.75f, 0.75f}, true);  // bottom-right: (255, 255, 255, 128)
  EXPECT_NEAR(t11.g, 1.0f, 1e-6f);
  EXPECT_NEAR(t11.a, 128 / 255.0f, 1e-6f);              // alpha stays linear
  const Texel raw = tex.Lookup({0.25f, 0.25f}, false);  // data textures are not decoded
  EXPECT_NEAR(raw.g, 128 / 255.0f, 1e-6f);
}

TEST(GltfLoader, HierarchyGltf) {
  const Scene scene = LoadGltf(DataPath("scenes/hierarchy.gltf"));
  EXPECT_EQ(scene.sourcePath, DataPath("scenes/hierarchy.gltf"));
  ExpectHierarchy(scene);
}

TEST(GltfLoader, HierarchyGlbMatchesGltf) {
  const Scene glb = LoadGltf(DataPath("scenes/hierarchy.glb"));
  ExpectHierarchy(glb);
  const Scene gltf = LoadGltf(DataPath("scenes/hierarchy.gltf"));
  ASSERT_EQ(glb.mesh.positions.size(), gltf.mesh.positions.size());
  for (size_t i = 0; i < glb.mesh.positions.size(); ++i)
    EXPECT_TRUE(Near(glb.mesh.positions[i], gltf.mesh.positions[i]));
  EXPECT_EQ(glb.mesh.indices, gltf.mesh.indices);
}

TEST(GltfLoader, UpperCaseGlbExtension) {
  // LoadScene lower-cases the extension; LoadGltf must then read the file as binary too.
  const Scene scene = LoadScene(DataPath("scenes/upper_case_ext.GLB"));
  ExpectHierarchy(scene);
}

TEST(GltfLoader, LoadSceneDispatchesAndComputesBounds) {
  const Scene scene = LoadScene(DataPath("scenes/hierarchy.gltf"));
  EXPECT_EQ(scene.mesh.TriangleCount(), 5u);
  EXPECT_TRUE(Near(scene.boundsMin, {-1, 3, -2}));
  EXPECT_TRUE(Near(scene.boundsMax, {1, 10, 0.5f}));
}

TEST(GltfLoader, ZeroAreaEmissiveTriangleIsDroppedWithAWarning) {
  ::testing::internal::CaptureStderr();
  const Scene scene = LoadScene(DataPath("broken/degenerate_emitter.gltf"));
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(scene.mesh.TriangleCount(), 1u);  // only the ordinary triangle
  EXPECT_TRUE(scene.lights.empty());
  for (int32_t l : scene.mesh.triangleLight) EXPECT_EQ(l, -1);
  EXPECT_NE(err.find("degenerate_emitter.gltf"), std::string::npos) << err;
  EXPECT_NE(err.find("dropped 1 zero-area triangle"), std::string::npos) << err;
}

TEST(GltfLoader, TooSmallEmissiveTriangleStaysGeometryButIsNoLight) {
  // Area 5e-14: a valid triangle, but too small for AreaLight to accept as a light.
  ::testing::internal::CaptureStderr();
  const Scene scene = LoadScene(DataPath("broken/sliver_emitter.gltf"));
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(scene.mesh.TriangleCount(), 2u);
  EXPECT_TRUE(scene.lights.empty());
  for (int32_t l : scene.mesh.triangleLight) EXPECT_EQ(l, -1);
  EXPECT_NE(err.find("sliver_emitter.gltf"), std::string::npos) << err;
  EXPECT_NE(err.find("not made a light"), std::string::npos) << err;
}

// ------------------------------------------------------------------------------ OBJ

TEST(ObjLoader, RoomObj) {
  const Scene scene = LoadScene(DataPath("scenes/room.obj"));
  ExpectConsistentMesh(scene);
  // floor quad (2) + panel triangle (1) + lamp quad (2).
  ASSERT_EQ(scene.mesh.TriangleCount(), 5u);
  EXPECT_TRUE(scene.cameras.empty());

  const std::vector<Vec3f> floor = CornersOf(scene, "floor");
  EXPECT_EQ(floor.size(), 4u);
  for (Vec3f p : {Vec3f{-1, 0, -1}, Vec3f{1, 0, -1}, Vec3f{1, 0, 1}, Vec3f{-1, 0, 1}}) EXPECT_TRUE(HasCorner(floor, p));
  for (size_t t : TrianglesOf(scene, ObjectIndex(scene, "floor")))
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = scene.mesh.indices[3 * t + k];
      EXPECT_TRUE(Near(scene.mesh.normals[i], {0, 1, 0}));
      // vt (0,0) at (-1,0,1) becomes glTF uv (0,1): OBJ's v axis is flipped.
      if (Near(scene.mesh.positions[i], {-1, 0, 1})) {
        EXPECT_FLOAT_EQ(scene.mesh.uv0[i].x, 0.0f);
        EXPECT_FLOAT_EQ(scene.mesh.uv0[i].y, 1.0f);
      }
    }

  // Materials: Kd, Pr/Pm (PBR), classic Ks/Ns, Ke; all double-sided; then the fallback.
  ASSERT_EQ(scene.materials.size(), 4u);
  const Material& floorMat = scene.materials[MaterialIndex(scene, "floor")];
  EXPECT_TRUE(Near(floorMat.baseColor, {0.8f, 0.7f, 0.6f}));
  EXPECT_FLOAT_EQ(floorMat.roughness, 0.3f);
  EXPECT_FLOAT_EQ(floorMat.metallic, 0.1f);
  EXPECT_FLOAT_EQ(floorMat.specular, 1.0f);
  EXPECT_TRUE(floorMat.doubleSided);
  ASSERT_TRUE(floorMat.baseColorTexture.Valid());
  const Material& classic = scene.materials[MaterialIndex(scene, "classic")];
  EXPECT_TRUE(Near(classic.baseColor, {0.2f, 0.4f, 0.6f}));
  EXPECT_FLOAT_EQ(classic.metallic, 0.0f);
  EXPECT_FLOAT_EQ(classic.specular, 0.0f);  // Ks black
  EXPECT_NEAR(classic.roughness, std::sqrt(std::sqrt(2.0f / 12.0f)), 1e-6f);
  const Material& lampMat = scene.materials[MaterialIndex(scene, "lamp")];
  EXPECT_TRUE(Near(lampMat.emission, {4, 3, 2}));

  // map_Kd decodes like the glTF texture (stb_image, sRGB at lookup).
  ASSERT_EQ(scene.textures.size(), 1u);
  const Texel t00 = scene.textures[floorMat.baseColorTexture.texture].Lookup({0.25f, 0.25f}, true);
  EXPECT_NEAR(t00.r, 1.0f, 1e-6f);
  EXPECT_NEAR(t00.g, Srgb8ToLinear(128), 1e-6f);
  EXPECT_NEAR(t00.b, 0.0f, 1e-6f);

  // The Ke quad: one rectangular light, facing -Y like its counter-clockwise winding from below.
  ASSERT_EQ(scene.lights.size(), 1u);
  const AreaLight& light = scene.lights[0];
  EXPECT_EQ(light.Vertices().size(), 4u);
  EXPECT_TRUE(light.IsRectangle());
  EXPECT_TRUE(Near(light.Normal(), {0, -1, 0}));
  EXPECT_TRUE(Near(light.Radiance(), {4, 3, 2}));
  EXPECT_NEAR(light.Area(), 0.25f, 1e-6f);
  EXPECT_TRUE(light.TwoSided());  // OBJ materials are double-sided
  for (size_t t : TrianglesOf(scene, ObjectIndex(scene, "lamp"))) EXPECT_EQ(scene.mesh.triangleLight[t], 0);
  for (size_t t : TrianglesOf(scene, ObjectIndex(scene, "floor"))) EXPECT_EQ(scene.mesh.triangleLight[t], -1);
}

// ------------------------------------------------------------------------------ JSON

TEST(JsonScene, OverridesAndAddedLights) {
  const Scene scene = LoadScene(DataPath("scenes/override.json"));
  ExpectConsistentMesh(scene);
  EXPECT_EQ(scene.sourcePath, DataPath("scenes/override.json"));
  // glTF 5 + quad 2 + quad 2 + pentagon 3.
  ASSERT_EQ(scene.mesh.TriangleCount(), 12u);

  // The JSON camera comes first; the file's camera stays behind it.
  ASSERT_EQ(scene.cameras.size(), 2u);
  const Camera& cam = scene.cameras[0];
  EXPECT_EQ(cam.name, "json-cam");
  EXPECT_TRUE(Near(cam.position, {0, 3, 12}));
  EXPECT_TRUE(Near(cam.forward, {0, 0, -1}));
  EXPECT_TRUE(Near(cam.up, {0, 1, 0}));
  EXPECT_TRUE(Near(cam.right, {1, 0, 0}));
  EXPECT_NEAR(cam.yfov, 45 * 3.14159265f / 180, 1e-6f);
  EXPECT_FALSE(cam.aspect.has_value());
  EXPECT_EQ(scene.cameras[1].name, "main");

  ASSERT_TRUE(scene.resolution.has_value());
  EXPECT_EQ(scene.resolution->first, 32);
  EXPECT_EQ(scene.resolution->second, 24);

  // The glTF's merged quad light, then the three JSON lights in file order.
  ASSERT_EQ(scene.lights.size(), 4u);
  EXPECT_TRUE(Near(scene.lights[0].Radiance(), {8, 4, 2}));

  const AreaLight& corner = scene.lights[1];  // corner form
  ASSERT_EQ(corner.Vertices().size(), 4u);
  EXPECT_TRUE(Near(corner.Vertices()[0], {-1, 5, -1}));
  EXPECT_TRUE(Near(corner.Vertices()[1], {1, 5, -1}));
  EXPECT_TRUE(Near(corner.Vertices()[2], {1, 5, 1}));
  EXPECT_TRUE(Near(corner.Vertices()[3], {-1, 5, 1}));
  EXPECT_TRUE(corner.IsRectangle());
  EXPECT_TRUE(Near(corner.Normal(), {0, -1, 0}));  // edge_u x edge_v
  EXPECT_TRUE(Near(corner.Radiance(), {1, 2, 3}));
  EXPECT_NEAR(corner.Area(), 4.0f, 1e-5f);
  EXPECT_FALSE(corner.TwoSided());

  const AreaLight& center = scene.lights[2];  // center form
  ASSERT_EQ(center.Vertices().size(), 4u);
  EXPECT_TRUE(Near(center.Vertices()[0], {3, 1.5f, -0.5f}));
  EXPECT_TRUE(Near(center.Centroid(), {3, 2, 0}));
  EXPECT_TRUE(center.IsRectangle());
  EXPECT_TRUE(Near(center.Normal(), {1, 0, 0}));
  EXPECT_TRUE(center.TwoSided());
  EXPECT_EQ(center.Name(), "side");

  const AreaLight& pentagon = scene.lights[3];
  EXPECT_EQ(pentagon.Vertices().size(), 5u);
  EXPECT_FALSE(pentagon.IsRectangle());
  EXPECT_TRUE(Near(pentagon.Normal(), {0, -1, 0}));  // counter-clockwise seen from below
  EXPECT_TRUE(Near(pentagon.Radiance(), {0.5f, 0.5f, 0.5f}));

  // The added lights are geometry too: their triangles point at them, with an emissive material.
  int perLight[4] = {0, 0, 0, 0};
  for (size_t t = 0; t < scene.mesh.TriangleCount(); ++t) {
    const int32_t l = scene.mesh.triangleLight[t];
    if (l < 0) continue;
    ++perLight[l];
    const Material& m = scene.materials[scene.mesh.triangleMaterial[t]];
    EXPECT_TRUE(Near(m.emission, scene.lights[l].Radiance())) << "triangle " << t;
    EXPECT_EQ(m.doubleSided, scene.lights[l].TwoSided());
    // Every corner lies on its light's plane and the triangle faces the same way.
    const uint32_t* idx = &scene.mesh.indices[3 * t];
    const Vec3f p0 = scene.mesh.positions[idx[0]], p1 = scene.mesh.positions[idx[1]], p2 = scene.mesh.positions[idx[2]];
    EXPECT_GT(Dot(Cross(p1 - p0, p2 - p0), scene.lights[l].Normal()), 0) << "triangle " << t;
  }
  EXPECT_EQ(perLight[0], 2);
  EXPECT_EQ(perLight[1], 2);
  EXPECT_EQ(perLight[2], 2);
  EXPECT_EQ(perLight[3], 3);
}

// A quad's "texture" (relative to the scene file): the light's radiance is its scale times the
// texture, the image upright seen from the emitting side (bottom-left pixel at the corner).
TEST(JsonScene, TexturedQuadLight) {
  const Scene scene = LoadScene(DataPath("scenes/textured_quad.json"));
  ASSERT_EQ(scene.lights.size(), 1u);
  const AreaLight& light = scene.lights[0];
  ASSERT_NE(light.Texture(), nullptr);
  EXPECT_EQ(light.Texture()->Width(), 2);
  EXPECT_EQ(light.TextureCells().size(), 4u);  // a 2 x 2 texture: one cell per texel
  const Vec3f up{0, 1, 0};                     // wi of a point below it, which the light faces
  // u along edge_u (+x), v along edge_v (+z): (0.25, 0.25) is the bottom-left texel (10, 200, 30).
  const Vec3f bottomLeft = light.EmittedFrom({-0.25f, 2, -0.25f}, up);
  EXPECT_NEAR(bottomLeft.y, 3 * Srgb8ToLinear(200), 1e-4f);
  EXPECT_NEAR(light.EmittedFrom({0.25f, 2, 0.25f}, up).z, 3 * Srgb8ToLinear(255), 1e-4f);  // top right
  EXPECT_EQ(MaxComponent(light.EmittedFrom({0.25f, 2, 0.25f}, {0, -1, 0})), 0);               // its back
}

TEST(JsonScene, DiskSphereAndTubeLights) {
  const Scene scene = LoadScene(DataPath("scenes/round_lights.json"));
  ExpectConsistentMesh(scene);
  ASSERT_EQ(scene.lights.size(), 4u);
  const AreaLight& spot = scene.lights[0];
  EXPECT_EQ(spot.Shape(), LightShape::Disk);
  EXPECT_EQ(spot.Name(), "spot");
  EXPECT_TRUE(Near(spot.Centroid(), {0, 2, 0}));
  EXPECT_TRUE(Near(spot.Normal(), {0, -1, 0}));
  EXPECT_NEAR(spot.Radius(), 0.5f, 1e-7f);
  EXPECT_TRUE(Near(spot.Radiance(), {4, 3, 2}));
  EXPECT_FALSE(spot.TwoSided());
  EXPECT_TRUE(scene.lights[1].TwoSided());
  const AreaLight& sphere = scene.lights[2];
  EXPECT_EQ(sphere.Shape(), LightShape::Sphere);
  EXPECT_NEAR(sphere.Radius(), 0.3f, 1e-7f);
  // Their surfaces: inscribed in the shape (on its plane or sphere, within its radius), facing
  // the emitting side, with the light's emissive material.
  const AreaLight& strip = scene.lights[3];
  EXPECT_EQ(strip.Shape(), LightShape::Tube);
  EXPECT_TRUE(Near(strip.End(0), {-1, 2, -1}));
  EXPECT_TRUE(Near(strip.End(1), {1, 2, -1}));
  EXPECT_NEAR(strip.Radius(), 0.05f, 1e-7f);
  size_t perLight[4] = {0, 0, 0, 0};
  for (size_t t = 0; t < scene.mesh.TriangleCount(); ++t) {
    const int32_t l = scene.mesh.triangleLight[t];
    ASSERT_GE(l, 0);
    ++perLight[l];
    const AreaLight& light = scene.lights[l];
    EXPECT_TRUE(Near(scene.materials[scene.mesh.triangleMaterial[t]].emission, light.Radiance()));
    const uint32_t* idx = &scene.mesh.indices[3 * t];
    const Vec3f p0 = scene.mesh.positions[idx[0]], p1 = scene.mesh.positions[idx[1]], p2 = scene.mesh.positions[idx[2]];
    const Vec3f facing = Cross(p1 - p0, p2 - p0), middle = (p0 + p1 + p2) / 3;
    auto centre = [&](Vec3f x) {  // the nearest point of a tube's segment, else the centre
      if (light.Shape() != LightShape::Tube) return light.Centroid();
      const Vec3f a = light.End(0), axis = light.End(1) - a;
      return a + axis * Clamp(Dot(x - a, axis) / LengthSquared(axis), 0, 1);
    };
    for (const Vec3f p : {p0, p1, p2}) EXPECT_LE(Length(p - centre(p)), light.Radius() * (1 + 1e-5f));
    if (!light.Planar()) EXPECT_GT(Dot(facing, middle - centre(middle)), 0) << t;
    else EXPECT_GT(Dot(facing, light.Normal()), 0) << t;
  }
  EXPECT_EQ(perLight[0], size_t(DiskSurfaceSegments));
  EXPECT_EQ(perLight[2], size_t(SphereSurfaceSegments * (SphereSurfaceSegments - 2)));
  EXPECT_EQ(perLight[3], size_t(SphereSurfaceSegments * SphereSurfaceSegments));  // and the side
}

TEST(JsonScene, ReplaceLights) {
  const Scene scene = LoadScene(DataPath("scenes/replace_lights.json"));
  ExpectConsistentMesh(scene);
  EXPECT_EQ(scene.mesh.TriangleCount(), 7u);  // the emitter quad stays as geometry
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_TRUE(Near(scene.lights[0].Normal(), {0, -1, 0}));
  EXPECT_TRUE(Near(scene.materials[MaterialIndex(scene, "emitter")].emission, {0, 0, 0}));
  int lit = 0;
  for (int32_t l : scene.mesh.triangleLight) lit += l == 0;
  EXPECT_EQ(lit, 2);
  ASSERT_EQ(scene.cameras.size(), 1u);  // no JSON camera: the glTF's
  EXPECT_FALSE(scene.resolution.has_value());
}

// ------------------------------------------------------------------------------ broken input

// 'load' must throw InputError whose message names 'file' and contains every hint.
void ExpectInputError(const std::string& name, std::vector<std::string> hints,
                      const std::function<Scene(const std::string&)>& load = LoadScene, const std::string& file = "") {
  const std::string path = DataPath(name);
  const std::string named = file.empty() ? path : DataPath(file);
  try {
    const Scene scene = load(path);
    ADD_FAILURE() << name << ": loaded (" << scene.mesh.TriangleCount() << " triangles) instead of failing";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(named), std::string::npos) << name << ": the message does not name " << named << ": " << what;
    for (const std::string& hint : hints)
      EXPECT_NE(what.find(hint), std::string::npos) << name << ": no '" << hint << "' in: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << name << ": the message should be one line: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": threw a " << typeid(e).name() << " instead of InputError: " << e.what();
  }
}

TEST(BrokenGltf, TruncatedJson) { ExpectInputError("broken/truncated.gltf", {"not a valid glTF file"}); }
TEST(BrokenGltf, TruncatedGlb) {
  ExpectInputError("broken/truncated.glb", {"not a valid GLB file", "truncated", "the header says"});
}
TEST(BrokenGltf, GlbChunkLongerThanFile) {
  ExpectInputError("broken/overlong_bin_chunk.glb", {"BIN chunk", "truncated"});
}
TEST(BrokenGltf, MissingBin) { ExpectInputError("broken/missing_bin.gltf", {"File not found", "does_not_exist.bin"}); }
TEST(BrokenGltf, BufferShorterThanAccessor) {
  ExpectInputError("broken/short_buffer.gltf", {"POSITION", "past the end of its buffer"});
}
TEST(BrokenGltf, AccessorCountOverflow) {
  ExpectInputError("broken/huge_count.gltf", {"POSITION", "past the end of its buffer"});
}
TEST(BrokenGltf, VertexIndexOutOfRange) { ExpectInputError("broken/bad_index.gltf", {"index 7 out of range"}); }
TEST(BrokenGltf, AccessorIndexOutOfRange) {
  ExpectInputError("broken/bad_accessor.gltf", {"POSITION", "accessor index out of range"});
}
TEST(BrokenGltf, NanPosition) { ExpectInputError("broken/nan_position.gltf", {"not finite"}); }
TEST(BrokenGltf, InfPosition) { ExpectInputError("broken/inf_position.gltf", {"not finite"}); }
TEST(BrokenGltf, UnknownRequiredExtension) {
  ExpectInputError("broken/unknown_extension.gltf", {"unsupported extension", "EXT_penumbra_made_up"});
}
TEST(BrokenGltf, NodeCycle) { ExpectInputError("broken/cycle.gltf", {"cycle"}); }
TEST(BrokenGltf, NodeWithTwoParents) { ExpectInputError("broken/shared_child.gltf", {"more than one parent"}); }
TEST(BrokenGltf, EmptyGltf) { ExpectInputError("broken/empty.gltf", {"not a valid glTF file", "empty"}); }
TEST(BrokenGltf, EmptyGlb) { ExpectInputError("broken/empty.glb", {"not a valid GLB file", "truncated"}); }
TEST(BrokenGltf, MissingFile) { ExpectInputError("broken/no_such_file.gltf", {"no such file"}); }

TEST(BrokenObj, FaceIndexOutOfRange) {
  ExpectInputError("broken/bad_face.obj", {"vertex index out of range", "4 vertices"});
}
TEST(BrokenObj, QuadFaceIndexOutOfRange) {
  // tinyobjloader itself drops such a quad with only a warning; the loader must not.
  ExpectInputError("broken/bad_quad_face.obj", {"vertex index out of range", "4 vertices"});
}
TEST(BrokenObj, MissingMtlTexture) {
  ExpectInputError("broken/missing_texture.obj", {"no_such_texture.png", "missing"});
}
TEST(BrokenObj, EmptyObj) { ExpectInputError("broken/empty.obj", {"no triangles"}); }
// tinyobjloader reads "nan" and "inf" as 0 and wraps indices beyond int: each is an error
// naming the file and line.
TEST(BrokenObj, NanVertex) { ExpectInputError("broken/nan_vertex.obj", {"line 3", "'nan' is not a finite number"}); }
TEST(BrokenObj, InfVertex) { ExpectInputError("broken/inf_vertex.obj", {"line 3", "'inf' is not a finite number"}); }
TEST(BrokenObj, HugeFaceIndex) {
  ExpectInputError("broken/huge_face_index.obj", {"line 5", "100000000000000000000", "not an integer"});
}
TEST(BrokenObj, TexcoordIndexOutOfRangeIsAnErrorLikeNormals) {
  ExpectInputError("broken/bad_texcoord_index.obj", {"texture coordinate index out of range"});
}
TEST(BrokenObj, NanEmissionInMtl) {
  ExpectInputError("broken/nan_emission.obj", {"nan_emission.mtl", "line 3", "'nan' is not a finite number"});
}
TEST(BrokenObj, NanDiffuseInMtl) {
  ExpectInputError("broken/nan_diffuse.obj", {"nan_diffuse.mtl", "line 2", "'nan' is not a finite number"});
}

TEST(BrokenJson, NotJson) { ExpectInputError("broken/not_json.json", {"not valid JSON"}); }
TEST(BrokenJson, UnknownKey) { ExpectInputError("broken/unknown_key.json", {"unknown key 'lihgts'"}); }
TEST(BrokenJson, NegativeRadiance) {
  ExpectInputError("broken/negative_radiance.json", {"lights[0]", "radiance must be finite and non-negative"});
}
TEST(BrokenJson, RoundLights) {
  ExpectInputError("broken/sphere_zero_radius.json", {"lights[0].radius", "positive"});
  ExpectInputError("broken/sphere_no_radius.json", {"lights[0]", "needs \"radius\""});
  ExpectInputError("broken/sphere_two_sided.json", {"lights[0]", "unknown key 'two_sided'"});
  ExpectInputError("broken/disk_zero_normal.json", {"lights[0]", "normal must be finite and non-zero"});
  ExpectInputError("broken/disk_negative_radius.json", {"lights[0].radius", "positive"});
  ExpectInputError("broken/disk_huge_center.json", {"lights[0].center", "not finite"});
  ExpectInputError("broken/unknown_light_type.json", {"lights[0]", "unknown light type 'cone'"});
  ExpectInputError("broken/tube_no_length.json", {"lights[0]", "ends must differ"});
}
TEST(BrokenJson, LightTextures) {
  ExpectInputError("broken/texture_missing.json",
                   {"lights[0].texture", DataPath("broken/no_such_texture.png") + ": no such file"});
  ExpectInputError("broken/texture_unreadable.json", {"lights[0].texture", "huge_dimensions.png"});
  ExpectInputError("broken/texture_not_an_image.json", {"lights[0].texture", "scene.fbx", "not a .png or .exr"});
  ExpectInputError("broken/texture_not_a_name.json", {"lights[0].texture must be an image file name"});
  ExpectInputError("broken/texture_on_a_disk.json", {"lights[0]", "only a quad light takes a \"texture\""});
  ExpectInputError("broken/texture_on_a_parallelogram.json",
                   {"lights[0]", "only a rectangle light can have a texture"});
}
TEST(BrokenJson, NonPlanarPolygon) { ExpectInputError("broken/nonplanar_polygon.json", {"lights[0]", "not planar"}); }
TEST(BrokenJson, NonConvexPolygon) { ExpectInputError("broken/nonconvex_polygon.json", {"lights[0]", "not convex"}); }
TEST(BrokenJson, QuadWithCornerAndCenter) {
  ExpectInputError("broken/corner_and_center.json", {"lights[0]", "exactly one of corner and center"});
}
TEST(BrokenJson, MissingMesh) {
  // Names both the scene file and the mesh it could not find.
  ExpectInputError("broken/missing_mesh.json", {"\"mesh\"", DataPath("broken/no_such_mesh.gltf") + ": no such file"});
}
TEST(BrokenJson, ResolutionOutOfRange) {
  ExpectInputError("broken/huge_resolution.json", {"resolution must be between 1 and 16384"});
}
TEST(BrokenJson, SelfReferenceWithUpperCaseExtension) {
  ExpectInputError("broken/self_reference.JSON", {"not another JSON scene"});
}
TEST(BrokenJson, EmptyJson) { ExpectInputError("broken/empty.json", {"not valid JSON"}); }

TEST(BrokenInput, UnknownExtension) { ExpectInputError("broken/scene.fbx", {"unknown scene format '.fbx'"}); }

TEST(BrokenInput, EachLoaderRejectsAMissingFile) {
  ExpectInputError("broken/nothing.gltf", {"no such file"}, LoadGltf);
  ExpectInputError("broken/nothing.obj", {"no such file"}, LoadObj);
  ExpectInputError("broken/nothing.json", {"no such file"}, LoadJsonScene);
}

}  // namespace
}  // namespace penumbra
