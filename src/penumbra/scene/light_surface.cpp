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

PrimitiveData SphereSurface(const AreaLight& light) {
  PrimitiveData data;
  constexpr int Rings = SphereSurfaceSegments / 2;
  for (int ring = 0; ring <= Rings; ++ring) {
    const double theta = 3.14159265358979323846 * ring / Rings;
    for (int i = 0; i <= SphereSurfaceSegments; ++i) {
      const double phi = 2 * 3.14159265358979323846 * i / SphereSurfaceSegments;
      const Vec3f n{float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                    float(std::cos(theta))};
      data.positions.push_back(light.Centroid() + n * light.Radius());
      data.normals.push_back(n);
    }
  }
  // Two triangles per quad between rings, one at the poles (where a ring is a point), wound
  // counter-clockwise seen from outside.
  const uint32_t row = SphereSurfaceSegments + 1;
  for (uint32_t ring = 0; ring < uint32_t(Rings); ++ring)
    for (uint32_t i = 0; i < uint32_t(SphereSurfaceSegments); ++i) {
      const uint32_t a = ring * row + i, b = a + 1, c = a + row, d = c + 1;
      if (ring + 1 < uint32_t(Rings)) data.indices.insert(data.indices.end(), {a, c, d});
      if (ring > 0) data.indices.insert(data.indices.end(), {a, d, b});
    }
  return data;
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
    case LightShape::Polygon: break;
  }
  return PolygonSurface(light);
}

}  // namespace penumbra
