#pragma once
// What a camera ray sees: the surface point with its frames and resolved material.

#include <cmath>
#include <vector>

#include "penumbra/accel/embree_fwd.h"
#include "penumbra/bsdf/bsdf.h"
#include "penumbra/math/ray.h"
#include "penumbra/scene/scene.h"

namespace penumbra {

struct SurfacePoint {
  Vec3f position;
  Vec3f ng;       // geometric normal, unit, on the viewer's side
  Frame shading;  // z = shading normal (interpolated, normal-mapped), on the viewer's side
  Vec3f wo;       // unit, towards the viewer
  BsdfParams bsdf;
  Vec3f emitted;  // radiance the surface sends along wo (area lights)
  Vec3f albedo;   // base colour, for the albedo AOV
  uint32_t triangle = NoHit, material = 0, object = 0;
  float depth = 0;  // distance along the camera ray
};

// Interpolates the hit's attributes, applies the material's textures and normal map, and
// turns both normals towards the viewer (double-sided surfaces; single-sided ones are
// only ever hit from the front by camera rays). Inline: the G-buffer pass writes its fields
// straight into its planes.
inline SurfacePoint ResolveSurface(const Scene& scene, const Ray& ray, const RayHit& hit) {
  const TriangleMesh& mesh = scene.mesh;
  SurfacePoint s;
  s.triangle = hit.triangle;
  s.material = mesh.triangleMaterial[hit.triangle];
  s.object = mesh.triangleObject[hit.triangle];
  s.depth = hit.t;
  s.wo = -ray.direction;

  // Barycentric interpolation of the corners (u, v weigh vertices 1 and 2).
  const uint32_t* idx = &mesh.indices[3 * hit.triangle];
  const float w0 = 1 - hit.u - hit.v, w1 = hit.u, w2 = hit.v;
  const Vec3f p0 = mesh.positions[idx[0]], p1 = mesh.positions[idx[1]], p2 = mesh.positions[idx[2]];
  s.position = p0 * w0 + p1 * w1 + p2 * w2;
  Vec3f ng = Normalize(Cross(p1 - p0, p2 - p0));
  Vec3f ns = mesh.normals[idx[0]] * w0 + mesh.normals[idx[1]] * w1 + mesh.normals[idx[2]] * w2;
  ns = LengthSquared(ns) > 0 ? Normalize(ns) : ng;
  // Texture coordinates, interpolated only for a material's textures.
  auto uvOf = [&](const TextureRef& ref) {
    const std::vector<Vec2f>& uv = ref.texCoord == 1 ? mesh.uv1 : mesh.uv0;
    return ref.transform.Apply(uv[idx[0]] * w0 + uv[idx[1]] * w1 + uv[idx[2]] * w2);
  };

  // Emission: the light's radiance at the hit, from its emitting side only.
  const int light = mesh.triangleLight[hit.triangle];
  if (light >= 0) s.emitted = scene.lights[light].EmittedFrom(s.position, ray.direction);

  // Material parameters with their textures (glTF 2.0 section 3.9.2).
  const Material& m = scene.materials[s.material];
  Vec3f baseColor = m.baseColor;
  float metallic = m.metallic, roughness = m.roughness;
  if (m.baseColorTexture.Valid()) {
    const Texel t = scene.textures[m.baseColorTexture.texture].Lookup(uvOf(m.baseColorTexture), true);
    baseColor *= Vec3f{t.r, t.g, t.b};
  }
  if (m.metallicRoughnessTexture.Valid()) {
    const Texel t = scene.textures[m.metallicRoughnessTexture.texture].Lookup(uvOf(m.metallicRoughnessTexture), false);
    roughness *= t.g;
    metallic *= t.b;
  }

  // Normal map in the tangent frame (T, B = sign (N x T), N).
  if (m.normalTexture.Valid()) {
    const Texel t = scene.textures[m.normalTexture.texture].Lookup(uvOf(m.normalTexture), false);
    const Vec3f local{(2 * t.r - 1) * m.normalTexture.scale, (2 * t.g - 1) * m.normalTexture.scale, 2 * t.b - 1};
    Vec3f tangent = mesh.tangents[idx[0]] * w0 + mesh.tangents[idx[1]] * w1 + mesh.tangents[idx[2]] * w2;
    tangent = tangent - ns * Dot(ns, tangent);
    if (LengthSquared(tangent) > 1e-12f) {
      tangent = Normalize(tangent);
      const Vec3f bitangent = Cross(ns, tangent) * mesh.bitangentSigns[idx[0]];
      const Vec3f mapped = tangent * local.x + bitangent * local.y + ns * local.z;
      if (LengthSquared(mapped) > 0 && IsFinite(mapped)) ns = Normalize(mapped);
    }
  }

  // Face the viewer: flip both normals on the back of double-sided surfaces.
  if (Dot(ng, s.wo) < 0) {
    ng = -ng;
    ns = -ns;
  }
  // A shading normal facing away from the geometric one is not usable.
  if (Dot(ns, ng) <= 0) ns = ng;
  s.ng = ng;
  s.shading = Frame::FromZ(ns);
  s.bsdf = BsdfParams::FromMetallicRoughness(baseColor, metallic, roughness, m.specular, m.specularColor);
  s.albedo = baseColor;
  return s;
}

}  // namespace penumbra
