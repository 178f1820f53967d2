#include "penumbra/image/convolution.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace penumbra {

namespace {

constexpr int BandRows = 64;

int Radius(const std::vector<float>& kernel) {
  if (kernel.size() % 2 != 1) throw std::invalid_argument("filter kernels must have an odd number of taps");
  return int(kernel.size() / 2);
}

// For Border::Renormalize: the factor that restores the full kernel weight at each of n
// positions along an axis (1 away from the border).
std::vector<float> RenormalizationFactors(const std::vector<float>& kernel, int n) {
  const int r = Radius(kernel);
  double total = 0;
  for (float w : kernel) total += w;
  std::vector<float> factors(n);
  for (int i = 0; i < n; ++i) {
    double inside = 0;
    for (int k = 0; k < int(kernel.size()); ++k) {
      const int j = i + k - r;
      if (j >= 0 && j < n) inside += kernel[k];
    }
    factors[i] = inside != 0 ? float(total / inside) : 0.0f;
  }
  return factors;
}

}  // namespace

void FilterSeparably(int width, int height, int inputs, const std::vector<RowStage>& rowStages,
                     const std::vector<ColumnStage>& columnStages, Border border, const RowSource& source,
                     const RowSink& sink) {
  if (width <= 0 || height <= 0) return;
  int padX = 0, haloY = 0;
  for (const RowStage& s : rowStages) {
    if (s.input < 0 || s.input >= inputs) throw std::invalid_argument("row stage reads a missing input");
    padX = std::max(padX, Radius(s.kernel));
  }
  for (const ColumnStage& s : columnStages) {
    if (s.rowStage < 0 || s.rowStage >= int(rowStages.size()))
      throw std::invalid_argument("column stage reads a missing row stage");
    haloY = std::max(haloY, Radius(s.kernel));
  }
  const bool renormalize = border == Border::Renormalize;
  std::vector<std::vector<float>> factorsX, factorsY;
  if (renormalize) {
    for (const RowStage& s : rowStages) factorsX.push_back(RenormalizationFactors(s.kernel, width));
    for (const ColumnStage& s : columnStages) factorsY.push_back(RenormalizationFactors(s.kernel, height));
  }
  const int paddedWidth = width + 2 * padX, bandCapacity = BandRows + 2 * haloY;
  const int bands = (height + BandRows - 1) / BandRows;

  tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int>& range) {
    // Scratch: padded input rows, the band's row-stage outputs, one row of column outputs.
    thread_local std::vector<float> scratch;
    const size_t inputFloats = size_t(inputs) * paddedWidth,
                 rowFloats = size_t(rowStages.size()) * bandCapacity * width;
    scratch.resize(inputFloats + rowFloats + columnStages.size() * size_t(width));
    float* const inputBase = scratch.data();
    float* const rowBase = inputBase + inputFloats;
    float* const columnBase = rowBase + rowFloats;
    std::vector<float*> inputRows(inputs), columnRows(columnStages.size());
    for (int i = 0; i < inputs; ++i) inputRows[i] = inputBase + size_t(i) * paddedWidth + padX;
    for (size_t j = 0; j < columnStages.size(); ++j) columnRows[j] = columnBase + j * width;
    auto stageRow = [&](size_t stage, int bandRow) { return rowBase + (stage * bandCapacity + bandRow) * width; };

    for (int band = range.begin(); band != range.end(); ++band) {
      const int y0 = band * BandRows, y1 = std::min(height, y0 + BandRows);
      const int first = y0 - haloY, last = y1 + haloY;  // source rows [first, last)

      // Filter along rows every source row the band's columns reach.
      for (int sy = first; sy < last; ++sy) {
        const int bandRow = sy - first;
        if (renormalize && (sy < 0 || sy >= height)) {
          for (size_t s = 0; s < rowStages.size(); ++s) std::fill_n(stageRow(s, bandRow), width, 0.0f);
          continue;
        }
        source(std::clamp(sy, 0, height - 1), inputRows.data());
        for (int i = 0; i < inputs; ++i) {
          float* row = inputRows[i];
          for (int p = 1; p <= padX; ++p) {
            row[-p] = renormalize ? 0.0f : row[0];
            row[width - 1 + p] = renormalize ? 0.0f : row[width - 1];
          }
        }
        for (size_t s = 0; s < rowStages.size(); ++s) {
          const std::vector<float>& kernel = rowStages[s].kernel;
          const int r = int(kernel.size() / 2);
          const float* in = inputRows[rowStages[s].input] - r;
          float* out = stageRow(s, bandRow);
          for (int x = 0; x < width; ++x) out[x] = kernel[0] * in[x];
          for (size_t k = 1; k < kernel.size(); ++k) {
            const float w = kernel[k];
            const float* shifted = in + k;
            for (int x = 0; x < width; ++x) out[x] += w * shifted[x];
          }
          if (renormalize)
            for (int x = 0; x < width; ++x) out[x] *= factorsX[s][x];
        }
      }

      // Filter along columns, one output row at a time.
      for (int y = y0; y < y1; ++y) {
        for (size_t c = 0; c < columnStages.size(); ++c) {
          const std::vector<float>& kernel = columnStages[c].kernel;
          const int r = int(kernel.size() / 2);
          float* out = columnRows[c];
          const float* in0 = stageRow(columnStages[c].rowStage, y - r - first);
          for (int x = 0; x < width; ++x) out[x] = kernel[0] * in0[x];
          for (size_t k = 1; k < kernel.size(); ++k) {
            const float w = kernel[k];
            const float* in = in0 + k * width;
            for (int x = 0; x < width; ++x) out[x] += w * in[x];
          }
          if (renormalize) {
            const float f = factorsY[c][y];
            for (int x = 0; x < width; ++x) out[x] *= f;
          }
        }
        sink(y, columnRows.data());
      }
    }
  });
}

std::vector<float> GaussianKernel(float sigma, int radius) {
  std::vector<float> kernel(2 * radius + 1);
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) sum += kernel[i + radius] = std::exp(-0.5f * i * i / (sigma * sigma));
  for (float& k : kernel) k = float(k / sum);
  return kernel;
}

}  // namespace penumbra
