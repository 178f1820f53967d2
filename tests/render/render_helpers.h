#pragma once
// Shared helpers for whole-render tests.

#include <functional>
#include <string>
#include <vector>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/image.h"
#include "penumbra/math/rng.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/lighting.h"
#include "penumbra/render/reference.h"
#include "penumbra/scene/scene.h"

namespace penumbra::test {

// A double-sided Lambertian material (metallic 0, specular 0).
Material LambertMaterial(Vec3f albedo, const std::string& name = "lambert");

// Appends the quad 'corners' (two triangles 0 1 2, 0 2 3) as a new object named 'name'.
void AddQuad(Scene& scene, std::vector<Vec3f> corners, uint32_t material, const std::string& name);

// A glossy floor (y = 0, roughness 0.35) seen from above at an angle, optionally with a
// floating square above it (y = 0.6) that casts a soft shadow; no lights (add them, then
// ComputeBounds).
Scene GlossyFloorScene(bool occluder);

// A white Lambert floor (y = 0, 6 x 6 m) seen straight down from 0.5 m above the origin with a
// field of view of yfov: the closed-form tests read its centre pixels. No lights (add them,
// then ComputeBounds).
Scene WhiteFloorSeenFromAbove(float yfov);

// GlossyFloorScene with its floor made Lambert 0.8 (roughness < 0) or a white GGX conductor of
// that roughness, lit by 'light' (which is geometry too: AddExplicitLight).
Scene FloorUnderLight(AreaLight light, float roughness, bool occluder);

// What a user gets from --method ratio (denoised, edges antialiased), from the first camera.
Image RenderRatioFrame(const Scene& scene, int width, int height, int spp);

// A candidate image against a reference over all pixels: the ratio of their mean greens and
// the relMSE.
struct ImageComparison {
  double meanRatio, relMse;
};
ImageComparison CompareImages(const Image& candidate, const Image& reference);

// A direction uniform on the unit sphere.
Vec3f UniformSphere(Rng& rng);

// A shading point at 'p' with geometric normal 'ng', its shading normal bent from it at random
// by up to 'bend', seen from 'wo' (flipped onto ng's side); its BSDF is the caller's to set.
SurfacePoint BentSurface(Vec3f p, Vec3f ng, Vec3f wo, float bend, Rng& rng);
// A one-row G-buffer holding these surface points (their shading frames' z as the normal).
GBuffer GBufferOf(const std::vector<SurfacePoint>& points);
// The indices of all of its pixels, in order.
std::vector<uint32_t> AllPixels(const GBuffer& g);

// Renders 'scene' with --method analytic (G-buffer + LTC) from its first camera.
Image RenderAnalyticImage(const Scene& scene, int width, int height);

// Renders 'scene' with the reference renderer from its first camera.
Image RenderReferenceImage(const Scene& scene, int width, int height, const ReferenceOptions& options);

// The G-buffer and lighting pass of 'scene' from its first camera.
struct LightingRender {
  GBuffer gbuffer;
  LightingBuffers buffers;
  RenderStats stats;
};
LightingRender RenderLightingPass(const Scene& scene, int width, int height, const LightingOptions& options);

// Loads a scene file and renders it.
Image RenderReferenceFile(const std::string& path, int width, int height, const ReferenceOptions& options);

// Per-pixel mean and variance (of one render) over 'count' renders with seeds 1000 + k.
struct SeedStatistics {
  Image mean, variance;
};
SeedStatistics RenderSeeds(const Scene& scene, int width, int height, ReferenceOptions options, int count);
// Per-pixel mean and variance (of one image) of render(k) for k = 0 .. count - 1.
SeedStatistics SeedStatisticsOf(int count, const std::function<Image(int)>& render);

}  // namespace penumbra::test
