// libFuzzer target: a PNG file through ReadPng (compare's candidate and reference images).

#include "fuzz_input.h"
#include "penumbra/image/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return penumbra::fuzz::LoadInput("input.png", data, size, penumbra::ReadPng);
}
