#include "penumbra/study/study.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/comparison.h"
#include "penumbra/image/image_io.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/edge_antialias.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/methods.h"
#include "penumbra/render/reference.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/study/light_sweep.h"
#include "penumbra/study/median_time.h"
#include "penumbra/study/regions.h"
#include "penumbra/study/report_html.h"
#include "penumbra/study/svg_plot.h"
#include "penumbra/study/temporal_study.h"
#include "penumbra/util/error.h"
#include "penumbra/util/log.h"
#include "penumbra/util/output_file.h"
#include "penumbra/util/path.h"
#include "penumbra/util/progress.h"

namespace penumbra {

namespace fs = std::filesystem;

namespace {

// "1,2,4" -> {1, 2, 4}, sorted; throws unless every item is an integer in [1, max], and the
// list is non-empty and free of repeats. 'what': the items, for the message.
std::vector<int> ParseCountList(const std::string& text, const std::string& option, const std::string& what, long max) {
  std::vector<int> values;
  size_t start = 0;
  auto fail = [&] {
    throw std::invalid_argument(option + " must be a comma-separated list of distinct " + what + " from 1 to " +
                                std::to_string(max) + ", not '" + text + "'");
  };
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != 0 || v < 1 || v > max) fail();
    if (std::find(values.begin(), values.end(), int(v)) != values.end()) fail();
    values.push_back(int(v));
    start = comma + 1;
  }
  std::sort(values.begin(), values.end());
  return values;
}

}  // namespace

std::vector<int> ParseSppList(const std::string& text, const std::string& option) {
  return ParseCountList(text, option, "sample counts", 65536);
}

std::vector<int> ParseFrameList(const std::string& text, const std::string& option) {
  return ParseCountList(text, option, "frame counts", 4096);
}

Speedup EqualErrorSpeedup(std::vector<std::pair<double, double>> curve, double error, double time) {
  Speedup s;
  s.error = error, s.time = time;
  std::erase_if(curve, [](auto p) { return !(p.first > 0 && p.second > 0); });
  if (curve.size() < 2 || !(error > 0) || !(time > 0)) return s;
  // Monte Carlo's error falls with time: order by error, descending, and find the segment
  // that brackets 'error' (else the end segment nearest to it).
  std::sort(curve.begin(), curve.end(), [](auto a, auto b) { return a.second > b.second; });
  size_t k = 0;
  while (k + 2 < curve.size() && curve[k + 1].second > error) ++k;
  const auto [t0, e0] = curve[k];
  const auto [t1, e1] = curve[k + 1];
  s.extrapolated = error > curve.front().second || error < curve.back().second;
  if (e0 == e1) return s;
  const double a = (std::log(error) - std::log(e0)) / (std::log(e1) - std::log(e0));
  s.monteCarloTime = std::exp(std::log(t0) + a * (std::log(t1) - std::log(t0)));
  s.factor = s.monteCarloTime / time;
  s.valid = std::isfinite(s.factor) && s.factor > 0;
  return s;
}

float AutoExposure(const Image& reference, const std::vector<uint8_t>& emitter) {
  std::vector<float> lum;
  for (int y = 0; y < reference.Height(); ++y)
    for (int x = 0; x < reference.Width(); ++x)
      if (emitter.empty() || !emitter[size_t(y) * reference.Width() + x]) lum.push_back(Luminance(reference.Rgb(x, y)));
  if (lum.empty()) return 0;
  const size_t k = std::min(lum.size() - 1, size_t(0.99 * double(lum.size())));
  std::nth_element(lum.begin(), lum.begin() + k, lum.end());
  return lum[k] > 0 && std::isfinite(lum[k]) ? -std::log2(lum[k]) : 0.0f;
}

