#include "penumbra/image/ssim.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "penumbra/image/convolution.h"
#include "penumbra/image/srgb.h"

namespace penumbra {

namespace {

// One pair of planes to compare, with the shifts (their global means) that their second
// moments are taken about: variances do not change, and E[a^2] - E[a]^2 does not cancel
// in float precision.
struct PlanePair {
  const float* a;
  const float* b;
  float shiftA = 0, shiftB = 0;
};

float MeanOf(const float* p, size_t n) {
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += p[i];
  return n ? float(sum / n) : 0.0f;
}

// The SSIM maps of several plane pairs of size w x h, handed over row by row: consume(y,
// pair, row of w values).
void SsimOfPlanes(int w, int h, const std::vector<PlanePair>& pairs, float dynamicRange, const SsimOptions& options,
                  const std::function<void(int y, int pair, const float* row)>& consume) {
  const std::vector<float> window = GaussianKernel(options.sigma, options.radius);
  // Per pair, five inputs: a, b, (a - sa)^2, (b - sb)^2, (a - sa)(b - sb); each Gaussian-blurred
  // gives the local statistics of Wang et al. Eqs. 14-16.
  const int inputs = 5 * int(pairs.size());
  std::vector<RowStage> rows;
  std::vector<ColumnStage> columns;
  for (int i = 0; i < inputs; ++i) {
    rows.push_back({i, window});
    columns.push_back({i, window});
  }
  const double c1 = double(options.k1 * dynamicRange) * (options.k1 * dynamicRange);
  const double c2 = double(options.k2 * dynamicRange) * (options.k2 * dynamicRange);
  FilterSeparably(
      w, h, inputs, rows, columns, Border::Renormalize,
      [&](int y, float* const* in) {
        for (size_t p = 0; p < pairs.size(); ++p) {
          const float* a = pairs[p].a + size_t(y) * w;
          const float* b = pairs[p].b + size_t(y) * w;
          float* const* out = in + 5 * p;
          for (int x = 0; x < w; ++x) {
            const float da = a[x] - pairs[p].shiftA, db = b[x] - pairs[p].shiftB;
            out[0][x] = a[x];
            out[1][x] = b[x];
            out[2][x] = da * da;
            out[3][x] = db * db;
            out[4][x] = da * db;
          }
        }
      },
      [&](int y, const float* const* blurred) {
        thread_local std::vector<float> row;
        row.resize(w);
        for (size_t p = 0; p < pairs.size(); ++p) {
          const float* const* s = blurred + 5 * p;
          for (int x = 0; x < w; ++x) {
            const double ma = s[0][x], mb = s[1][x], da = ma - pairs[p].shiftA, db = mb - pairs[p].shiftB;
            const double varA = s[2][x] - da * da, varB = s[3][x] - db * db, cov = s[4][x] - da * db;
            // Eq. 13.
            row[x] = float((2 * ma * mb + c1) * (2 * cov + c2) / ((ma * ma + mb * mb + c1) * (varA + varB + c2)));
          }
          consume(y, int(p), row.data());
        }
      });
}

}  // namespace

Image SsimMap(const Image& a, const Image& b, float dynamicRange, const SsimOptions& options) {
  if (a.Width() != b.Width() || a.Height() != b.Height() || a.Channels() != 1 || b.Channels() != 1)
    throw std::invalid_argument("SSIM needs two one-channel images of one size");
  const int w = a.Width();
  Image map(w, a.Height(), 1);
  const PlanePair pair{a.Data(), b.Data(), MeanOf(a.Data(), a.PixelCount()), MeanOf(b.Data(), b.PixelCount())};
  SsimOfPlanes(w, a.Height(), {pair}, dynamicRange, options,
               [&](int y, int, const float* row) { std::copy_n(row, w, map.Data() + size_t(y) * w); });
  return map;
}

SsimResult Ssim(const Image& test, const Image& reference, const PixelMask& mask, const SsimOptions& options) {
  if (test.Width() != reference.Width() || test.Height() != reference.Height())
    throw std::invalid_argument("images differ in size");
  if (!mask.empty() && mask.size() != test.PixelCount())
    throw std::invalid_argument("mask size differs from image size");
  const int w = test.Width(), h = test.Height();
  const size_t n = test.PixelCount();
  // What a display shows: each channel clamped to [0, 1] and sRGB-encoded.
  std::vector<float> display(6 * n);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const size_t i = size_t(y) * w + x;
        display[c * n + i] = LinearToSrgb(Clamp(test.Rgb(x, y)[c], 0, 1));
        display[(3 + c) * n + i] = LinearToSrgb(Clamp(reference.Rgb(x, y)[c], 0, 1));
      }
  std::vector<PlanePair> pairs;
  for (int c = 0; c < 3; ++c) {
    const float* a = display.data() + c * n;
    const float* b = display.data() + (3 + c) * n;
    pairs.push_back({a, b, MeanOf(a, n), MeanOf(b, n)});
  }
  SsimResult result;
  result.map = Image(w, h, 1);
  std::vector<double> rowSums(size_t(h) * 3, 0.0);
  SsimOfPlanes(w, h, pairs, 1.0f, options, [&](int y, int c, const float* row) {
    float* map = result.map.Data() + size_t(y) * w;
    double sum = 0;
    for (int x = 0; x < w; ++x) {
      map[x] += row[x] / 3;
      if (mask.empty() || mask[size_t(y) * w + x]) sum += row[x];
    }
    rowSums[size_t(y) * 3 + c] = sum;
  });
  size_t count = 0;
  for (size_t i = 0; i < n; ++i) count += mask.empty() || mask[i];
  for (int c = 0; c < 3; ++c) {
    double sum = 0;
    for (int y = 0; y < h; ++y) sum += rowSums[size_t(y) * 3 + c];
    result.ssim.channel[c] = count ? sum / count : 1.0;
  }
  result.ssim.overall = (result.ssim.channel[0] + result.ssim.channel[1] + result.ssim.channel[2]) / 3;
  return result;
}

}  // namespace penumbra
