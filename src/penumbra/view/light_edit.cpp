#include "penumbra/view/light_edit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "penumbra/math/constants.h"

namespace penumbra {

bool LightEdit::operator==(const LightEdit& o) const {
  auto same = [](Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
  return same(translation, o.translation) && yawDegrees == o.yawDegrees && pitchDegrees == o.pitchDegrees &&
         scale == o.scale && same(colour, o.colour) && intensity == o.intensity;
}

LightEdit IdentityEdit(const AreaLight& light) {
  LightEdit edit;
  const Vec3f radiance = light.Radiance();
  const float peak = std::max({radiance.x, radiance.y, radiance.z});
  edit.intensity = peak;
  edit.colour = peak > 0 ? radiance / peak : Vec3f{1};
  return edit;
}

std::vector<LightEdit> IdentityEdits(const Scene& scene) {
  std::vector<LightEdit> edits;
  for (const AreaLight& light : scene.lights) edits.push_back(IdentityEdit(light));
  return edits;
}

bool IsIdentity(const LightEdit& edit, const AreaLight& light) { return edit == IdentityEdit(light); }

Vec3f EditedPoint(const LightEdit& edit, Vec3f centroid, Vec3f p) {
  Vec3f v = (p - centroid) * edit.scale;
  // Pitch about +x, then yaw about +y.
  const float pitch = edit.pitchDegrees * Pi / 180, yaw = edit.yawDegrees * Pi / 180;
  const float cp = std::cos(pitch), sp = std::sin(pitch);
  v = {v.x, cp * v.y - sp * v.z, sp * v.y + cp * v.z};
  const float cy = std::cos(yaw), sy = std::sin(yaw);
  v = {cy * v.x + sy * v.z, v.y, -sy * v.x + cy * v.z};
  return centroid + edit.translation + v;
}

namespace {

bool MovesGeometry(const LightEdit& e) {
  return e.translation.x != 0 || e.translation.y != 0 || e.translation.z != 0 || e.yawDegrees != 0 ||
         e.pitchDegrees != 0 || e.scale != 1;
}

// Rotations turn the light's mesh normals and tangents too (scale and translation do not).
Vec3f EditedDirection(const LightEdit& edit, Vec3f d) {
  const LightEdit turn{Vec3f{0}, edit.yawDegrees, edit.pitchDegrees, 1, Vec3f{1}, 1};
  return EditedPoint(turn, Vec3f{0}, d);
}

// The light moved, turned and scaled about its centroid, with the given radiance and sides.
AreaLight EditedLight(const AreaLight& light, const LightEdit& edit, Vec3f radiance, bool twoSided) {
  const Vec3f c = light.Centroid();
  switch (light.Shape()) {
    case LightShape::Sphere:
      return AreaLight::Sphere(EditedPoint(edit, c, c), light.Radius() * edit.scale, radiance, light.Name());
    case LightShape::Tube:
      return AreaLight::Tube(EditedPoint(edit, c, light.End(0)), EditedPoint(edit, c, light.End(1)),
                             light.Radius() * edit.scale, radiance, light.Name());
    case LightShape::Disk:
      return AreaLight::Disk(EditedPoint(edit, c, c), EditedDirection(edit, light.Normal()),
                             light.Radius() * edit.scale, radiance, twoSided, light.Name());
    case LightShape::Polygon: break;
  }
  std::vector<Vec3f> vertices;
  for (Vec3f v : light.Vertices()) vertices.push_back(EditedPoint(edit, c, v));
  AreaLight edited(vertices, radiance, twoSided, light.Name());
  edited.SetTexture(light.SharedTexture());  // (a rectangle stays one)
  return edited;
}

}  // namespace

Scene ApplyLightEdits(const Scene& loaded, const std::vector<LightEdit>& edits) {
  if (edits.size() != loaded.lights.size()) throw std::invalid_argument("one light edit per light is needed");
  Scene scene = loaded;
  TriangleMesh& mesh = scene.mesh;
  // Which vertices belong to which light's triangles (-2: to more than one owner).
  std::vector<int> owner(mesh.VertexCount(), -1);
  for (size_t t = 0; t < mesh.TriangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      int& o = owner[mesh.indices[3 * t + k]];
      const int light = mesh.triangleLight[t];
      o = o == -1 ? light : (o == light ? o : -2);
    }
  for (size_t l = 0; l < edits.size(); ++l) {
    const LightEdit& edit = edits[l];
    const AreaLight& light = loaded.lights[l];
    if (!(edit.scale > 0) || !std::isfinite(edit.scale))
      throw std::invalid_argument("a light's scale must be positive");
    if (!(edit.intensity >= 0) || !std::isfinite(edit.intensity) || !IsFinite(edit.colour) ||
        std::min({edit.colour.x, edit.colour.y, edit.colour.z}) < 0)
      throw std::invalid_argument("a light's colour and intensity must be finite and not negative");
    if (IsIdentity(edit, light)) continue;
    const Vec3f c = light.Centroid();
    scene.lights[l] = EditedLight(light, edit, edit.colour * edit.intensity, light.TwoSided());
    if (!MovesGeometry(edit)) continue;
    // Move the light's triangles, copying any vertex another triangle shares.
    std::vector<int> moved(mesh.VertexCount(), -1);
    for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
      if (mesh.triangleLight[t] != int(l)) continue;
      for (int k = 0; k < 3; ++k) {
        uint32_t& index = mesh.indices[3 * t + k];
        if (moved[index] < 0) {
          uint32_t target = index;
          if (owner[index] != int(l)) {
            target = uint32_t(mesh.positions.size());
            auto copy = [&](auto& attribute) {
              if (attribute.size() == target) attribute.push_back(attribute[index]);
            };
            copy(mesh.normals);
            copy(mesh.tangents);
            copy(mesh.bitangentSigns);
            copy(mesh.uv0);
            copy(mesh.uv1);
            mesh.positions.push_back(mesh.positions[index]);
            moved.push_back(int(target));
          }
          mesh.positions[target] = EditedPoint(edit, c, mesh.positions[target]);
          if (target < mesh.normals.size()) mesh.normals[target] = EditedDirection(edit, mesh.normals[target]);
          if (target < mesh.tangents.size()) mesh.tangents[target] = EditedDirection(edit, mesh.tangents[target]);
          moved[index] = int(target);
        }
        index = uint32_t(moved[index]);
      }
    }
  }
  scene.ComputeBounds();
  return scene;
}

int PickLight(const Scene& loaded, const std::vector<LightEdit>& edits, Vec3f origin, Vec3f direction) {
  int picked = -1;
  float nearest = INFINITY;
  for (size_t l = 0; l < loaded.lights.size() && l < edits.size(); ++l) {
    const AreaLight& light = loaded.lights[l];
    try {
      const AreaLight edited = EditedLight(light, edits[l], Vec3f{1}, true);
      const std::optional<float> t = edited.Intersect(origin, direction);
      if (t && *t < nearest) {
        nearest = *t;
        picked = int(l);
      }
    } catch (const std::invalid_argument&) {
      // An edit ApplyLightEdits would refuse: nothing to pick.
    }
  }
  return picked;
}

}  // namespace penumbra