namespace {

// A lighting-pass configuration of the study.
struct StudyMethod {
  std::string key, label, color;  // color: of its line in the plots
  Method method;
  bool denoise;
};

const std::vector<StudyMethod>& LightingMethods() {
  static const std::vector<StudyMethod> methods = {
      {"ratio", "ratio", "#d62728", Method::Ratio, true},
      {"ratio-raw", "ratio --no-denoise", "#ff9896", Method::Ratio, false},
      {"stochastic", "stochastic", "#1f77b4", Method::Stochastic, false},
      {"stochastic-denoise", "stochastic --denoise", "#17becf", Method::Stochastic, true},
      {"average-visibility", "average-visibility", "#2ca02c", Method::AverageVisibility, false},
      {"hard-shadow", "hard-shadow", "#9467bd", Method::HardShadow, false},
  };
  return methods;
}

// The file stem of a run: METHOD_sppN, METHOD_sppN_framesK (ratio-frames), or METHOD.
std::string Name(const std::string& key, int spp, int frames) {
  std::string name = spp > 0 ? key + "_spp" + std::to_string(spp) : key;
  return key == "ratio-frames" ? name + "_frames" + std::to_string(frames) : name;
}

// A temporal method of the study: denoised ratio or stochastic at 'spp' shadow rays per light
// per pixel and frame, jittered, with a history of at most 'historyLimit' frames (0: all).
TemporalOptions TemporalMethod(Method method, int spp, uint64_t seed, int historyLimit) {
  TemporalOptions t;
  t.frame.method = method;
  t.frame.denoise = true;
  t.frame.lighting.spp = spp;
  t.frame.lighting.seed = seed;
  t.frame.lighting.progressBar = false;
  t.historyLimit = historyLimit;
  return t;
}

// The camera path of the temporal-stability figure (docs/study.md): a sideways dolly of
// the study's camera over StabilityFrames frames that moves a surface at the G-buffer's
// median depth by StabilityPixels pixels per frame; frames before StabilitySkip are
// left out (the histories filling), histories are at most StabilityHistory frames long.
constexpr int StabilityFrames = 24, StabilitySkip = 8, StabilityHistory = 16;
constexpr float StabilityPixels = 0.25f;

float MedianDepth(const GBuffer& g) {
  std::vector<float> depth;
  for (size_t i = 0; i < g.valid.size(); ++i)
    if (g.valid[i]) depth.push_back(g.depth[i]);
  if (depth.empty()) return 1;
  std::nth_element(depth.begin(), depth.begin() + depth.size() / 2, depth.end());
  return depth[depth.size() / 2];
}

// The checks of the options that need no scene, before anything is read or written; returns
// the output folder.
fs::path CheckStudyOptions(const StudyOptions& o) {
  if (o.spp.empty() || o.monteCarloSpp.empty()) throw std::invalid_argument("the --spp lists must not be empty");
  if (o.referenceSpp < 1) throw std::invalid_argument("--reference-spp must be at least 1");
  for (int k : o.frames)
    if (k < 1 || k > 4096) throw std::invalid_argument("--frames: every frame count must be from 1 to 4096");
  const fs::path out = o.output.empty() ? fs::path(fs::path(o.scene).stem().string() + "_study") : fs::path(o.output);
  if (fs::exists(out) && !fs::is_directory(out))
    throw InputError(out.string(), "exists and is not a folder (--output)");
  if (!out.parent_path().empty() && !fs::is_directory(out.parent_path()))
    throw InputError(out.string(), "the folder above the --output folder does not exist");
  if (!o.referenceFile.empty()) {
    if (LowercaseExtension(o.referenceFile) != ".exr")
      throw InputError(o.referenceFile, "--reference must be an OpenEXR (.exr) file of linear radiance");
    if (!fs::exists(o.referenceFile)) throw InputError(o.referenceFile, "the --reference file does not exist");
  }
  return out;
}

// The scene, checked for lights to study and for the --lights counts.
Scene LoadStudyScene(const StudyOptions& o) {
  Scene scene = LoadScene(o.scene);
  if (scene.lights.empty()) throw InputError(o.scene, "the scene has no area lights: there are no shadows to study");
  for (int k : o.lightCounts)
    if (k < 1 || size_t(k) > scene.lights.size())
      throw InputError(o.scene, "--lights: " + std::to_string(k) + " is not between 1 and the scene's " +
                                    std::to_string(scene.lights.size()) + " lights");
  return scene;
}

// The --camera, a bad index reported against the scene file.
Camera StudyCamera(const StudyOptions& o, const Scene& scene) {
  try {
    return SelectCamera(scene, o.camera);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.scene, std::string("--camera: ") + e.what());
  }
}

// The image size: --resolution, else the scene's, else 512 wide at the camera's aspect.
std::pair<int, int> StudyImageSize(const StudyOptions& o, const Scene& scene, const Camera& camera) {
  int width = 512, height = 512;
  if (o.resolution) std::tie(width, height) = *o.resolution;
  else if (scene.resolution) std::tie(width, height) = *scene.resolution;
  else height = std::max(1, int(std::lround(512 / camera.aspect.value_or(1.0f))));
  return {width, height};
}

