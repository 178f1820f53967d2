// The shortest correct use of the penumbra library: load a scene, cast the G-buffer, render
// one denoised ratio-estimator frame (analytic LTC shading times the denoised ratio of
// stochastic shadowed and unshadowed estimates, Heitz, Hill & McGuire 2018) and write it.
//
//   minimal SCENE OUT.exr [WIDTH HEIGHT]
//
// The image equals `penumbra render SCENE --method ratio -r WIDTHxHEIGHT -o OUT.exr` (the
// defaults of both: one shadow ray per light and pixel, seed 0, the scene's first camera).

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/image_io.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/scene/loaders.h"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: %s SCENE OUT.exr [WIDTH HEIGHT]\n", argv[0]);
    return 2;
  }
  try {
    const penumbra::Scene scene = penumbra::LoadScene(argv[1]);  // glTF, OBJ or JSON
    const int width = argc == 5 ? std::atoi(argv[3]) : 512, height = argc == 5 ? std::atoi(argv[4]) : 512;

    // Embree's BVH over the scene's triangles.
    penumbra::EmbreeDevice device;
    const penumbra::EmbreeScene accel(device, scene);

    // One primary ray per pixel: the surfaces every later pass shades.
    penumbra::RenderStats stats;
    stats.width = width;
    stats.height = height;
    const penumbra::Camera camera = penumbra::SelectCamera(scene, -1);
    const penumbra::GBuffer gbuffer = penumbra::RenderGBuffer(scene, accel, camera, width, height, stats);

    // The lighting pass (U, U_N, S_N), the shadow denoiser, the composite, edge anti-aliasing.
    penumbra::FrameOptions options;  // method ratio, 1 spp, denoised
    options.lighting.progressBar = false;
    penumbra::FrameRenderer renderer(options);
    const penumbra::Image& image = renderer.Render(scene, accel, gbuffer, stats);

    penumbra::WriteExr(argv[2], {{"", &image}});
    std::printf("%s: %dx%d, %s\n", argv[2], width, height, stats.Summary().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "minimal: error: %s\n", e.what());
    return 1;
  }
}
