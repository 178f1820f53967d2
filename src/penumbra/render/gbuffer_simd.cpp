// The SIMD surface records of the G-buffer pass (see gbuffer_simd.h). Highway compiles this
// file once per target (foreach_target.h re-includes it); between HWY_BEFORE_NAMESPACE and
// HWY_AFTER_NAMESPACE only Highway ops are used.

#include "penumbra/render/gbuffer_simd.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "penumbra/render/gbuffer_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cstring>
#include <limits>

#include "penumbra/render/gbuffer.h"

HWY_BEFORE_NAMESPACE();
namespace penumbra {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<D>;
using DU = hn::RebindToUnsigned<D>;
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;
using M = hn::Mask<D>;

struct V3 {
  V x, y, z;
};

V Dot(const V3& a, const V3& b) { return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z)); }
V3 Scale(const V3& a, V s) { return {hn::Mul(a.x, s), hn::Mul(a.y, s), hn::Mul(a.z, s)}; }
V3 Select(M m, const V3& a, const V3& b) {
  return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}
V3 Negate(const V3& a) { return {hn::Neg(a.x), hn::Neg(a.y), hn::Neg(a.z)}; }
// As Normalize (math/vec.h): a * (1 / sqrt(a.a)).
V3 Normalized(const V3& a) { return Scale(a, hn::Div(hn::Set(D(), 1.0f), hn::Sqrt(Dot(a, a)))); }

// Vertex k's attribute (x, y, z floats at 3 * index) of every lane's triangle.
V3 GatherVertex(const float* attribute, VI index) {
  const D d;
  const DI di;
  const VI base = hn::Mul(index, hn::Set(di, 3));
  return {hn::GatherIndex(d, attribute, base), hn::GatherIndex(d, attribute, hn::Add(base, hn::Set(di, 1))),
          hn::GatherIndex(d, attribute, hn::Add(base, hn::Set(di, 2)))};
}

// p0 w0 + p1 w1 + p2 w2, in the scalar order.
V3 Interpolate(const V3 (&p)[3], V w0, V w1, V w2) {
  auto channel = [&](V a, V b, V c) { return hn::Add(hn::Add(hn::Mul(a, w0), hn::Mul(b, w1)), hn::Mul(c, w2)); };
  return {channel(p[0].x, p[1].x, p[2].x), channel(p[0].y, p[1].y, p[2].y), channel(p[0].z, p[1].z, p[2].z)};
}

void Store3(const V3& a, Vec3f* out) { hn::StoreInterleaved3(a.x, a.y, a.z, D(), &out->x); }

}  // namespace

