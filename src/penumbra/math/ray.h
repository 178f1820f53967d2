#pragma once
// Rays, and how penumbra starts them on a surface and ends them short of a light.

#include <cstdint>
#include <limits>

#include "penumbra/math/vec.h"

namespace penumbra {

struct Ray {
  Vec3f origin;
  float tnear = 0;
  Vec3f direction;
  float tfar = std::numeric_limits<float>::infinity();
};

inline constexpr uint32_t NoHit = std::numeric_limits<uint32_t>::max();

// Up to 16 rays from one origin in structure-of-arrays form, as an Embree 16-ray packet holds
// them (camera rays: a 4x4 block of pixels); lanes count.. are unused.
struct RayPacket16 {
  static constexpr int Lanes = 16;
  Vec3f origin;
  alignas(64) float dx[Lanes], dy[Lanes], dz[Lanes];
  int count = 0;
};

// A closest hit: the distance, the triangle (the mesh's index) and its barycentrics.
struct RayHit {
  float t = 0;
  uint32_t triangle = NoHit;  // NoHit when the ray escaped
  float u = 0, v = 0;         // barycentrics of vertices 1 and 2
};

// Offset a ray origin on a surface along the geometric normal, to the side of 'w', by a
// few float ulps of the position (Waechter & Binder 2019, Ray Tracing Gems ch. 6).
Vec3f OffsetRayOrigin(Vec3f p, Vec3f ng, Vec3f w);

// Shadow rays stop this fraction of their length short of the light, so that the light's own
// plane (and a surface coplanar with it) never occludes it.
inline constexpr float ShadowRayShortening = 1e-4f;

// The occlusion ray from a surface point (geometric normal ng) towards a light point
// 'distance' away along the unit direction wi.
inline Ray ShadowRay(Vec3f position, Vec3f ng, Vec3f wi, float distance) {
  Ray r;
  r.origin = OffsetRayOrigin(position, ng, wi);
  r.direction = wi;
  r.tnear = 0;
  r.tfar = distance * (1 - ShadowRayShortening);
  return r;
}

}  // namespace penumbra
