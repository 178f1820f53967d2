#pragma once
// The radiance image of a textured quad light (docs/lights.md, "Textured quads"): linear RGB
// over the quad's unit square of (u, v), u along edge_u and v along edge_v from the corner.
// The image's bottom-left pixel lies at the corner: seen from the side the quad emits to, with
// edge_u pointing right, edge_v points up and the image is upright.
//
// Two views of the same image:
// - Radiance: what the light emits, bilinear between texel centres, clamped at the edges. The
//   reference, the shadow rays' U_N and S_N, the camera and the analytic U's cells (CellMean: its
//   mean over each) see this.
// - Sample / Pdf: a point of the square in proportion to the luminance of each texel's 3x3
//   neighbourhood's brightest texel (so that the density is positive wherever the bilinear
//   radiance is), piecewise constant over the texels.

#include <vector>

#include "penumbra/math/vec.h"

namespace penumbra {

class LightTexture {
 public:
  // width x height linear RGB texels, row by row from the image's top. Throws
  // std::invalid_argument for an empty image or a texel that is negative or not finite.
  LightTexture(int width, int height, std::vector<Vec3f> texels);
  int Width() const { return width_; }
  int Height() const { return height_; }
  // The mean of Radiance over the square (the mean of the texels: bilinear interpolation with
  // clamped edges keeps it).
  Vec3f Mean() const { return mean_; }
  Vec3f Radiance(Vec2f uv) const;
  // The analytic U's cells (AreaLight::TextureCells): CellsPerSide a side, fewer for a texture
  // narrower than that, CellsU() x CellsV() in all.
  static constexpr int CellsPerSide = 3;
  int CellsU() const { return cellsU_; }
  int CellsV() const { return cellsV_; }
  // The mean of Radiance over cell (i, j), [i / CellsU, (i + 1) / CellsU] x [j / CellsV, ...]
  // (computed once: the bilinear pieces' centres weighted by their areas, exact).
  Vec3f CellMean(int i, int j) const { return cellMeans_[size_t(j) * size_t(cellsU_) + size_t(i)]; }
  // A point of the square and its density there (0 only where the whole image is black: then
  // the point is the centre).
  Vec2f Sample(Vec2f u, float& pdf) const;
  // The density at uv, clamped to the square (a point on the light's edge may round outside).
  float Pdf(Vec2f uv) const;

 private:
  Vec3f At(int x, int y) const { return texels_[size_t(y) * size_t(width_) + size_t(x)]; }
  int TexelIndex(Vec2f uv) const;
  Vec3f ComputeCellMean(int i, int j) const;
  int width_ = 0, height_ = 0;
  std::vector<Vec3f> texels_;  // rows from v = 1 (the image's top) down
  Vec3f mean_;
  int cellsU_ = 0, cellsV_ = 0;
  std::vector<Vec3f> cellMeans_;
  // The sampling weights' cumulative sums: over the rows (height + 1) and along each row
  // (height x (width + 1)), and each texel's density over the square.
  std::vector<float> rowCdf_, columnCdf_, density_;
};

}  // namespace penumbra
