#pragma once
// `penumbra study SCENE`: every method of docs/design.md section 1 rendered at a list of sample
// counts, each timed (G-buffer included) and measured against one Monte Carlo reference,
// then written up as a CSV, a convergence plot and one HTML report (docs/study.md).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "penumbra/image/image.h"

namespace penumbra {

struct StudyOptions {
  std::string scene;
  std::string output;                                    // the report's folder; empty: SCENE-stem_study
  std::vector<int> spp = {1, 2, 4, 8};                   // shadow rays per light per pixel, G-buffer methods
  std::vector<int> monteCarloSpp = {1, 4, 16, 64, 256};  // the plain Monte Carlo curve
  // Frame counts K of the temporally accumulated ratio (a still camera, the smallest spp per
  // frame); empty: none.
  std::vector<int> frames = {1, 2, 4, 8, 16, 32, 64};
  std::string referenceFile;                      // an EXR; empty: render the reference
  int referenceSpp = 1024;                        // when rendering it (box-filtered pixels)
  std::optional<std::pair<int, int>> resolution;  // else the scene's, else 512 wide
  int camera = -1;
  uint64_t seed = 0;
  int threads = 0;  // 0: all cores
  // PNG exposure in stops, the same for every image; unset: AutoExposure of the reference.
  std::optional<float> exposure;
  bool quiet = false;
  // The light-count sweep (light_sweep.h): the counts k (empty: none) and the ray budgets.
  std::vector<int> lightCounts;
  std::vector<int> rayBudgets = {8};
};

// "1,2,4" -> {1, 2, 4}; throws std::invalid_argument naming 'option' unless every item is
// an integer in [1, 65536], and the list is non-empty and free of repeats.
std::vector<int> ParseSppList(const std::string& text, const std::string& option);
// The same for a list of frame counts ("1,2,4,...,64"), items in [1, 4096].
std::vector<int> ParseFrameList(const std::string& text, const std::string& option);

// One measured render.
struct StudyRun {
  std::string method;  // key: ratio, ratio-raw, stochastic, stochastic-denoise, average-visibility,
                       //   hard-shadow, analytic, monte-carlo, ratio-frames
  std::string label;   // as a user would type it: "ratio --no-denoise"
  int spp = 0;         // 0 for analytic; per frame for ratio-frames
  int frames = 1;      // ratio-frames: the K frames accumulated (the time is theirs, summed)
  double milliseconds = 0;
  double rmse = 0, relMse = 0, mrae = 0, ssim = 0, flipMean = 0;
  std::string image;            // relative paths in the output folder: PNG and EXR of the image,
  std::string exr, errorImage;  // and its FLIP error map
};

// The temporal-stability figure: the mean per-pixel temporal standard deviation of one
// configuration (temporal_study.h) on the still camera and on the study's dolly.
struct StudyStability {
  std::string key, label;  // key: ratio-accumulated, ratio-single-frame, ratio-single-frame-jittered,
                           //   stochastic-denoise-accumulated, analytic
  double stillStd = 0, dollyStd = 0;
  double meanLuminance = 0;  // of the still camera's frames
};

// The equal-error speed-up: the time plain Monte Carlo needs for the error 'error'
// (interpolated along its curve in log-log, or extrapolated from its two nearest points),
// over 'time'.
struct Speedup {
  bool valid = false;
  bool extrapolated = false;
  double error = 0, time = 0, monteCarloTime = 0, factor = 0;
};
// 'curve': (time, error) points of Monte Carlo, any order, errors > 0.
Speedup EqualErrorSpeedup(std::vector<std::pair<double, double>> curve, double error, double time);

// The exposure (stops) that maps the 99th percentile of the reference's luminance, over
// the pixels that do not see an emitter ('emitter' is 1 where one is seen; may be empty),
// to 1: bright highlights just clip, the rest of the image is readable. 0 for a black image.
float AutoExposure(const Image& reference, const std::vector<uint8_t>& emitter);

// Runs the study; throws InputError / std::invalid_argument on bad input before writing
// anything. Returns the process exit status (0).
int RunStudy(const StudyOptions& options);

}  // namespace penumbra
