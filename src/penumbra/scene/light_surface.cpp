#include "penumbra/scene/light_surface.h"

#include <cmath>

#include "penumbra/math/constants.h"

namespace penumbra {

namespace {

PrimitiveData PolygonSurface(const AreaLight& light) {
  PrimitiveData data;
  data.positions = light.Vertices();
  for (uint32_t i = 1; i + 1 < data.positions.size(); ++i) data.indices.insert(data.indices.end(), {0, i, i + 1});
  return data;
}

PrimitiveData DiskSurface(const AreaLight& light) {
  PrimitiveData data;
  const Frame f = Frame::FromZ(light.Normal());
  data.positions.push_back(light.Centroid());
  for (int i = 0; i < DiskSurfaceSegments; ++i) {
    const double phi = 2 * 3.14159265358979323846 * i / DiskSurfaceSegments;
    data.positions.push_back(light.Centroid() +
                             (f.x * float(std::cos(phi)) + f.y * float(std::sin(phi))) * light.Radius());
  }
  data.normals.assign(data.positions.size(), light.Normal());
  for (uint32_t i = 0; i < uint32_t(DiskSurfaceSegments); ++i)
    data.indices.insert(data.indices.end(), {0, 1 + i, 1 + (i + 1) % uint32_t(DiskSurfaceSegments)});
  return data;
}

// Rings of SphereSurfaceSegments points from the pole above 'top' (along the frame's z) to the
// pole below 'bottom': the upper half sphere about 'top', the lower about 'bottom' (a sphere:
// the same centre; a capsule, 'split': its ends, with the side between the two equators).
PrimitiveData RoundSurface(Vec3f top, Vec3f bottom, bool split, float radius, const Frame& f) {
  PrimitiveData data;
  constexpr int HalfRings = SphereSurfaceSegments / 4;
  constexpr double Pi64 = 3.14159265358979323846;
  const int rows = split ? 2 * HalfRings + 2 : 2 * HalfRings + 1;
  for (int row = 0; row < rows; ++row) {
    const bool upper = row <= HalfRings;
    const int ring = upper || !split ? row : row - 1;
    const double theta = Pi64 * ring / (2 * HalfRings);
    for (int i = 0; i <= SphereSurfaceSegments; ++i) {
      const double phi = 2 * Pi64 * i / SphereSurfaceSegments;
      const Vec3f n = f.FromLocal(
          {float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)), float(std::cos(theta))});
      data.positions.push_back((upper ? top : bottom) + n * radius);
      data.normals.push_back(n);
    }
  }
  // Two triangles per quad between rows, one at the poles (where a row is a point), wound
  // counter-clockwise seen from outside.
  const uint32_t stride = SphereSurfaceSegments + 1;
  for (uint32_t row = 0; row + 1 < uint32_t(rows); ++row)
    for (uint32_t i = 0; i < uint32_t(SphereSurfaceSegments); ++i) {
      const uint32_t a = row * stride + i, b = a + 1, c = a + stride, d = c + 1;
      if (row + 2 < uint32_t(rows)) data.indices.insert(data.indices.end(), {a, c, d});
      if (row > 0) data.indices.insert(data.indices.end(), {a, d, b});
    }
  return data;
}

PrimitiveData SphereSurface(const AreaLight& light) {
  return RoundSurface(light.Centroid(), light.Centroid(), false, light.Radius(), Frame{});
}

PrimitiveData TubeSurface(const AreaLight& light) {
  const Frame f = Frame::FromZ(Normalize(light.End(1) - light.End(0)));
  return RoundSurface(light.End(1), light.End(0), true, light.Radius(), f);
}

}  // namespace

void AddExplicitLight(Scene& scene, AreaLight light, const std::string& file) {
  Material m;
  m.name = light.Name();
  m.baseColor = Vec3f(0);
  m.metallic = 0;
  m.specular = 0;
  m.emission = light.Radiance();
  m.doubleSided = light.TwoSided();
  scene.materials.push_back(m);
  const uint32_t object = uint32_t(scene.objectNames.size());
  scene.objectNames.push_back(light.Name());
  const size_t firstTriangle = scene.mesh.TriangleCount();
  AppendPrimitive(scene, LightSurface(light), Transform{}, uint32_t(scene.materials.size() - 1), object, file,
                  light.Name());
  const int lightIndex = int(scene.lights.size());
  scene.lights.push_back(std::move(light));
  for (size_t t = firstTriangle; t < scene.mesh.TriangleCount(); ++t) scene.mesh.triangleLight[t] = lightIndex;
}

PrimitiveData LightSurface(const AreaLight& light) {
  switch (light.Shape()) {
    case LightShape::Disk: return DiskSurface(light);
    case LightShape::Sphere: return SphereSurface(light);
    case LightShape::Tube: return TubeSurface(light);
    case LightShape::Polygon: break;
  }
  return PolygonSurface(light);
}

}  // namespace penumbra