// The geometric part of the records, and every lane's material (NoHit on a miss).
size_t ResolveRow(const GBufferSimdScene& scene, const GBufferRow& row, size_t count, GBufferRecords& out,
                  uint32_t& scalar) {
  const D d;
  const DI di;
  const DU du;
  const size_t n = hn::Lanes(d);
  const TriangleMesh& mesh = *scene.mesh;
  const int32_t* indices = reinterpret_cast<const int32_t*>(mesh.indices.data());
  const float* positions = &mesh.positions.data()->x;
  const float* normals = &mesh.normals.data()->x;
  const int32_t* triangleMaterial = reinterpret_cast<const int32_t*>(mesh.triangleMaterial.data());
  const int32_t* triangleObject = reinterpret_cast<const int32_t*>(mesh.triangleObject.data());
  const int32_t* triangleLight = mesh.triangleLight.data();
  const int32_t* plainMaterial = scene.plainMaterial.data();
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  scalar = 0;
  size_t done = 0;
  for (; done + n <= count; done += n) {
    const size_t i = done;
    const hn::Vec<DU> triangle = hn::LoadU(du, row.triangle + done);
    const auto hitU = hn::Ne(triangle, hn::Set(du, NoHit));
    const M hit = hn::RebindMask(d, hitU);
    const auto hitI = hn::RebindMask(di, hitU);
    V3 position{zero, zero, zero}, ng = position, ns = position, wo = position;
    V depth = hn::Set(d, std::numeric_limits<float>::infinity());
    VI object = hn::Set(di, int32_t(NoHit)), material = object;
    if (!hn::AllFalse(d, hit)) {
      // Misses read triangle 0 (there is one: some lane hit) and are masked at the end.
      const VI tri = hn::IfThenElseZero(hitI, hn::BitCast(di, triangle));
      const V u = hn::LoadU(d, row.u + done), v = hn::LoadU(d, row.v + done);
      const V w0 = hn::Sub(hn::Sub(one, u), v);
      // The triangle's corners: broadcast where every lane hit the same triangle (a large
      // surface), else gathered lane by lane.
      V3 p[3], normal[3];
      VI hitMaterial, hitObject, light;
      if (hn::AllTrue(du, hn::Eq(triangle, hn::Set(du, row.triangle[done])))) {
        const size_t t = row.triangle[done];
        for (int k = 0; k < 3; ++k) {
          const float* pk = positions + 3 * size_t(indices[3 * t + size_t(k)]);
          const float* nk = normals + 3 * size_t(indices[3 * t + size_t(k)]);
          p[k] = {hn::Set(d, pk[0]), hn::Set(d, pk[1]), hn::Set(d, pk[2])};
          normal[k] = {hn::Set(d, nk[0]), hn::Set(d, nk[1]), hn::Set(d, nk[2])};
        }
        hitMaterial = hn::Set(di, int32_t(triangleMaterial[t]));
        hitObject = hn::Set(di, int32_t(triangleObject[t]));
        light = hn::Set(di, triangleLight[t]);
      } else {
        const VI corner = hn::Mul(tri, hn::Set(di, 3));
        for (int k = 0; k < 3; ++k) {
          const VI vertex = hn::GatherIndex(di, indices, hn::Add(corner, hn::Set(di, k)));
          p[k] = GatherVertex(positions, vertex);
          normal[k] = GatherVertex(normals, vertex);
        }
        hitMaterial = hn::GatherIndex(di, triangleMaterial, tri);
        hitObject = hn::GatherIndex(di, triangleObject, tri);
        light = hn::GatherIndex(di, triangleLight, tri);
      }
      const V3 hitPosition = Interpolate(p, w0, u, v);
      const V3 e1{hn::Sub(p[1].x, p[0].x), hn::Sub(p[1].y, p[0].y), hn::Sub(p[1].z, p[0].z)};
      const V3 e2{hn::Sub(p[2].x, p[0].x), hn::Sub(p[2].y, p[0].y), hn::Sub(p[2].z, p[0].z)};
      V3 hitNg = Normalized({hn::Sub(hn::Mul(e1.y, e2.z), hn::Mul(e1.z, e2.y)),
                             hn::Sub(hn::Mul(e1.z, e2.x), hn::Mul(e1.x, e2.z)),
                             hn::Sub(hn::Mul(e1.x, e2.y), hn::Mul(e1.y, e2.x))});
      const V3 interpolated = Interpolate(normal, w0, u, v);
      V3 hitNs = Select(hn::Gt(Dot(interpolated, interpolated), zero), Normalized(interpolated), hitNg);
      const V3 hitWo{hn::Neg(hn::LoadU(d, row.dx + done)), hn::Neg(hn::LoadU(d, row.dy + done)),
                     hn::Neg(hn::LoadU(d, row.dz + done))};
      // Face the viewer; a shading normal facing away from the geometric one is not usable.
      const M back = hn::Lt(Dot(hitNg, hitWo), zero);
      hitNg = Select(back, Negate(hitNg), hitNg);
      hitNs = Select(back, Negate(hitNs), hitNs);
      hitNs = Select(hn::Le(Dot(hitNs, hitNg), zero), hitNg, hitNs);

      position = Select(hit, hitPosition, position);
      ng = Select(hit, hitNg, ng);
      ns = Select(hit, hitNs, ns);
      wo = Select(hit, hitWo, wo);
      depth = hn::IfThenElse(hit, hn::LoadU(d, row.t + done), depth);
      material = hn::IfThenElse(hitI, hitMaterial, material);
      object = hn::IfThenElse(hitI, hitObject, object);
      // Emitters and textured materials: the scalar path.
      const VI plain = hn::GatherIndex(di, plainMaterial, hitMaterial);
      const auto needsScalar = hn::And(hitI, hn::Or(hn::Gt(light, hn::Set(di, -1)), hn::Eq(plain, hn::Zero(di))));
      uint8_t bits[8] = {};
      hn::StoreMaskBits(di, needsScalar, bits);
      scalar |= (uint32_t(bits[0]) | uint32_t(bits[1]) << 8) << done;
    }
    Store3(position, out.position + i);
    Store3(ng, out.geometricNormal + i);
    Store3(ns, out.shadingNormal + i);
    Store3(wo, out.wo + i);
    hn::StoreU(depth, d, out.depth + i);
    hn::StoreU(hn::BitCast(du, object), du, out.object + i);
    hn::StoreU(hn::BitCast(du, material), du, out.material + i);
  }
  return done;
}

}  // namespace HWY_NAMESPACE
}  // namespace penumbra
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "penumbra/util/stream_store.h"

