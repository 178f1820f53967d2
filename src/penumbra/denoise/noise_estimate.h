#pragma once
// The denoiser's first two passes: how noisy the shadow ratio r = S_N/U_N is around each
// pixel, by total variation along lines (Heitz, Hill & McGuire 2018; docs/design.md "Denoiser"
// 1–2), and the 3×3 box blur of that estimate.
//
// Why total variation and not variance: a hard shadow edge and white noise can have the
// same variance, but along a line the edge has one jump (two second differences) where the
// noise has one at almost every sample. Summing |r(i−1) − 2r(i) + r(i+1)| sees the
// difference; variance does not (tests/denoise/denoise_test.cpp shows both).

#include <cstdint>
#include <span>
#include <vector>

#include "penumbra/util/pixel_memory.h"

namespace penumbra {

// The ratio image with a border of Pad pixels on every side, so that the estimator's
// vector loops may read past the image edge (what they read there is never used).
class PaddedPlane {
 public:
  void Resize(int width, int height, int pad);
  int Width() const { return width_; }
  int Height() const { return height_; }
  int Pad() const { return pad_; }
  int Stride() const { return width_ + 2 * pad_; }
  float* Row(int y) { return data_.data() + (size_t(y) + pad_) * Stride() + pad_; }
  const float* Row(int y) const { return data_.data() + (size_t(y) + pad_) * Stride() + pad_; }

 private:
  int width_ = 0, height_ = 0, pad_ = 0;
  PixelVector<float> data_;
};

class NoiseEstimator {
 public:
  // Pixels of a row that share their lines' start angle (a vector's width in AVX2).
  static constexpr int Block = 8;
  // Start angles are one of this many steps of [0, π/lines).
  static constexpr int AngleSteps = 256;

  // noise (width·height, row-major) in [0, 1] from the ratio (padded by at least
  // halfLength + 2). Per pixel: lineCount lines through the pixel centre, the first at a
  // random start angle in [0, π/lineCount), the others π/lineCount apart. The angle is
  // hashed from seed, row and run of Block pixels along the row: the pixels of a run share
  // their lines' directions, so a run's samples are vector loads (it changes little: the
  // estimate is box-blurred next). Each line takes 2·halfLength + 1 samples one pixel apart
  // along its major axis (x for lines within 45° of horizontal, y otherwise), linearly
  // interpolated between the two nearest pixels along the other axis: so a linear ratio has
  // second differences of 0, which nearest-pixel stepping (a staircase) would not give.
  // Near the border a line keeps its samples inside the image. Its value is
  // clamp(sqrt(mean|Δ²|·(2R_e − 1)/R_e)/1.5, 0, 1), i.e. clamp(sqrt(Σ|Δ²|/R_e)/1.5, 0, 1)
  // for a whole line; the pixel keeps the largest. Pixels whose whole (2·halfLength + 3)²
  // window holds one value are 0 without sampling (exact: every second difference is 0).
  void Estimate(const PaddedPlane& ratio, int halfLength, int lineCount, uint64_t seed, std::span<float> noise);

  // The same estimate for one pixel, sample by sample (the reference the tests hold the
  // vectorised rows to: they agree to the bit).
  float EstimateAt(const PaddedPlane& ratio, int x, int y, int halfLength, int lineCount, uint64_t seed);

  // Where the samples of the line through pixel (x, y) fall, for each start-angle step and
  // line: sample k (k = −R_e..R_e) is at major-axis offset k and minor-axis offset
  // floor[k] + frac[k], both from k·slope.
  struct LineTable {
    int halfLength = 0, lineCount = 0;
    std::vector<uint8_t> yMajor;  // [step·lines + line]
    std::vector<float> slope;     // [step·lines + line], in [-1, 1]
    std::vector<int> floor;       // [(step·lines + line)·(2R_e + 1) + k + R_e]
    std::vector<float> frac;      // same
    void Build(int halfLength, int lineCount);
  };

 private:
  void MarkActive(const PaddedPlane& ratio, int halo);

  LineTable lines_;
  std::vector<uint8_t> varies_, active_;  // per run of Block pixels: which windows hold more than one value
};

// Pass 2: the mean of in over the valid pixels (valid != 0) of each 3×3 neighbourhood
// inside the image; 0 at invalid pixels.
void BoxBlur3x3(std::span<const float> in, std::span<const uint8_t> valid, int width, int height, std::span<float> out);

}  // namespace penumbra
