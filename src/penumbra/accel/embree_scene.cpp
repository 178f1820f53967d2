#include "penumbra/accel/embree_scene.h"

#include <limits>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "penumbra/util/timer.h"

namespace penumbra {

namespace {

void ErrorCallback(void*, RTCError code, const char* message) {
  // Embree reports misuse and out-of-memory here; callers check rtcGetDeviceError after
  // each build (an exception must not unwind through Embree's C frames).
  std::fprintf(stderr, "Embree error %d: %s\n", int(code), message ? message : "");
}

}  // namespace

EmbreeDevice::EmbreeDevice() {
  // No "threads=" here: it would cap all of TBB in the process (docs/design.md section 4).
  device_ = rtcNewDevice(nullptr);
  if (!device_)
    throw std::runtime_error("Embree: cannot create a device (error " +
                             std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(device_, ErrorCallback, nullptr);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

EmbreeScene::EmbreeScene(const EmbreeDevice& device, const Scene& scene) : source_(&scene) {
  const auto start = std::chrono::steady_clock::now();
  const TriangleMesh& mesh = scene.mesh;
  scene_ = rtcNewScene(device.Handle());
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);

  // The geometry owns its buffers (rtcSetNewGeometryBuffer); we copy into them and commit.
  RTCGeometry geom = rtcNewGeometry(device.Handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.VertexCount()));
  for (size_t i = 0; i < mesh.VertexCount(); ++i) {
    vertices[3 * i] = mesh.positions[i].x;
    vertices[3 * i + 1] = mesh.positions[i].y;
    vertices[3 * i + 2] = mesh.positions[i].z;
  }
  auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(uint32_t), mesh.TriangleCount()));
  std::memcpy(indices, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));

  singleSided_.resize(mesh.TriangleCount());
  bool anySingleSided = false;
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    singleSided_[t] = !scene.materials[mesh.triangleMaterial[t]].doubleSided;
    anySingleSided = anySingleSided || singleSided_[t];
  }
  if (anySingleSided) {
    rtcSetGeometryUserData(geom, this);
    rtcSetGeometryIntersectFilterFunction(geom, CullBackFaces);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);  // the scene holds the reference now
  rtcCommitScene(scene_);
  if (const RTCError error = rtcGetDeviceError(device.Handle()); error != RTC_ERROR_NONE) {
    rtcReleaseScene(scene_);
    throw std::runtime_error("Embree could not build the scene (error " + std::to_string(int(error)) + ")");
  }
  buildMs_ = MillisecondsSince(start);
}

EmbreeScene::~EmbreeScene() { rtcReleaseScene(scene_); }

namespace {
// An intersection context that says whether the filter culls single-sided back faces (camera
// rays) or lets every surface be hit, as occlusion rays see them (Embree passes the filter a
// pointer to the context it was given, the first member).
struct CullingContext {
  RTCIntersectContext context;
  bool cullBackFaces;
};

// Lane i of a 16-ray packet: the ray from origin along direction over [tnear, tfar], no hit yet.
void SetLane(RTCRayHit16& packet, int i, Vec3f origin, Vec3f direction, float tnear, float tfar) {
  packet.ray.org_x[i] = origin.x;
  packet.ray.org_y[i] = origin.y;
  packet.ray.org_z[i] = origin.z;
  packet.ray.tnear[i] = tnear;
  packet.ray.dir_x[i] = direction.x;
  packet.ray.dir_y[i] = direction.y;
  packet.ray.dir_z[i] = direction.z;
  packet.ray.time[i] = 0;
  packet.ray.tfar[i] = tfar;
  packet.ray.mask[i] = 0xFFFFFFFFu;
  packet.ray.id[i] = unsigned(i);
  packet.ray.flags[i] = 0;
  packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
}

// Lane i's closest hit after rtcIntersect16.
RayHit HitOf(const RTCRayHit16& packet, int i) {
  RayHit h;
  if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) return h;
  h.t = packet.ray.tfar[i];
  h.triangle = packet.hit.primID[i];
  h.u = packet.hit.u[i];
  h.v = packet.hit.v[i];
  return h;
}
}  // namespace

void EmbreeScene::CullBackFaces(const RTCFilterFunctionNArguments* args) {
  if (!reinterpret_cast<const CullingContext*>(args->context)->cullBackFaces) return;
  const auto* self = static_cast<const EmbreeScene*>(args->geometryUserPtr);
  const TriangleMesh& mesh = self->source_->mesh;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const uint32_t prim = RTCHitN_primID(args->hit, args->N, i);
    if (!self->singleSided_[prim]) continue;
    const uint32_t* idx = &mesh.indices[3 * prim];
    const Vec3f p0 = mesh.positions[idx[0]];
    const Vec3f ng = Cross(mesh.positions[idx[1]] - p0, mesh.positions[idx[2]] - p0);
    const Vec3f d{RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                  RTCRayN_dir_z(args->ray, args->N, i)};
    if (Dot(ng, d) > 0) args->valid[i] = 0;  // a back face: look further
  }
}

