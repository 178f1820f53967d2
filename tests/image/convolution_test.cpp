// FilterSeparably against a direct 2-D sum, for both borders, kernels of different sizes
// (also wider than the image) and an antisymmetric one, on images of more than one band.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "penumbra/image/convolution.h"

namespace penumbra {
namespace {

std::vector<float> Plane(int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<float> p(size_t(w) * h);
  for (float& v : p) v = u(rng);
  return p;
}

// sum over the 2-D kernel kx(i) ky(j) of in(x + i - rx, y + j - ry), clamped or cut and renormalised.
double Direct(const std::vector<float>& in, int w, int h, int x, int y, const std::vector<float>& kx,
              const std::vector<float>& ky, Border border) {
  const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
  double sum = 0, inside = 0, total = 0;
  for (int j = 0; j < int(ky.size()); ++j)
    for (int i = 0; i < int(kx.size()); ++i) {
      int sx = x + i - rx, sy = y + j - ry;
      const double weight = double(kx[i]) * ky[j];
      total += weight;
      if (border == Border::Clamp) {
        sx = std::clamp(sx, 0, w - 1);
        sy = std::clamp(sy, 0, h - 1);
      } else if (sx < 0 || sy < 0 || sx >= w || sy >= h) {
        continue;
      }
      sum += weight * in[size_t(sy) * w + sx];
      inside += weight;
    }
  return border == Border::Clamp ? sum : sum * total / inside;
}

void CheckAgainstDirect(int w, int h, Border border) {
  const std::vector<float> a = Plane(w, h, 1), b = Plane(w, h, 2);
  const std::vector<float> wide = GaussianKernel(3.0f, 9), narrow = {0.25f, 0.5f, 0.25f};
  // Clamp: an antisymmetric derivative; Renormalize (meant for positive kernels): a lopsided one.
  const std::vector<float> derivative = border == Border::Clamp ? std::vector<float>{-1, -2, 0, 2, 1}
                                                                : std::vector<float>{0.1f, 0.2f, 0.3f, 0.25f, 0.15f};
  const std::vector<RowStage> rows = {{0, wide}, {1, narrow}, {1, derivative}};
  const std::vector<ColumnStage> columns = {{0, narrow}, {1, wide}, {2, wide}, {0, derivative}};
  const std::vector<std::pair<const std::vector<float>*, const std::vector<float>*>> kernels = {{&wide, &narrow},
                                                                                                {&narrow, &wide},
                                                                                                {&derivative, &wide},
                                                                                                {&wide, &derivative}};
  const std::vector<const std::vector<float>*> inputs = {&a, &b, &b, &a};
  std::vector<std::vector<float>> out(columns.size(), std::vector<float>(size_t(w) * h, -99));
  std::vector<int> seen(h, 0);
  FilterSeparably(
      w, h, 2, rows, columns, border,
      [&](int y, float* const* in) {
        std::copy_n(a.data() + size_t(y) * w, w, in[0]);
        std::copy_n(b.data() + size_t(y) * w, w, in[1]);
      },
      [&](int y, const float* const* filtered) {
        ++seen[y];
        for (size_t c = 0; c < columns.size(); ++c) std::copy_n(filtered[c], w, out[c].data() + size_t(y) * w);
      });
  for (int y = 0; y < h; ++y) ASSERT_EQ(seen[y], 1) << "row " << y;
  for (size_t c = 0; c < columns.size(); ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        EXPECT_NEAR(out[c][size_t(y) * w + x],
                    Direct(*inputs[c], w, h, x, y, *kernels[c].first, *kernels[c].second, border), 1e-4)
            << "stage " << c << " at " << x << ", " << y;
}

TEST(MetricSeparableFilter, ClampMatchesDirectSum) { CheckAgainstDirect(37, 150, Border::Clamp); }
TEST(MetricSeparableFilter, RenormalizeMatchesDirectSum) { CheckAgainstDirect(37, 150, Border::Renormalize); }
TEST(MetricSeparableFilter, ImagesSmallerThanTheKernel) {
  CheckAgainstDirect(3, 2, Border::Clamp);
  CheckAgainstDirect(3, 2, Border::Renormalize);
  CheckAgainstDirect(1, 1, Border::Renormalize);
}

TEST(MetricSeparableFilter, GaussianKernelIsNormalised) {
  const std::vector<float> k = GaussianKernel(1.5f, 5);
  ASSERT_EQ(k.size(), 11u);
  double sum = 0;
  for (float v : k) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_NEAR(k[6] / k[5], std::exp(-0.5 / 2.25), 1e-6);
}

}  // namespace
}  // namespace penumbra
