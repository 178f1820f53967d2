#include "penumbra/study/regions.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace penumbra {

namespace {

// The window of side 'size' with the largest sum of 'weight' (a summed-area table), that
// overlaps 'avoid' (if given) by at most a quarter of its area.
std::optional<CropRegion> BestWindow(const std::vector<double>& weight, int width, int height, int size,
                                     const CropRegion* avoid) {
  std::vector<double> sat(size_t(width + 1) * (height + 1), 0.0);
  auto S = [&](int x, int y) -> double& { return sat[size_t(y) * (width + 1) + x]; };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      S(x + 1, y + 1) = weight[size_t(y) * width + x] + S(x, y + 1) + S(x + 1, y) - S(x, y);
  double best = 0;
  std::optional<CropRegion> region;
  for (int y = 0; y + size <= height; ++y)
    for (int x = 0; x + size <= width; ++x) {
      if (avoid) {
        const int ox = std::max(0, std::min(x + size, avoid->x + avoid->size) - std::max(x, avoid->x));
        const int oy = std::max(0, std::min(y + size, avoid->y + avoid->size) - std::max(y, avoid->y));
        if (4 * ox * oy > size * size) continue;
      }
      const double sum = S(x + size, y + size) - S(x, y + size) - S(x + size, y) + S(x, y);
      if (sum > best * (1 + 1e-9) + 1e-12) best = sum, region = CropRegion{"", "", x, y, size};
    }
  return region;
}

}  // namespace

int CropWindowSize(int width, int height) {
  const int shorter = std::min(width, height);
  return std::min(shorter, std::max(8, shorter / 8));
}

std::vector<CropRegion> ChooseCropRegions(const Image& reference, const Image& unshadowed, const GBuffer& g) {
  const int width = reference.Width(), height = reference.Height();
  const int size = CropWindowSize(width, height);
  const size_t n = size_t(width) * height;
  // The light level of the lit surfaces: the 90th percentile of U (emitters left out).
  std::vector<float> lit;
  for (size_t i = 0; i < n; ++i)
    if (g.valid[i] && MaxComponent(g.emitted[i]) == 0)
      lit.push_back(Luminance(unshadowed.Rgb(int(i % width), int(i / width))));
  double litLevel = 0;
  if (!lit.empty()) {
    const size_t k = std::min(lit.size() - 1, size_t(0.9 * double(lit.size())));
    std::nth_element(lit.begin(), lit.begin() + k, lit.end());
    litLevel = lit[k];
  }
  auto emitter = [&](size_t i) { return g.valid[i] && MaxComponent(g.emitted[i]) > 0; };

  // Weigh partial visibility for the penumbra window.
  std::vector<double> penumbra(n, 0.0), highlight(n, 0.0), bright(n, 0.0);
  bool anyGlossy = false;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t i = g.Index(x, y);
      if (!g.valid[i] || emitter(i)) continue;
      const double u = Luminance(unshadowed.Rgb(x, y)), r = Luminance(reference.Rgb(x, y));
      if (u > 0.05 * litLevel && litLevel > 0) {
        // Partial visibility, weighed by how much light there is to shadow.
        const double v = std::clamp(r / u, 0.0, 1.0);
        penumbra[i] = 4 * v * (1 - v) * std::min(1.0, u / litLevel);
      }
      bright[i] = r;
      if (g.bsdf[i].alpha < 0.25f && g.bsdf[i].HasSpecular()) highlight[i] = r, anyGlossy = anyGlossy || r > 0;
    }

  std::vector<CropRegion> regions;
  if (auto p = BestWindow(penumbra, width, height, size, nullptr)) {
    p->name = "penumbra";
    p->description = "the window with the most partly visible light (soft shadow edges)";
    regions.push_back(*p);
  }
  const CropRegion* avoid = regions.empty() ? nullptr : &regions[0];
  if (auto h = BestWindow(anyGlossy ? highlight : bright, width, height, size, avoid)) {
    h->name = "highlight";
    h->description = anyGlossy ? "the brightest window on glossy surfaces (specular highlights)"
                               : "the brightest window (the scene has no glossy surface)";
    regions.push_back(*h);
  }
  return regions;
}

Image CropAndEnlarge(const Image& image, const CropRegion& region, int scale) {
  Image crop(region.size * scale, region.size * scale, 3);
  for (int y = 0; y < crop.Height(); ++y)
    for (int x = 0; x < crop.Width(); ++x) crop.SetRgb(x, y, image.Rgb(region.x + x / scale, region.y + y / scale));
  return crop;
}

}  // namespace penumbra
