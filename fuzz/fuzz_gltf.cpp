// libFuzzer target: a .gltf file (JSON) through LoadGltf. Seeds embed their buffers as
// data: URIs; a buffer or image named by a relative URI is looked up beside the input.

#include "fuzz_input.h"
#include "penumbra/scene/loaders.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return penumbra::fuzz::LoadInput("input.gltf", data, size, penumbra::LoadGltf);
}
