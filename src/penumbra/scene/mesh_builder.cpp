#include "penumbra/scene/mesh_builder.h"

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "penumbra/util/error.h"
#include "penumbra/util/log.h"

namespace penumbra {

namespace {

bool IsFinite2(Vec2f v) { return std::isfinite(v.x) && std::isfinite(v.y); }

// Any unit vector orthogonal to n.
Vec3f OrthogonalTo(Vec3f n) { return Frame::FromZ(n).x; }

}  // namespace

size_t AppendPrimitive(Scene& scene, const PrimitiveData& data, const Transform& worldFromObject, uint32_t material,
                       uint32_t object, const std::string& file, const std::string& what) {
  const size_t n = data.positions.size();
  if (data.indices.size() % 3 != 0) throw InputError(file, what + ": index count is not a multiple of 3");
  for (uint32_t i : data.indices)
    if (i >= n)
      throw InputError(file, what + ": vertex index " + std::to_string(i) + " out of range (" + std::to_string(n) +
                                 " vertices)");
  for (const Vec3f& p : data.positions)
    if (!IsFinite(p)) throw InputError(file, what + ": vertex position is not finite (NaN or infinity)");
  const bool hasNormals = !data.normals.empty();
  const bool hasTangents = !data.tangents.empty();
  const bool hasUv0 = !data.uv0.empty(), hasUv1 = !data.uv1.empty();
  if ((hasNormals && data.normals.size() != n) || (hasUv0 && data.uv0.size() != n) ||
      (hasUv1 && data.uv1.size() != n) || (hasTangents && data.tangents.size() != n))
    throw InputError(file, what + ": vertex attributes have different counts");
  for (const Vec3f& v : data.normals)
    if (!IsFinite(v)) throw InputError(file, what + ": normal is not finite");
  for (const Vec2f& v : data.uv0)
    if (!IsFinite2(v)) throw InputError(file, what + ": texture coordinate is not finite");
  for (const Vec2f& v : data.uv1)
    if (!IsFinite2(v)) throw InputError(file, what + ": texture coordinate is not finite");

  TriangleMesh& mesh = scene.mesh;
  const bool mirrored = worldFromObject.Determinant3() < 0;

  // World-space positions of the source vertices.
  std::vector<Vec3f> world(n);
  for (size_t i = 0; i < n; ++i) {
    world[i] = worldFromObject.Point(data.positions[i]);
    if (!IsFinite(world[i])) throw InputError(file, what + ": transformed vertex is not finite");
  }

  // Keep the triangles with non-zero area; a mirroring transform flips the winding.
  std::vector<uint32_t> kept;
  kept.reserve(data.indices.size());
  size_t dropped = 0;
  for (size_t t = 0; t + 2 < data.indices.size(); t += 3) {
    uint32_t a = data.indices[t], b = data.indices[t + 1], c = data.indices[t + 2];
    if (mirrored) std::swap(b, c);
    const Vec3f cr = Cross(world[b] - world[a], world[c] - world[a]);
    if (!(LengthSquared(cr) > 0) || !IsFinite(cr)) {
      ++dropped;
      continue;
    }
    kept.insert(kept.end(), {a, b, c});
  }

  // Without normals every triangle is flat: unweld it into its own three vertices.
  const bool unweld = !hasNormals;
  const uint32_t base = uint32_t(mesh.positions.size());
  auto emitVertex = [&](uint32_t src, Vec3f normal) {
    mesh.positions.push_back(world[src]);
    mesh.normals.push_back(normal);
    mesh.uv0.push_back(hasUv0 ? data.uv0[src] : Vec2f{0, 0});
    mesh.uv1.push_back(hasUv1 ? data.uv1[src] : Vec2f{0, 0});
  };
  if (unweld) {
    for (size_t t = 0; t < kept.size(); t += 3) {
      const Vec3f ng = Normalize(Cross(world[kept[t + 1]] - world[kept[t]], world[kept[t + 2]] - world[kept[t]]));
      for (int k = 0; k < 3; ++k) emitVertex(kept[t + k], ng);
      for (int k = 0; k < 3; ++k) mesh.indices.push_back(base + uint32_t(t + k));
    }
  } else {
    for (size_t i = 0; i < n; ++i) {
      Vec3f nw = worldFromObject.Normal(data.normals[i]);
      if (!IsFinite(nw) || LengthSquared(nw) < 0.5f) nw = Vec3f{0, 0, 0};  // repaired below
      emitVertex(uint32_t(i), nw);
    }
    for (uint32_t i : kept) mesh.indices.push_back(base + i);
    // Repair zero or degenerate normals with the normal of an adjacent face.
    for (size_t t = 0; t < kept.size(); t += 3) {
      const Vec3f ng = Normalize(Cross(world[kept[t + 1]] - world[kept[t]], world[kept[t + 2]] - world[kept[t]]));
      for (int k = 0; k < 3; ++k)
        if (LengthSquared(mesh.normals[base + kept[t + k]]) == 0) mesh.normals[base + kept[t + k]] = ng;
    }
    for (size_t i = 0; i < n; ++i)
      if (LengthSquared(mesh.normals[base + i]) == 0) mesh.normals[base + i] = Vec3f{0, 1, 0};  // unused vertex
  }

  // Tangents: transformed from the file, or generated from uv0 (Lengyel 2001), else arbitrary.
  const uint32_t end = uint32_t(mesh.positions.size());
  std::vector<Vec3f> tan(end - base, Vec3f{0}), bit(end - base, Vec3f{0});
  if (hasTangents && !unweld) {
    for (size_t i = 0; i < n; ++i) tan[i] = worldFromObject.Vector(data.tangents[i]);
  } else if (hasUv0) {
    for (size_t t = mesh.indices.size() - kept.size(); t < mesh.indices.size(); t += 3) {
      const uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
      const Vec3f e1 = mesh.positions[i1] - mesh.positions[i0], e2 = mesh.positions[i2] - mesh.positions[i0];
      const Vec2f d1 = mesh.uv0[i1] - mesh.uv0[i0], d2 = mesh.uv0[i2] - mesh.uv0[i0];
      const float det = d1.x * d2.y - d2.x * d1.y;
      if (det == 0 || !std::isfinite(det)) continue;
      const float r = 1 / det;
      // glTF's v axis points down the image, so the bitangent follows -v.
      const Vec3f sdir = (e1 * d2.y - e2 * d1.y) * r;
      const Vec3f tdir = (e2 * d1.x - e1 * d2.x) * r;
      for (uint32_t i : {i0, i1, i2}) {
        tan[i - base] += sdir;
        bit[i - base] += tdir;
      }
    }
  }
  for (uint32_t i = base; i < end; ++i) {
    const Vec3f nrm = mesh.normals[i];
    Vec3f t = tan[i - base] - nrm * Dot(nrm, tan[i - base]);
    float sign = 1;
    if (!(LengthSquared(t) > 1e-20f) || !IsFinite(t)) {
      t = OrthogonalTo(nrm);
    } else {
      t = Normalize(t);
      if (hasTangents && !unweld) sign = data.bitangentSigns[i - base] < 0 ? -1.0f : 1.0f;
      else sign = Dot(Cross(nrm, t), bit[i - base]) < 0 ? -1.0f : 1.0f;
    }
    if (mirrored && hasTangents) sign = -sign;
    mesh.tangents.push_back(t);
    mesh.bitangentSigns.push_back(sign);
  }

  const size_t triangles = kept.size() / 3;
  mesh.triangleMaterial.insert(mesh.triangleMaterial.end(), triangles, material);
  mesh.triangleObject.insert(mesh.triangleObject.end(), triangles, object);
  mesh.triangleLight.insert(mesh.triangleLight.end(), triangles, -1);
  return dropped;
}

void BuildEmissiveLights(Scene& scene, const std::string& file) {
  TriangleMesh& mesh = scene.mesh;
  const size_t triangles = mesh.TriangleCount();

  auto radianceOf = [&](size_t t) {
    const Material& m = scene.materials[mesh.triangleMaterial[t]];
    Vec3f radiance = m.emission;
    if (m.emissiveTexture.Valid() && MaxComponent(radiance) > 0) {
      // Textured emitters become uniform lights of the texture's mean over the triangle.
      const Texture& tex = scene.textures[m.emissiveTexture.texture];
      const auto& uv = m.emissiveTexture.texCoord == 1 ? mesh.uv1 : mesh.uv0;
      const UvTransform& f = m.emissiveTexture.transform;
      const uint32_t* idx = &mesh.indices[3 * t];
      const Texel mean = tex.MeanOverTriangle(f.Apply(uv[idx[0]]), f.Apply(uv[idx[1]]), f.Apply(uv[idx[2]]), true);
      radiance = radiance * Vec3f{mean.r, mean.g, mean.b};
    }
    return radiance;
  };

  // Emissive triangles, and for each an edge map to find its coplanar partner.
  std::vector<Vec3f> radiance(triangles);
  using Point = std::array<float, 3>;
  std::map<std::pair<Point, Point>, size_t> edgeOwner;  // directed edge (a, b), by exact positions
  auto key = [&](uint32_t i) {
    const Vec3f p = mesh.positions[i];
    return Point{p.x, p.y, p.z};
  };
  auto samePoint = [&](uint32_t i, uint32_t j) {
    const Vec3f a = mesh.positions[i], b = mesh.positions[j];
    return a.x == b.x && a.y == b.y && a.z == b.z;
  };
  std::vector<bool> emissive(triangles, false);
  for (size_t t = 0; t < triangles; ++t) {
    radiance[t] = radianceOf(t);
    emissive[t] = MaxComponent(radiance[t]) > 0;
    if (!emissive[t]) continue;
    const uint32_t* idx = &mesh.indices[3 * t];
    for (int e = 0; e < 3; ++e) edgeOwner[{key(idx[e]), key(idx[(e + 1) % 3])}] = t;
  }

  std::vector<bool> used(triangles, false);
  size_t rejected = 0;
  std::string firstRejection;
  for (size_t t = 0; t < triangles; ++t) {
    if (!emissive[t] || used[t]) continue;
    used[t] = true;
    const uint32_t* idx = &mesh.indices[3 * t];
    const Material& material = scene.materials[mesh.triangleMaterial[t]];
    std::vector<Vec3f> polygon = {mesh.positions[idx[0]], mesh.positions[idx[1]], mesh.positions[idx[2]]};
    std::optional<size_t> partner;

    // Look across each edge (a -> b) for an unused triangle with the edge (b -> a).
    for (int e = 0; e < 3 && !partner; ++e) {
      const uint32_t a = idx[e], b = idx[(e + 1) % 3], c = idx[(e + 2) % 3];
      const auto it = edgeOwner.find({key(b), key(a)});
      if (it == edgeOwner.end() || used[it->second]) continue;
      const size_t u = it->second;
      if (mesh.triangleMaterial[u] != mesh.triangleMaterial[t] || mesh.triangleObject[u] != mesh.triangleObject[t])
        continue;
      const Vec3f ru = radiance[u], rt = radiance[t];
      if (std::abs(ru.x - rt.x) > 1e-6f * (1 + rt.x) || std::abs(ru.y - rt.y) > 1e-6f * (1 + rt.y) ||
          std::abs(ru.z - rt.z) > 1e-6f * (1 + rt.z))
        continue;
      // The partner's vertex opposite the shared edge.
      const uint32_t* uidx = &mesh.indices[3 * u];
      uint32_t d = uidx[0];
      for (int k = 0; k < 3; ++k)
        if (!samePoint(uidx[k], a) && !samePoint(uidx[k], b)) d = uidx[k];
      // Quad a, d, b, c (counter-clockwise like both triangles) if it is planar and convex.
      std::vector<Vec3f> quad = {mesh.positions[a], mesh.positions[d], mesh.positions[b], mesh.positions[c]};
      try {
        AreaLight probe(quad, rt, material.doubleSided);
        const Vec3f nt = Normalize(Cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]));
        if (Dot(probe.Normal(), nt) < 0.99999f) continue;
      } catch (const std::invalid_argument&) {
        continue;
      }
      polygon = quad;
      partner = u;
    }

    const int lightIndex = int(scene.lights.size());
    try {
      const std::string name = material.name + "#" + std::to_string(lightIndex);
      scene.lights.emplace_back(polygon, radiance[t], material.doubleSided, name);
    } catch (const std::invalid_argument& e) {
      // A triangle AppendPrimitive kept (non-zero area) can still be too thin for
      // AreaLight (area below 1e-12 of its extent squared). Such a sliver emits nothing
      // measurable: keep it as plain geometry and warn once, rather than fail the load.
      if (rejected++ == 0) firstRejection = "material '" + material.name + "': " + e.what();
      continue;
    }
    mesh.triangleLight[t] = lightIndex;
    if (partner) {
      used[*partner] = true;
      mesh.triangleLight[*partner] = lightIndex;
    }
  }
  if (rejected)
    Warn(file + ": " + std::to_string(rejected) + " degenerate emissive triangle(s) not made a light (" +
         firstRejection + ")");
}

}  // namespace penumbra
