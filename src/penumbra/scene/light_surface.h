#pragma once
// The triangles that make an explicit light scene geometry (seen by the camera, blocking other
// lights): a polygon's fan; a disk's regular DiskSurfaceSegments-gon, a sphere's UV sphere of
// SphereSurfaceSegments x SphereSurfaceSegments / 2 quads and a tube's capsule of the same half
// spheres with a side between, all inscribed, so that a shadow
// ray ending on the true shape never meets the light's own triangles. What they miss of the
// round shape (a disk: 1e-4 of its area; a sphere: about 5e-4 of its silhouette) is only what a
// camera or BSDF ray can hit; the lighting itself uses the exact shape (lights/area_light.h).

#include "penumbra/lights/area_light.h"
#include "penumbra/scene/mesh_builder.h"

namespace penumbra {

inline constexpr int DiskSurfaceSegments = 256;
inline constexpr int SphereSurfaceSegments = 128;

// Counter-clockwise about the emitting side (a sphere's outside), with the shape's normals.
PrimitiveData LightSurface(const AreaLight& light);

// Appends the light to the scene with its surface as an object of its own name and a black
// material that emits its radiance (single-sided unless the light is two-sided). 'file' names
// the scene file in errors.
void AddExplicitLight(Scene& scene, AreaLight light, const std::string& file);

}  // namespace penumbra
