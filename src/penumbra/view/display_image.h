#pragma once
// How the viewer shows a linear image or one of its buffers (docs/viewer.md, "AOVs"): 8-bit
// RGBA for the window's texture, row 0 at the top. Radiance is scaled by 2^exposure, clamped
// and sRGB-encoded exactly as `penumbra render` writes a PNG (image_io.h), so that the
// window shows the CLI's pixels; a reflectance (albedo) is encoded without the exposure;
// a normal n is shown as n / 2 + 1/2; a quantity that is not a colour (the ratio, noise,
// filter radius, depth, history length) in false colour (magma), either on [0, 1] or on the
// range of its finite values in the image.

#include <cstdint>
#include <vector>

#include "penumbra/image/image.h"
#include "penumbra/view/view_state.h"

namespace penumbra {

struct DisplayImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width x height x 4, row 0 at the top
};

enum class DisplayKind {
  Radiance,     // exposure, clamp, sRGB
  Reflectance,  // clamp, sRGB
  Vector,       // v / 2 + 1/2, clamped, as stored
  UnitScalar,   // the mean of the channels in false colour over [0, 1]
  Scalar,       // the mean of the channels in false colour over the image's finite range
};
DisplayKind DisplayKindOf(ViewAov aov);

// The smallest and largest finite mean-of-channels value of the image (0, 1 when it has
// none; hi > lo always). Depth's background (infinite or 0) is left out by the caller's
// choice of 'skipZero'.
std::pair<float, float> FiniteRange(const Image& image, bool skipZero);
// Display RGB in [0, 1] of 'value' on [lo, hi] in magma.
Vec3f FalseColour(float value, float lo, float hi);
// One 8-bit sRGB code of a linear value as WritePng writes it (non-finite: 0).
uint8_t EncodeSrgb8(float linear);

DisplayImage ToDisplay(const Image& image, DisplayKind kind, float exposure);
// The same into 'out', reusing its memory (a frame loop allocates nothing).
void ToDisplay(const Image& image, DisplayKind kind, float exposure, DisplayImage& out);
// The linear image whose PNG (WritePng, exposure 0) has exactly these 8-bit RGB codes: each
// code sRGB-decoded (every code survives the round trip, tested). Alpha is dropped.
Image DecodeDisplay(const DisplayImage& image);

}  // namespace penumbra
