// libFuzzer target: a penumbra JSON scene through LoadJsonScene. Beside the input lies
// mesh.obj, a small room with an emissive quad, so that seeds which say "mesh": "mesh.obj"
// also exercise replace_lights and lights added to a mesh's own, and checker.png (the 2x2
// texture of tests/data/scenes), for quad lights with "texture": "checker.png".

#include "fuzz_input.h"
#include "penumbra/scene/loaders.h"

namespace {

const char MeshObj[] =
    "# floor, and a ceiling quad that emits\n"
    "mtllib mesh.mtl\n"
    "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\n"
    "v -0.5 2 -0.5\nv 0.5 2 -0.5\nv 0.5 2 0.5\nv -0.5 2 0.5\n"
    "usemtl floor\nf 1 4 3 2\n"
    "usemtl lamp\nf 5 6 7 8\n";
const char MaterialsMtl[] = "newmtl floor\nKd 0.8 0.8 0.8\nnewmtl lamp\nKd 0 0 0\nKe 10 10 10\n";
const uint8_t CheckerPng[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d,
    0x49, 0x48, 0x44, 0x52, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x02,
    0x08, 0x06, 0x00, 0x00, 0x00, 0x72, 0xb6, 0x0d, 0x24, 0x00, 0x00, 0x00,
    0x19, 0x49, 0x44, 0x41, 0x54, 0x78, 0xda, 0x63, 0xf8, 0xdf, 0xc0, 0xf0,
    0x9f, 0xc1, 0xe1, 0xff, 0x7f, 0x06, 0xae, 0x13, 0x72, 0xff, 0x81, 0xa0,
    0x01, 0x00, 0x53, 0xcc, 0x0a, 0x29, 0x08, 0xe1, 0xd6, 0x65, 0x00, 0x00,
    0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82,
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  penumbra::fuzz::WriteFile("mesh.obj", reinterpret_cast<const uint8_t*>(MeshObj), sizeof MeshObj - 1);
  penumbra::fuzz::WriteFile("mesh.mtl", reinterpret_cast<const uint8_t*>(MaterialsMtl), sizeof MaterialsMtl - 1);
  penumbra::fuzz::WriteFile("checker.png", CheckerPng, sizeof CheckerPng);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return penumbra::fuzz::LoadInput("input.json", data, size, penumbra::LoadJsonScene);
}