void EmbreeScene::IntersectCamera(std::span<const Ray> rays, std::span<RayHit> hits) const {
  IntersectPackets(rays, hits, true);
}

void EmbreeScene::IntersectCamera(std::span<const RayPacket16> packets, std::span<RayHit> hits) const {
  CullingContext culling;
  rtcInitIntersectContext(&culling.context);
  culling.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  culling.cullBackFaces = true;
  constexpr int N = RayPacket16::Lanes;
  for (size_t p = 0; p < packets.size(); ++p) {
    const RayPacket16& in = packets[p];
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[N];
    for (int i = 0; i < N; ++i) {
      const int lane = i < in.count ? i : in.count - 1;  // unused lanes repeat a valid ray
      valid[i] = i < in.count ? -1 : 0;
      SetLane(packet, i, in.origin, {in.dx[lane], in.dy[lane], in.dz[lane]}, 0, std::numeric_limits<float>::infinity());
    }
    rtcIntersect16(valid, scene_, &culling.context, &packet);
    for (int i = 0; i < in.count; ++i) hits[p * N + size_t(i)] = HitOf(packet, i);
  }
}

void EmbreeScene::Intersect(std::span<const Ray> rays, std::span<RayHit> hits) const {
  IntersectPackets(rays, hits, false);
}

void EmbreeScene::IntersectPackets(std::span<const Ray> rays, std::span<RayHit> hits, bool camera) const {
  CullingContext culling;
  rtcInitIntersectContext(&culling.context);
  culling.context.flags = camera ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  culling.cullBackFaces = camera;
  RTCIntersectContext& context = culling.context;
  for (size_t base = 0; base < rays.size(); base += 16) {
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[16];
    const size_t n = std::min<size_t>(16, rays.size() - base);
    for (size_t i = 0; i < 16; ++i) {
      const Ray& r = rays[base + std::min(i, n - 1)];
      valid[i] = i < n ? -1 : 0;
      SetLane(packet, int(i), r.origin, r.direction, r.tnear, r.tfar);
    }
    rtcIntersect16(valid, scene_, &context, &packet);
    for (size_t i = 0; i < n; ++i) hits[base + i] = HitOf(packet, int(i));
  }
}

void EmbreeScene::Occluded(std::span<const Ray> rays, std::span<uint8_t> occluded) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  for (size_t base = 0; base < rays.size(); base += 16) {
    alignas(64) RTCRay16 packet;
    alignas(64) int valid[16];
    const size_t n = std::min<size_t>(16, rays.size() - base);
    for (size_t i = 0; i < 16; ++i) {
      const Ray& r = rays[base + std::min(i, n - 1)];
      valid[i] = i < n ? -1 : 0;
      packet.org_x[i] = r.origin.x;
      packet.org_y[i] = r.origin.y;
      packet.org_z[i] = r.origin.z;
      packet.tnear[i] = r.tnear;
      packet.dir_x[i] = r.direction.x;
      packet.dir_y[i] = r.direction.y;
      packet.dir_z[i] = r.direction.z;
      packet.time[i] = 0;
      packet.tfar[i] = r.tfar;
      packet.mask[i] = 0xFFFFFFFFu;
      packet.id[i] = unsigned(i);
      packet.flags[i] = 0;
    }
    rtcOccluded16(valid, scene_, &context, &packet);
    for (size_t i = 0; i < n; ++i) occluded[base + i] = packet.tfar[i] < 0 ? 1 : 0;  // hit: tfar = -inf
  }
}

void EmbreeScene::OccludedStream(std::span<const Ray> rays, std::span<uint8_t> occluded) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  // Converted in chunks on the stack: no allocation per call.
  constexpr size_t Chunk = 256;
  alignas(64) RTCRay stream[Chunk];
  for (size_t base = 0; base < rays.size(); base += Chunk) {
    const size_t n = std::min(Chunk, rays.size() - base);
    for (size_t i = 0; i < n; ++i) {
      const Ray& r = rays[base + i];
      RTCRay& e = stream[i];
      e.org_x = r.origin.x;
      e.org_y = r.origin.y;
      e.org_z = r.origin.z;
      e.tnear = r.tnear;
      e.dir_x = r.direction.x;
      e.dir_y = r.direction.y;
      e.dir_z = r.direction.z;
      e.time = 0;
      e.tfar = r.tfar;
      e.mask = 0xFFFFFFFFu;
      e.id = unsigned(i);
      e.flags = 0;
    }
    rtcOccluded1M(scene_, &context, stream, unsigned(n), sizeof(RTCRay));
    for (size_t i = 0; i < n; ++i) occluded[base + i] = stream[i].tfar < 0 ? 1 : 0;
  }
}

}  // namespace penumbra
