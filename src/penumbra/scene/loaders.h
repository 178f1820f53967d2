#pragma once
// Scene loaders. Each throws InputError naming the file and the problem on bad input.

#include <string>

#include "penumbra/scene/scene.h"

namespace penumbra {

// glTF 2.0 (.gltf or .glb).
Scene LoadGltf(const std::string& path);
// Wavefront OBJ + MTL (see docs/scenes.md for the material mapping).
Scene LoadObj(const std::string& path);
// penumbra's JSON scene file (docs/scenes.md): names a mesh file and adds or overrides
// the camera, the resolution and explicit lights.
Scene LoadJsonScene(const std::string& path);
// By extension: .gltf/.glb, .obj, .json.
Scene LoadScene(const std::string& path);

}  // namespace penumbra
