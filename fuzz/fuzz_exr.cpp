// libFuzzer target: an OpenEXR file through ReadExr (compare's and study's reference images).

#include "fuzz_input.h"
#include "penumbra/image/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return penumbra::fuzz::LoadInput("input.exr", data, size, penumbra::ReadExr);
}