// The --reference file, checked against the study's size; empty when the study renders one.
Image ReadGivenReference(const StudyOptions& o, int width, int height) {
  Image reference;
  if (o.referenceFile.empty()) return reference;
  reference = ReadExr(o.referenceFile);
  if (reference.Width() != width || reference.Height() != height)
    throw InputError(o.referenceFile, "the reference is " + std::to_string(reference.Width()) + "x" +
                                          std::to_string(reference.Height()) + " but the study renders " +
                                          std::to_string(width) + "x" + std::to_string(height) +
                                          " (set --resolution to the reference's size)");
  CheckComparable(reference, o.referenceFile, reference, o.referenceFile);
  return reference;
}

// Creates the folders; a report left from an earlier run goes first, so that a failure
// later never leaves a report that does not match its images.
void CreateOutputFolders(const fs::path& out) {
  fs::create_directories(out / "images");
  fs::create_directories(out / "errors");
  fs::create_directories(out / "crops");
  fs::remove(out / "report.html");
}

// The work for the progress bar, roughly: samples per pixel of every frame (a G-buffer
// method renders one untimed and three timed frames).
uint64_t StudyWork(const StudyOptions& o) {
  uint64_t work = o.referenceFile.empty() ? uint64_t(o.referenceSpp) : 0;
  for (int s : o.monteCarloSpp) work += uint64_t(s);
  for (int s : o.spp) work += 4 * uint64_t(s) * LightingMethods().size();
  for (int k : o.frames) work += 3 * uint64_t(k) * uint64_t(o.spp.front());
  work += uint64_t(10 * StabilityFrames) * uint64_t(o.spp.front());
  work += 1;  // analytic
  for (size_t k = 0; k < o.lightCounts.size(); ++k) {
    work += uint64_t(o.referenceSpp) + 4 * (1 + o.rayBudgets.size());
    for (int s : o.monteCarloSpp) work += uint64_t(s);
  }
  return work;
}

// What the stages of a study share: its options and output folder, the scene with its BVH
// and camera, the image size and the progress bar; the G-buffer (cast again before every
// timed frame) and the pass timings; the reference with the PNG exposure of every image; and
// the runs measured so far.
struct Study {
  Study(const StudyOptions& options, fs::path folder, const Scene& studyScene, const EmbreeScene& bvh,
        const Camera& view, int w, int h, ProgressBar& bar)
      : o(options), out(std::move(folder)), scene(studyScene), accel(bvh), camera(view), width(w), height(h),
        progress(bar) {}

  const StudyOptions& o;
  fs::path out;
  const Scene& scene;
  const EmbreeScene& accel;
  Camera camera;
  int width = 0, height = 0;
  ProgressBar& progress;
  RenderStats stats;
  GBuffer gbuffer;
  Image reference;
  std::string referenceDescription;
  PngOptions png;
  std::vector<StudyRun> runs;

  // The smallest sample count: that of the gallery, the accumulated ratio and the stability.
  int ShownSpp() const { return o.spp.front(); }

  // Measures one image against the reference and writes it, its EXR and its error map.
  void Record(const std::string& key, const std::string& label, int spp, double ms, const Image& image,
              int frames = 1) {
    StudyRun run;
    run.method = key, run.label = label, run.spp = spp, run.frames = frames, run.milliseconds = ms;
    const ComparisonReport c = CompareImages(image, reference, {}, {});
    run.rmse = c.errors.rmse.overall, run.relMse = c.errors.relMse.overall, run.mrae = c.errors.mrae.overall;
    run.ssim = c.ssim.overall, run.flipMean = c.flip.mean;
    const std::string name = Name(key, spp, frames);
    run.image = "images/" + name + ".png", run.exr = "images/" + name + ".exr",
    run.errorImage = "errors/" + name + ".png";
    WritePng((out / run.image).string(), image, png);
    WriteExr((out / run.exr).string(), {{"", &image}});
    WritePng((out / run.errorImage).string(), ComparisonErrorImage(c, {}));
    runs.push_back(run);
  }
};