namespace penumbra {

GBufferSimdScene::GBufferSimdScene(const Scene& scene) : mesh(&scene.mesh) {
  for (const Material& m : scene.materials) {
    const bool plain = !m.baseColorTexture.Valid() && !m.metallicRoughnessTexture.Valid() && !m.normalTexture.Valid();
    plainMaterial.push_back(plain ? 1 : 0);
    materialBaseColor.push_back(m.baseColor);
    materialBsdf.push_back(
        BsdfParams::FromMetallicRoughness(m.baseColor, m.metallic, m.roughness, m.specular, m.specularColor));
  }
  // 32-bit gathers at 3 x (vertex or triangle) + 2.
  constexpr size_t Limit = size_t(std::numeric_limits<int32_t>::max() / 3 - 1);
  usable = scene.mesh.positions.size() < Limit && scene.mesh.indices.size() / 3 < Limit &&
           scene.mesh.normals.size() == scene.mesh.positions.size() && !scene.materials.empty();
}

size_t ResolveRowSimd(SimdIsa isa, const GBufferSimdScene& scene, const GBufferRow& row, size_t count,
                      GBufferRecords& records, uint32_t& scalar) {
  scalar = 0;
  if (!scene.usable) return 0;
  size_t done = 0;
  switch (isa) {
#if HWY_TARGETS & HWY_AVX3
    case SimdIsa::Avx512: done = N_AVX3::ResolveRow(scene, row, count, records, scalar); break;
#endif
#if HWY_TARGETS & HWY_AVX2
    case SimdIsa::Avx2: done = N_AVX2::ResolveRow(scene, row, count, records, scalar); break;
#endif
#if HWY_TARGETS & HWY_SSE4
    case SimdIsa::Sse4: done = N_SSE4::ResolveRow(scene, row, count, records, scalar); break;
#endif
    default: return 0;
  }
  // The per-material part of the records, from the table (records left to the scalar path are
  // overwritten by it).
  for (size_t k = 0; k < done; ++k) {
    if (row.triangle[k] == NoHit) {
      records.valid[k] = 0;
      records.bsdf[k] = BsdfParams{};
      records.albedo[k] = Vec3f{0};
    } else {
      records.valid[k] = 1;
      records.bsdf[k] = scene.materialBsdf[records.material[k]];
      records.albedo[k] = scene.materialBaseColor[records.material[k]];
    }
    records.emitted[k] = Vec3f{0};
  }
  return done;
}

namespace {

template <class Plane, class T>
void Commit(Plane& plane, size_t first, const T* records, size_t count) {
  StreamBytes(plane.data() + first, records, count * sizeof(T));
}

}  // namespace

void CommitRecords(const GBufferRecords& r, size_t count, GBuffer& g, size_t first) {
  std::memcpy(g.valid.data() + first, r.valid, count);  // a part of a cache line
  Commit(g.position, first, r.position, count);
  Commit(g.geometricNormal, first, r.geometricNormal, count);
  Commit(g.shadingNormal, first, r.shadingNormal, count);
  Commit(g.wo, first, r.wo, count);
  Commit(g.depth, first, r.depth, count);
  Commit(g.bsdf, first, r.bsdf, count);
  Commit(g.emitted, first, r.emitted, count);
  Commit(g.albedo, first, r.albedo, count);
  Commit(g.object, first, r.object, count);
  Commit(g.material, first, r.material, count);
}

void FinishRecords() { StreamFence(); }

}  // namespace penumbra
#endif  // HWY_ONCE
