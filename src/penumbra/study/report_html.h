#pragma once
// The study's report.html: one page, readable without the code, that links only to
// files in its own folder (images by relative path; no scripts, no external URLs).

#include <string>
#include <vector>

#include "penumbra/study/light_sweep.h"
#include "penumbra/study/regions.h"
#include "penumbra/study/study.h"

namespace penumbra {

// An image of the gallery: a method at the sample count shown, or the reference.
struct GalleryEntry {
  std::string label, caption;
  std::string image, errorImage;   // relative paths (errorImage empty for the reference)
  std::vector<std::string> crops;  // one per region, relative paths
};

// The equal-error speed-up of the accumulated ratio at K frames.
struct FramesSpeedup {
  int frames = 0;
  Speedup relMse, flip;
};

struct StudyReport {
  std::string scene, camera;
  int width = 0, height = 0, lights = 0, threads = 0;
  size_t triangles = 0;
  std::string referenceDescription;
  float exposure = 0;
  bool autoExposure = false;  // chosen from the reference (AutoExposure), not --exposure
  int shownSpp = 0;           // the sample count of the gallery's G-buffer methods
  std::vector<GalleryEntry> gallery;
  std::vector<CropRegion> regions;
  std::string shadowRatio, shadowRatioRaw;  // S/U of the ratio run: denoised and raw
  std::vector<StudyRun> runs;
  std::string plot, plotFlip, csv;                 // relative paths (plots: relMSE and FLIP against time)
  Speedup speedup, speedupFlip;                    // by relMSE and by mean FLIP
  std::vector<FramesSpeedup> framesSpeedups;       // of ratio --frames K, for every K
  std::vector<StudyStability> stability;           // the temporal-stability figure
  std::string stabilityDescription, stabilityCsv;  // its camera path, in words; its CSV
  std::vector<LightSweepRun> lightSweep;           // empty: no sweep
  std::string lightSweepPlot, lightSweepCsv;
  int lightSweepReferenceSpp = 0;
};

std::string StudyReportHtml(const StudyReport& report);

}  // namespace penumbra