// The reference, rendered unless given: box-filtered pixels (what the eye integrates over a
// pixel, and what a jittered, accumulated frame converges to), with a seed apart from Monte
// Carlo's; then the PNG exposure, and the reference's EXR and PNG.
void PrepareReference(Study& s) {
  const StudyOptions& o = s.o;
  if (o.referenceFile.empty()) {
    ReferenceOptions ref;
    ref.spp = o.referenceSpp;
    ref.seed = o.seed ^ 0x9e3779b97f4a7c15ull;
    ref.pixelCenter = false;
    ref.progressBar = false;
    int done = 0;
    s.reference =
        RenderReference(s.scene, s.accel, s.camera, s.width, s.height, ref, s.stats, [&](int samples, const Image&) {
          s.progress.Advance(uint64_t(samples - done));
          done = samples;
        });
    s.referenceDescription = "Monte Carlo (penumbra render --method reference), " + std::to_string(o.referenceSpp) +
                             " samples per pixel spread over the pixel (box-filtered)";
  } else {
    s.referenceDescription = "the file " + o.referenceFile;
  }
  if (o.exposure) {
    s.png.exposure = *o.exposure;
  } else {
    s.png.exposure = AutoExposure(s.reference, EmitterMask(s.gbuffer));
  }
  WriteExr((s.out / "reference.exr").string(), {{"", &s.reference}});
  WritePng((s.out / "reference.png").string(), s.reference, s.png);
}

// Analytic U, once (no samples), anti-aliased as `penumbra render --method analytic` is.
Image MeasureAnalytic(Study& s) {
  Image unshadowed;
  const double ms = MedianMs([&] {
    RenderGBuffer(s.scene, s.accel, s.camera, s.width, s.height, s.gbuffer, s.stats);
    unshadowed = RenderAnalytic(s.scene, s.gbuffer, s.stats);
    EdgeAntialiasOptions edges;
    edges.seed = s.o.seed;
    AntialiasEdges(s.scene, s.accel, s.gbuffer, nullptr, edges, unshadowed, s.stats);
  });
  s.Record("analytic", "analytic", 0, ms, unshadowed);
  s.progress.Advance(1);
  return unshadowed;
}

// Every lighting-pass method at every sample count, G-buffer pass included in the time.
void MeasureLightingMethods(Study& s) {
  for (const StudyMethod& m : LightingMethods()) {
    for (int spp : s.o.spp) {
      FrameOptions frame;
      frame.method = m.method;
      frame.denoise = m.denoise;
      frame.lighting.spp = spp;
      frame.lighting.seed = s.o.seed;
      frame.lighting.hardShadows = m.method == Method::HardShadow;
      // One untimed frame first, so that the timed ones are steady-state frames of a frame
      // loop (buffers allocated, caches warm), as `penumbra bench` measures them.
      FrameRenderer renderer(frame);
      renderer.Render(s.scene, s.accel, s.gbuffer, s.stats);
      const Image* image = nullptr;  // the renderer's, the same every frame
      const double ms = MedianMs([&] {
        RenderGBuffer(s.scene, s.accel, s.camera, s.width, s.height, s.gbuffer, s.stats);
        image = &renderer.Render(s.scene, s.accel, s.gbuffer, s.stats);
      });
      s.Record(m.key, m.label, spp, ms, *image);
      s.progress.Advance(4 * uint64_t(spp));
    }
  }
}

// Plain Monte Carlo, box-filtered like the reference: the curve the speed-up is measured on.
void MeasureMonteCarlo(Study& s) {
  for (int spp : s.o.monteCarloSpp) {
    ReferenceOptions ref;
    ref.spp = spp;
    ref.seed = s.o.seed;
    ref.pixelCenter = false;
    ref.progressBar = false;
    Image image;
    const double ms =
        MedianMs([&] { image = RenderReference(s.scene, s.accel, s.camera, s.width, s.height, ref, s.stats); });
    s.Record("monte-carlo", "plain Monte Carlo", spp, ms, image);
    s.progress.Advance(uint64_t(spp));
  }
}

// The temporally accumulated ratio (temporal_renderer.h) from the still camera: K jittered
// frames at the smallest sample count, timed by the sum of their passes.
void MeasureAccumulatedRatio(Study& s) {
  const int spp = s.ShownSpp();
  for (int k : s.o.frames) {
    const AccumulatedStill still = RenderAccumulatedStill(s.scene, s.accel, s.camera, s.width, s.height,
                                                          TemporalMethod(Method::Ratio, spp, s.o.seed, 0), k);
    s.Record("ratio-frames", "ratio --frames " + std::to_string(k), spp, still.milliseconds, still.image, k);
    s.progress.Advance(3 * uint64_t(k) * uint64_t(spp));
  }
}

