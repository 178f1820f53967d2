#include "penumbra/render/surface.h"

#include <cmath>

namespace penumbra {

SurfacePoint ResolveSurface(const Scene& scene, const Ray& ray, const RayHit& hit) {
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
  const Vec2f uv0 = mesh.uv0[idx[0]] * w0 + mesh.uv0[idx[1]] * w1 + mesh.uv0[idx[2]] * w2;
  const Vec2f uv1 = mesh.uv1[idx[0]] * w0 + mesh.uv1[idx[1]] * w1 + mesh.uv1[idx[2]] * w2;
  auto uvOf = [&](const TextureRef& ref) { return ref.transform.Apply(ref.texCoord == 1 ? uv1 : uv0); };

  // Emission: the light's uniform radiance, from its emitting side only.
  const int light = mesh.triangleLight[hit.triangle];
  if (light >= 0) s.emitted = scene.lights[light].EmittedTowards(ray.direction);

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
