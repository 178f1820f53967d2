// libFuzzer target: a penumbra JSON scene through LoadJsonScene. Beside the input lies
// mesh.obj, a small room with an emissive quad, so that seeds which say "mesh": "mesh.obj"
// also exercise replace_lights and lights added to a mesh's own.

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

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  penumbra::fuzz::WriteFile("mesh.obj", reinterpret_cast<const uint8_t*>(MeshObj), sizeof MeshObj - 1);
  penumbra::fuzz::WriteFile("mesh.mtl", reinterpret_cast<const uint8_t*>(MaterialsMtl), sizeof MaterialsMtl - 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return penumbra::fuzz::LoadInput("input.json", data, size, penumbra::LoadJsonScene);
}