// Temporal stability on the still camera and on a sideways dolly of 'dollyStep' per frame:
// the ratio with and without accumulation (a history of one frame: each frame its own
// single-frame ratio, with new samples, through the pixel centres, or jittered as `render
// --history-limit 1` does), stochastic + denoise with accumulation, and U.
std::vector<StudyStability> MeasureStability(Study& s, float dollyStep) {
  const int spp = s.ShownSpp();
  const uint64_t seed = s.o.seed;
  std::vector<StudyStability> stability;
  const std::vector<Camera> still = SidewaysDolly(s.camera, 0, StabilityFrames);
  const std::vector<Camera> dolly = SidewaysDolly(s.camera, dollyStep, StabilityFrames);
  TemporalOptions single = TemporalMethod(Method::Ratio, spp, seed, 1);
  single.jitter = false;
  const std::tuple<std::string, std::string, TemporalOptions> configurations[] = {
      {"ratio-accumulated", "ratio with accumulation", TemporalMethod(Method::Ratio, spp, seed, StabilityHistory)},
      {"ratio-single-frame", "ratio without accumulation (every frame its own)", single},
      {"ratio-single-frame-jittered", "ratio without accumulation but jittered (--history-limit 1)",
       TemporalMethod(Method::Ratio, spp, seed, 1)},
      {"stochastic-denoise-accumulated", "stochastic --denoise with accumulation",
       TemporalMethod(Method::Stochastic, spp, seed, StabilityHistory)},
  };
  for (const auto& [key, label, options] : configurations) {
    const TemporalStability a =
        MeasureTemporalStability(s.scene, s.accel, still, s.width, s.height, options, StabilitySkip);
    const TemporalStability b =
        MeasureTemporalStability(s.scene, s.accel, dolly, s.width, s.height, options, StabilitySkip);
    stability.push_back({key, label, a.meanStd, b.meanStd, a.meanLuminance});
    s.progress.Advance(2 * uint64_t(StabilityFrames) * uint64_t(spp));
  }
  const TemporalStability a = MeasureAnalyticStability(s.scene, s.accel, still, s.width, s.height, StabilitySkip);
  const TemporalStability b = MeasureAnalyticStability(s.scene, s.accel, dolly, s.width, s.height, StabilitySkip);
  stability.push_back({"analytic", "analytic U (noise-free: the motion alone)", a.meanStd, b.meanStd, a.meanLuminance});
  s.progress.Advance(2 * uint64_t(StabilityFrames) * uint64_t(spp));
  return stability;
}

// The "correct soft shadow" S/U of the ratio estimator at the smallest sample count, raw and
// denoised (an untimed extra render that keeps its AOVs).
void WriteShadowRatios(Study& s) {
  FrameOptions frame;
  frame.method = Method::Ratio;
  frame.lighting.spp = s.ShownSpp();
  frame.lighting.seed = s.o.seed;
  frame.aovs = true;
  FrameRenderer renderer(frame);
  RenderGBuffer(s.scene, s.accel, s.camera, s.width, s.height, s.gbuffer, s.stats);
  renderer.Render(s.scene, s.accel, s.gbuffer, s.stats);
  for (const auto& [name, image] : renderer.Aovs()) {
    if (name == "shadow_ratio_denoised") WritePng((s.out / "shadow_ratio_denoised.png").string(), image);
    if (name == "shadow_ratio") WritePng((s.out / "shadow_ratio_raw.png").string(), image);
  }
}

// The light-count sweep (light_sweep.h), with its own references; empty without --lights.
std::vector<LightSweepRun> MeasureLightSweep(Study& s) {
  if (s.o.lightCounts.empty()) return {};
  LightSweepOptions sweep;
  sweep.lightCounts = s.o.lightCounts;
  sweep.rayBudgets = s.o.rayBudgets;
  sweep.monteCarloSpp = s.o.monteCarloSpp;
  sweep.referenceSpp = s.o.referenceSpp;
  sweep.seed = s.o.seed;
  return RunLightSweep(s.scene, s.accel, s.camera, s.width, s.height, sweep,
                       [&](uint64_t done) { s.progress.Advance(done); });
}

// The run of 'method' at 'spp' (the first such); null if there is none.
const StudyRun* FindRun(const std::vector<StudyRun>& runs, const std::string& method, int spp) {
  for (const StudyRun& r : runs)
    if (r.method == method && r.spp == spp) return &r;
  return nullptr;
}

