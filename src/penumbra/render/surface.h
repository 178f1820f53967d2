#pragma once
// What a camera ray sees: the surface point with its frames and resolved material.

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/math/ray.h"
#include "penumbra/bsdf/bsdf.h"
#include "penumbra/scene/scene.h"

namespace penumbra {

struct SurfacePoint {
  Vec3f position;
  Vec3f ng;        // geometric normal, unit, on the viewer's side
  Frame shading;   // z = shading normal (interpolated, normal-mapped), on the viewer's side
  Vec3f wo;        // unit, towards the viewer
  BsdfParams bsdf;
  Vec3f emitted;   // radiance the surface sends along wo (area lights)
  Vec3f albedo;    // base colour, for the albedo AOV
  uint32_t triangle = NoHit, material = 0, object = 0;
  float depth = 0; // distance along the camera ray
};

// Interpolates the hit's attributes, applies the material's textures and normal map, and
// turns both normals towards the viewer (double-sided surfaces; single-sided ones are
// only ever hit from the front by camera rays).
SurfacePoint ResolveSurface(const Scene& scene, const Ray& ray, const RayHit& hit);

}  // namespace penumbra
