#pragma once
// Appends loader output to the scene's world-space triangle mesh: transforms it,
// generates missing normals (flat) and tangents (from uvs), validates every value and
// drops degenerate triangles. Shared by the glTF and OBJ loaders.

#include <string>
#include <vector>

#include "penumbra/math/transform.h"
#include "penumbra/scene/scene.h"

namespace penumbra {

struct PrimitiveData {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;         // empty: generate flat normals
  std::vector<Vec3f> tangents;        // empty: generate from uv0 where needed
  std::vector<float> bitangentSigns;  // with tangents
  std::vector<Vec2f> uv0, uv1;        // may be empty
  std::vector<uint32_t> indices;      // 3 per triangle, each < positions.size()
};

// Throws InputError(file, ...) on non-finite or out-of-range data. Returns the number of
// degenerate (zero-area) triangles dropped.
size_t AppendPrimitive(Scene& scene, const PrimitiveData& data, const Transform& worldFromObject, uint32_t material,
                       uint32_t object, const std::string& file, const std::string& what);

// Makes every emissive triangle an area light (merging coplanar pairs that form a convex
// quad into one quad light) and records the light of each triangle in the mesh. A triangle
// too thin to be an AreaLight stays plain geometry (triangleLight -1), with one warning.
void BuildEmissiveLights(Scene& scene, const std::string& file);

}  // namespace penumbra
