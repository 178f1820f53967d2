// Light edits (view/light_edit.h): the identity edit changes nothing, a move or turn moves
// the light and its own triangles only, the radiance is colour x intensity, bad edits throw.

#include <gtest/gtest.h>

#include <cmath>

#include "penumbra/scene/loaders.h"
#include "penumbra/view/light_edit.h"

namespace penumbra {
namespace {

const Scene& Cornell() {
  static const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf");
  return scene;
}

void ExpectNear(Vec3f a, Vec3f b, float tolerance = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

TEST(LightEdit, IdentityChangesNothing) {
  const Scene& loaded = Cornell();
  ASSERT_FALSE(loaded.lights.empty());
  const Scene edited = ApplyLightEdits(loaded, IdentityEdits(loaded));
  ASSERT_EQ(edited.mesh.positions.size(), loaded.mesh.positions.size());
  for (size_t k = 0; k < loaded.mesh.positions.size(); ++k)
    ExpectNear(edited.mesh.positions[k], loaded.mesh.positions[k], 0);
  for (size_t l = 0; l < loaded.lights.size(); ++l) {
    ExpectNear(edited.lights[l].Radiance(), loaded.lights[l].Radiance(), 0);
    EXPECT_TRUE(IsIdentity(IdentityEdit(loaded.lights[l]), loaded.lights[l]));
  }
}

TEST(LightEdit, RadianceIsColourTimesIntensity) {
  const Scene& loaded = Cornell();
  const LightEdit identity = IdentityEdit(loaded.lights[0]);
  EXPECT_FLOAT_EQ(std::max({identity.colour.x, identity.colour.y, identity.colour.z}), 1);
  ExpectNear(identity.colour * identity.intensity, loaded.lights[0].Radiance(), 1e-4f);
  std::vector<LightEdit> edits = IdentityEdits(loaded);
  edits[0].colour = {1, 0.5f, 0.25f};
  edits[0].intensity = 8;
  const Scene edited = ApplyLightEdits(loaded, edits);
  ExpectNear(edited.lights[0].Radiance(), {8, 4, 2}, 0);
  // Colour alone keeps the geometry.
  for (size_t k = 0; k < loaded.mesh.positions.size(); ++k)
    ExpectNear(edited.mesh.positions[k], loaded.mesh.positions[k], 0);
}

TEST(LightEdit, MoveAndTurnMoveTheLightAndItsTrianglesOnly) {
  const Scene& loaded = Cornell();
  std::vector<LightEdit> edits = IdentityEdits(loaded);
  edits[0].translation = {0.1f, -0.2f, 0.05f};
  edits[0].yawDegrees = 30;
  edits[0].pitchDegrees = 20;
  edits[0].scale = 0.5f;
  const Scene edited = ApplyLightEdits(loaded, edits);
  const AreaLight &before = loaded.lights[0], &after = edited.lights[0];
  ExpectNear(after.Centroid(), before.Centroid() + edits[0].translation, 1e-4f);
  EXPECT_NEAR(after.Area(), before.Area() * 0.25f, 1e-4f * before.Area());
  // The normal turned by the pitch and yaw (a rotation keeps angles between vertices).
  ExpectNear(after.Normal(), EditedPoint(LightEdit{Vec3f{0}, 30, 20, 1, Vec3f{1}, 1}, Vec3f{0}, before.Normal()),
             1e-4f);
  // The light's triangles lie in the moved light's plane; every other triangle is where it was.
  const TriangleMesh &m0 = loaded.mesh, &m1 = edited.mesh;
  int lightTriangles = 0;
  for (size_t t = 0; t < m0.TriangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3f p0 = m0.positions[m0.indices[3 * t + k]], p1 = m1.positions[m1.indices[3 * t + k]];
      if (m0.triangleLight[t] == 0) {
        EXPECT_NEAR(Dot(p1 - after.Centroid(), after.Normal()), 0, 1e-4f);
        ExpectNear(p1, EditedPoint(edits[0], before.Centroid(), p0), 1e-5f);
        lightTriangles += k == 0;
      } else {
        ExpectNear(p1, p0, 0);
      }
    }
  EXPECT_GT(lightTriangles, 0);
}

TEST(LightEdit, SharedVerticesAreCopiedBeforeTheyMove) {
  // A light quad sharing an edge with a floor quad: moving the light leaves the floor whole.
  Scene scene;
  scene.materials.push_back(Material{});
  TriangleMesh& m = scene.mesh;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}, {2, 0, 0}, {2, 0, 1}};
  m.normals.assign(6, {0, 1, 0});
  m.tangents.assign(6, {1, 0, 0});
  m.bitangentSigns.assign(6, 1);
  m.uv0.assign(6, {0, 0});
  m.uv1.assign(6, {0, 0});
  m.indices = {0, 2, 1, 0, 3, 2, 1, 2, 5, 1, 5, 4};  // light: 0-3; floor: 1, 2, 4, 5
  m.triangleMaterial.assign(4, 0);
  m.triangleObject.assign(4, 0);
  m.triangleLight = {0, 0, -1, -1};
  scene.lights.emplace_back(std::vector<Vec3f>{{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}, Vec3f(1), false);
  scene.ComputeBounds();
  std::vector<LightEdit> edits = IdentityEdits(scene);
  edits[0].translation = {0, 1, 0};
  const Scene edited = ApplyLightEdits(scene, edits);
  for (int k = 6; k < 12; ++k) EXPECT_EQ(edited.mesh.positions[edited.mesh.indices[k]].y, 0);  // the floor
  for (int k = 0; k < 6; ++k) EXPECT_EQ(edited.mesh.positions[edited.mesh.indices[k]].y, 1);   // the light
  EXPECT_EQ(edited.mesh.positions.size(), 8u);  // vertices 1 and 2 copied
  EXPECT_EQ(edited.mesh.normals.size(), 8u);
}

TEST(LightEdit, ImpossibleEditsThrow) {
  const Scene& loaded = Cornell();
  std::vector<LightEdit> edits = IdentityEdits(loaded);
  edits[0].scale = 0;
  EXPECT_THROW(ApplyLightEdits(loaded, edits), std::invalid_argument);
  edits[0].scale = 1;
  edits[0].intensity = -1;
  EXPECT_THROW(ApplyLightEdits(loaded, edits), std::invalid_argument);
  edits[0].intensity = NAN;
  EXPECT_THROW(ApplyLightEdits(loaded, edits), std::invalid_argument);
  EXPECT_THROW(ApplyLightEdits(loaded, {}), std::invalid_argument);
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

TEST(LightEdit, PickFindsTheNearestEditedLight) {
  Scene scene;
  scene.lights.emplace_back(std::vector<Vec3f>{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, Vec3f(1), false, "far");
  scene.lights.emplace_back(std::vector<Vec3f>{{-1, -1, 2}, {1, -1, 2}, {1, 1, 2}, {-1, 1, 2}}, Vec3f(1), false,
                            "near");
  std::vector<LightEdit> edits = IdentityEdits(scene);
  const Vec3f eye{0, 0, 5}, down{0, 0, -1};
  EXPECT_EQ(PickLight(scene, edits, eye, down), 1);
  edits[1].translation = {3, 0, 0};  // moved out of the way
  EXPECT_EQ(PickLight(scene, edits, eye, down), 0);
  EXPECT_EQ(PickLight(scene, edits, eye, {0, 0, 1}), -1);
}

}  // namespace
}  // namespace penumbra