// The equal-error speed-ups over plain Monte Carlo, by relMSE and by FLIP: of the (denoised)
// ratio at its smallest sample count, and of the accumulated ratio at every K, each at its own
// error and summed time.
void ComputeSpeedups(const std::vector<StudyRun>& runs, const StudyRun& ratio, StudyReport& report) {
  std::vector<std::pair<double, double>> mcRelMse, mcFlip;
  for (const StudyRun& r : runs)
    if (r.method == "monte-carlo") {
      mcRelMse.push_back({r.milliseconds, r.relMse});
      mcFlip.push_back({r.milliseconds, r.flipMean});
    }
  report.speedup = EqualErrorSpeedup(mcRelMse, ratio.relMse, ratio.milliseconds);
  report.speedupFlip = EqualErrorSpeedup(mcFlip, ratio.flipMean, ratio.milliseconds);
  for (const StudyRun& r : runs)
    if (r.method == "ratio-frames")
      report.framesSpeedups.push_back({r.frames, EqualErrorSpeedup(mcRelMse, r.relMse, r.milliseconds),
                                       EqualErrorSpeedup(mcFlip, r.flipMean, r.milliseconds)});
}

// The gallery, each entry with the EXR its crops are cut from: the reference, analytic, each
// method at the smallest count, the accumulated ratio at the largest K, and Monte Carlo at
// the count whose time is nearest the ratio's (equal time).
std::vector<std::pair<GalleryEntry, std::string>> Gallery(const Study& s, const StudyRun& ratio) {
  const StudyRun* longest = nullptr;  // the accumulated ratio at the largest K
  for (const StudyRun& r : s.runs)
    if (r.method == "ratio-frames") longest = &r;
  const StudyRun* equalTime = nullptr;
  for (const StudyRun& r : s.runs)
    if (r.method == "monte-carlo" &&
        (!equalTime || std::abs(std::log(r.milliseconds / ratio.milliseconds)) <
                           std::abs(std::log(equalTime->milliseconds / ratio.milliseconds))))
      equalTime = &r;
  std::vector<std::pair<GalleryEntry, std::string>> gallery;
  gallery.push_back({{"reference", s.referenceDescription, "reference.png", "", {}}, "reference.exr"});
  for (const StudyRun& r : s.runs) {
    const bool show = r.method == "analytic" || &r == equalTime || &r == longest ||
                      (r.method != "monte-carlo" && r.method != "ratio-frames" && r.spp == s.ShownSpp());
    if (!show) continue;
    std::ostringstream caption;
    caption << std::fixed << std::setprecision(1) << r.milliseconds << " ms";
    if (r.spp > 0)
      caption << ", " << r.spp << (r.method == "monte-carlo" ? " spp" : " shadow rays per light per pixel");
    if (r.method == "ratio-frames") caption << " per frame, " << r.frames << " frames accumulated (time summed)";
    if (&r == equalTime) caption << " (about the ratio's time)";
    caption << std::setprecision(4) << "; relMSE " << r.relMse << ", FLIP " << r.flipMean;
    gallery.push_back({{r.label + (r.spp > 0 && r.method == "monte-carlo" ? " " + std::to_string(r.spp) + " spp" : ""),
                        caption.str(),
                        r.image,
                        r.errorImage,
                        {}},
                       r.exr});
  }
  return gallery;
}

// The zoomed crops of the regions of interest, every gallery image cut the same way; fills
// the report's regions and gallery.
void WriteCrops(const Study& s, const Image& unshadowed, std::vector<std::pair<GalleryEntry, std::string>> gallery,
                StudyReport& report) {
  report.regions = ChooseCropRegions(s.reference, unshadowed, s.gbuffer);
  const int scale = std::max(1, 128 / CropWindowSize(s.width, s.height));
  // Each region has its own exposure, the same for every method: AutoExposure of the
  // reference's crop (a highlight would be white at the whole image's).
  std::vector<PngOptions> cropPng;
  for (CropRegion& region : report.regions) {
    region.exposure = AutoExposure(CropAndEnlarge(s.reference, region, 1), {});
    cropPng.push_back({region.exposure});
  }
  for (auto& [entry, exr] : gallery) {
    const Image image = ReadExr((s.out / exr).string());
    const std::string stem = fs::path(exr).stem().string();
    for (size_t k = 0; k < report.regions.size(); ++k) {
      const CropRegion& region = report.regions[k];
      const std::string path = "crops/" + region.name + "_" + stem + ".png";
      WritePng((s.out / path).string(), CropAndEnlarge(image, region, scale), cropPng[k]);
      entry.crops.push_back(path);
    }
    report.gallery.push_back(entry);
  }
}

