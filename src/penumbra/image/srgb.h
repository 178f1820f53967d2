#pragma once
// The sRGB transfer function (IEC 61966-2-1): the encoding of 8-bit colour textures and PNGs.

namespace penumbra {

float SrgbToLinear(float v);  // encoded value in [0, 1] -> linear
float LinearToSrgb(float v);  // linear in [0, 1] -> encoded

}  // namespace penumbra
