#pragma once
// Regions of interest for the study's zoomed crops, chosen from the images themselves.

#include <string>
#include <vector>

#include "penumbra/image/image.h"
#include "penumbra/render/gbuffer.h"

namespace penumbra {

struct CropRegion {
  std::string name, description;
  int x = 0, y = 0, size = 0;  // a size x size window with top-left (x, y)
  float exposure = 0;          // stops, for showing its crops
};

// Side of the square crop window for a width x height image: an eighth of the shorter
// side, at least 8 pixels (at most the shorter side).
int CropWindowSize(int width, int height);

// Up to two windows: "penumbra", where the visibility v = reference / unshadowed (U, the
// analytic image) is most often strictly between 0 and 1 (weight 4v(1 - v) min(1, U / U90)
// on non-emitting pixels, U90 the 90th percentile of U; nothing where U < U90 / 20), and "highlight", the brightest
// reference window on glossy surfaces (GGX alpha < 0.25; on any surface if none is glossy) that overlaps the first by
// at most a quarter. Windows without any weight are left out.
std::vector<CropRegion> ChooseCropRegions(const Image& reference, const Image& unshadowed, const GBuffer& gbuffer);

// The window cut out of 'image' and enlarged 'scale' times, nearest neighbour.
Image CropAndEnlarge(const Image& image, const CropRegion& region, int scale);

}  // namespace penumbra