// The CSVs of the runs and of the stability figure.
void WriteCsvs(const Study& s, const std::vector<StudyStability>& stability) {
  std::ostringstream csv;
  csv << "method,label,spp,frames,time_ms,rmse,relmse,mrae,ssim,flip_mean,image,exr,error_image\n";
  csv << std::setprecision(8);
  for (const StudyRun& r : s.runs)
    csv << r.method << ',' << r.label << ',' << r.spp << ',' << r.frames << ',' << r.milliseconds << ',' << r.rmse
        << ',' << r.relMse << ',' << r.mrae << ',' << r.ssim << ',' << r.flipMean << ',' << r.image << ',' << r.exr
        << ',' << r.errorImage << '\n';
  WriteTextFileAtomically((s.out / "results.csv").string(), csv.str());
  std::ostringstream stabilityCsv;
  stabilityCsv << "configuration,label,still_std,dolly_std,mean_luminance\n" << std::setprecision(8);
  for (const StudyStability& t : stability)
    stabilityCsv << t.key << ',' << t.label << ',' << t.stillStd << ',' << t.dollyStd << ',' << t.meanLuminance << '\n';
  WriteTextFileAtomically((s.out / "stability.csv").string(), stabilityCsv.str());
}

// One convergence plot (error against time, log-log) of the error measure 'metric'.
void WriteConvergencePlot(const Study& s, int threads, const std::string& file, const std::string& yLabel,
                          double StudyRun::*metric) {
  LogLogPlot plot;
  plot.title = "Error against render time (log-log; lower left is better)";
  plot.xLabel =
      "time per image, ms (G-buffer included; --frames K: K frames summed; " + std::to_string(threads) + " threads)";
  plot.yLabel = yLabel;
  for (const StudyMethod& m : LightingMethods()) {
    PlotSeries series{m.label, m.color, {}, false};
    for (const StudyRun& r : s.runs)
      if (r.method == m.key) series.points.push_back({r.milliseconds, r.*metric});
    plot.series.push_back(series);
  }
  PlotSeries analytic{"analytic (no shadows)", "#7f7f7f", {}, false}, mc{"plain Monte Carlo", "#000000", {}, true};
  for (const StudyRun& r : s.runs) {
    if (r.method == "analytic") analytic.points.push_back({r.milliseconds, r.*metric});
    if (r.method == "monte-carlo") mc.points.push_back({r.milliseconds, r.*metric});
  }
  PlotSeries frames{"ratio --frames K (" + std::to_string(s.ShownSpp()) + " spp per frame)", "#7b0000", {}, false};
  for (const StudyRun& r : s.runs)
    if (r.method == "ratio-frames") frames.points.push_back({r.milliseconds, r.*metric});
  if (!frames.points.empty()) plot.series.push_back(frames);
  plot.series.push_back(analytic);
  plot.series.push_back(mc);
  WriteTextFileAtomically((s.out / file).string(), LogLogPlotSvg(plot));
}

// The light-count sweep's CSV, its plot (relMSE x time against the light count) and table.
void WriteLightSweep(const Study& s, const std::vector<LightSweepRun>& lightSweep, StudyReport& report) {
  report.lightSweep = lightSweep;
  report.lightSweepCsv = "lights.csv";
  report.lightSweepPlot = "lights.svg";
  report.lightSweepReferenceSpp = s.o.referenceSpp;
  WriteTextFileAtomically((s.out / "lights.csv").string(), LightSweepCsv(report.lightSweep));
  LogLogPlot plot;
  plot.title = "Efficiency against the light count (log-log; lower is better)";
  plot.xLabel = "lights (the scene's first k)";
  plot.yLabel = "relative MSE x time (ms)";
  const char* colors[] = {"#d62728", "#ff7f0e", "#8c564b", "#e377c2", "#bcbd22"};
  std::vector<std::string> labels;
  for (const LightSweepRun& r : report.lightSweep) {
    const std::string label = r.method == "monte-carlo" ? r.label + " " + std::to_string(r.rays) + " spp" : r.label;
    if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
  }
  for (size_t i = 0; i < labels.size(); ++i) {
    const bool mc = labels[i].rfind("plain Monte Carlo", 0) == 0;
    PlotSeries series{labels[i], mc ? "#000000" : colors[i % 5], {}, mc};
    for (const LightSweepRun& r : report.lightSweep) {
      const std::string label = r.method == "monte-carlo" ? r.label + " " + std::to_string(r.rays) + " spp" : r.label;
      if (label == labels[i] && r.relMse > 0) series.points.push_back({double(r.lights), r.relMse * r.milliseconds});
    }
    plot.series.push_back(series);
  }
  WriteTextFileAtomically((s.out / "lights.svg").string(), LogLogPlotSvg(plot));
}

