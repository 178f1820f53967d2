// libFuzzer target: an OBJ file through LoadObj. The input is also its own material library:
// a seed that says "mtllib input.obj" has its newmtl/Kd/... lines read as MTL (the OBJ
// reader ignores them, the MTL reader ignores v/f/...), so one input fuzzes both parsers.

#include "fuzz_input.h"
#include "penumbra/scene/loaders.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return penumbra::fuzz::LoadInput("input.obj", data, size, penumbra::LoadObj);
}
