#pragma once
// Embree 3 behind small RAII wrappers (ownership as in Embree's tutorials/minimal):
// one device per process, one scene holding every triangle of the TriangleMesh as a
// single triangle geometry whose primID is our triangle index.
//
// Camera rays cull the back faces of single-sided materials (glTF doubleSided = false)
// through an intersection filter; occlusion rays have no filter, so every surface,
// front or back, blocks shadow rays.

#include <embree3/rtcore.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "penumbra/math/ray.h"
#include "penumbra/math/vec.h"
#include "penumbra/scene/scene.h"
#include "penumbra/util/flush_to_zero.h"

namespace penumbra {

class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice Handle() const { return device_; }

 private:
  RTCDevice device_ = nullptr;
};

class EmbreeScene {
 public:
  // Copies the mesh into Embree's buffers and builds the BVH (medium quality: faster to
  // build and to trace than high, docs/design.md section 4).
  EmbreeScene(const EmbreeDevice& device, const Scene& scene);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Closest hits of camera rays, in 16-wide coherent packets (the spans' sizes match).
  void IntersectCamera(std::span<const Ray> rays, std::span<RayHit> hits) const;
  // The same for rays made as packets: hits[16 p + i] for lane i of packets[p] (lanes past a
  // packet's count are left alone), tnear 0, tfar infinite.
  void IntersectCamera(std::span<const RayPacket16> packets, std::span<RayHit> hits) const;
  // Closest hits of incoherent rays (BSDF directions), in 16-wide packets, with every surface
  // hit from either side, as occlusion rays see them.
  void Intersect(std::span<const Ray> rays, std::span<RayHit> hits) const;
  // occluded[i] = 1 when something lies on rays[i] between tnear and tfar (incoherent
  // 16-wide packets).
  void Occluded(std::span<const Ray> rays, std::span<uint8_t> occluded) const;
  // The same through Embree's stream interface (rtcOccluded1M), for comparison: the packets
  // are the faster (penumbra_bench --benchmark_filter=Shadow; `penumbra bench`).
  void OccludedStream(std::span<const Ray> rays, std::span<uint8_t> occluded) const;

  double BuildMilliseconds() const { return buildMs_; }

 private:
  static void CullBackFaces(const RTCFilterFunctionNArguments* args);
  // camera: coherent packets that cull single-sided back faces; else incoherent, no culling.
  void IntersectPackets(std::span<const Ray> rays, std::span<RayHit> hits, bool camera) const;
  RTCScene scene_ = nullptr;
  const Scene* source_;
  std::vector<uint8_t> singleSided_;  // per triangle
  double buildMs_ = 0;
};

}  // namespace penumbra