// The stability figure's camera path and measurement, in words.
std::string StabilityDescription(int spp, float dollyStep) {
  std::ostringstream d;
  d << std::setprecision(3) << StabilityFrames << " frames of the still camera, and of a sideways dolly of it that "
    << "moves a surface at the median depth by " << StabilityPixels << " pixel per frame (" << dollyStep
    << " scene units per frame); histories of at most " << StabilityHistory << " frames, " << spp << " shadow ray"
    << (spp == 1 ? "" : "s") << " per light per pixel and frame; measured on frames " << StabilitySkip << " to "
    << StabilityFrames - 1;
  return d.str();
}

}  // namespace

int RunStudy(const StudyOptions& o) {
  SetQuiet(o.quiet);
  // Check every input before writing anything.
  const fs::path out = CheckStudyOptions(o);
  std::unique_ptr<tbb::global_control> threadLimit;
  if (o.threads > 0)
    threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, o.threads);
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  const Scene scene = LoadStudyScene(o);
  const Camera camera = StudyCamera(o, scene);
  const std::pair<int, int> size = StudyImageSize(o, scene, camera);
  Image reference = ReadGivenReference(o, size.first, size.second);
  Info("penumbra study: " + o.scene + ": " + std::to_string(scene.mesh.TriangleCount()) + " triangles, " +
       std::to_string(scene.lights.size()) + " lights, " + std::to_string(size.first) + "x" +
       std::to_string(size.second) + ", " + std::to_string(threads) + " threads -> " + out.string());

  CreateOutputFolders(out);
  ProgressBar progress("study", StudyWork(o), !o.quiet);
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  Study s(o, out, scene, accel, camera, size.first, size.second, progress);
  s.reference = std::move(reference);
  RenderGBuffer(scene, accel, camera, s.width, s.height, s.gbuffer, s.stats);  // untimed warm-up, and for the crops
  PrepareReference(s);

  // The measured runs, then the stability figure, the S/U images and the light-count sweep.
  const Image unshadowed = MeasureAnalytic(s);
  MeasureLightingMethods(s);
  MeasureMonteCarlo(s);
  MeasureAccumulatedRatio(s);
  const float dollyStep = DollyStep(camera, s.height, MedianDepth(s.gbuffer), StabilityPixels);
  const std::vector<StudyStability> stability = MeasureStability(s, dollyStep);
  WriteShadowRatios(s);
  const std::vector<LightSweepRun> lightSweep = MeasureLightSweep(s);
  progress.Done();

  // The write-up: speed-ups, gallery and crops, CSVs, plots and, last, the report.
  const int shownSpp = s.ShownSpp();
  const StudyRun& ratio = *FindRun(s.runs, "ratio", shownSpp);
  StudyReport report;
  ComputeSpeedups(s.runs, ratio, report);
  WriteCrops(s, unshadowed, Gallery(s, ratio), report);
  WriteCsvs(s, stability);
  WriteConvergencePlot(s, threads, "convergence.svg", "relative MSE against the reference", &StudyRun::relMse);
  WriteConvergencePlot(s, threads, "convergence_flip.svg", "mean FLIP against the reference", &StudyRun::flipMean);
  if (!o.lightCounts.empty()) WriteLightSweep(s, lightSweep, report);

  report.scene = o.scene;
  report.camera = camera.name;
  report.width = s.width, report.height = s.height;
  report.lights = int(scene.lights.size());
  report.triangles = scene.mesh.TriangleCount();
  report.threads = threads;
  report.referenceDescription = s.referenceDescription;
  report.exposure = s.png.exposure;
  report.autoExposure = !o.exposure;
  report.shownSpp = shownSpp;
  report.shadowRatio = "shadow_ratio_denoised.png";
  report.shadowRatioRaw = "shadow_ratio_raw.png";
  report.runs = s.runs;
  report.plot = "convergence.svg";
  report.plotFlip = "convergence_flip.svg";
  report.csv = "results.csv";
  report.stability = stability;
  report.stabilityCsv = "stability.csv";
  report.stabilityDescription = StabilityDescription(shownSpp, dollyStep);
  WriteTextFileAtomically((out / "report.html").string(), StudyReportHtml(report));
  Info("wrote " + (out / "report.html").string());
  if (report.speedup.valid) {
    std::ostringstream line;
    line << std::setprecision(3) << "equal-error speed-up of ratio (" << shownSpp
         << " spp) over plain Monte Carlo: " << report.speedup.factor << "x"
         << (report.speedup.extrapolated ? " (extrapolated)" : "");
    Info(line.str());
  }
  return 0;
}

}  // namespace penumbra
