#pragma once
// Image error metrics for comparing renders with references.

#include <vector>

#include "penumbra/image/image.h"

namespace penumbra {

// Pixels to compare: 1 = use. An empty mask uses every pixel.
using PixelMask = std::vector<uint8_t>;

// Pixels where 'emission' is zero in every channel (to leave out directly seen emitters,
// whose edges mostly measure pixel-coverage aliasing).
PixelMask MaskOutEmitters(const Image& emission);

// Per-channel mean over the masked pixels.
Vec3f MaskedMean(const Image& image, const PixelMask& mask);

// Relative MSE: mean over masked pixels and channels of (a - b)^2 / (b^2 + epsilon).
double RelativeMse(const Image& test, const Image& reference, const PixelMask& mask, double epsilon = 0.01);

// Plain mean squared error over masked pixels and channels.
double Mse(const Image& test, const Image& reference, const PixelMask& mask);

}  // namespace penumbra
