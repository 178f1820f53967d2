// libFuzzer target: a .glb file (binary glTF: header, JSON chunk, BIN chunk) through LoadGltf.

#include "fuzz_input.h"
#include "penumbra/scene/loaders.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return penumbra::fuzz::LoadInput("input.glb", data, size, penumbra::LoadGltf);
}
