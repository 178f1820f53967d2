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

#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/comparison.h"
#include "penumbra/image/image_io.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/methods.h"
#include "penumbra/render/reference.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/study/regions.h"
#include "penumbra/study/report_html.h"
#include "penumbra/study/svg_plot.h"
#include "penumbra/util/error.h"
#include "penumbra/util/log.h"
#include "penumbra/util/progress.h"
#include "penumbra/util/output_file.h"

namespace penumbra {

namespace fs = std::filesystem;

std::vector<int> ParseSppList(const std::string& text, const std::string& option) {
  std::vector<int> values;
  size_t start = 0;
  auto fail = [&] {
    throw std::invalid_argument(option + " must be a comma-separated list of distinct sample counts from 1 to 65536, not '" +
                                text + "'");
  };
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != 0 || v < 1 || v > 65536) fail();
    if (std::find(values.begin(), values.end(), int(v)) != values.end()) fail();
    values.push_back(int(v));
    start = comma + 1;
  }
  std::sort(values.begin(), values.end());
  return values;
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

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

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

// The median wall-clock milliseconds of 'frame': of three runs when the first takes under
// a second (short frames are noisy), else of that one. Every run renders the same image.
template <typename Frame>
double MedianMs(Frame&& frame) {
  std::vector<double> ms;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = Clock::now();
    frame();
    ms.push_back(MsSince(t0));
    if (ms[0] >= 1000) break;
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

std::string Name(const std::string& key, int spp) { return spp > 0 ? key + "_spp" + std::to_string(spp) : key; }

}  // namespace

int RunStudy(const StudyOptions& o) {
  SetQuiet(o.quiet);
  // Check every input before writing anything.
  if (o.spp.empty() || o.monteCarloSpp.empty()) throw std::invalid_argument("the --spp lists must not be empty");
  if (o.referenceSpp < 1) throw std::invalid_argument("--reference-spp must be at least 1");
  const fs::path out = o.output.empty() ? fs::path(fs::path(o.scene).stem().string() + "_study") : fs::path(o.output);
  if (fs::exists(out) && !fs::is_directory(out)) throw InputError(out.string(), "exists and is not a folder (--output)");
  if (!out.parent_path().empty() && !fs::is_directory(out.parent_path()))
    throw InputError(out.string(), "the folder above the --output folder does not exist");
  if (!o.referenceFile.empty()) {
    std::string ext = fs::path(o.referenceFile).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".exr") throw InputError(o.referenceFile, "--reference must be an OpenEXR (.exr) file of linear radiance");
    if (!fs::exists(o.referenceFile)) throw InputError(o.referenceFile, "the --reference file does not exist");
  }
  std::unique_ptr<tbb::global_control> threadLimit;
  if (o.threads > 0)
    threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, o.threads);
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();

  const Scene scene = LoadScene(o.scene);
  if (scene.lights.empty()) throw InputError(o.scene, "the scene has no area lights: there are no shadows to study");
  Camera camera;
  try {
    camera = SelectCamera(scene, o.camera);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.scene, std::string("--camera: ") + e.what());
  }
  int width = 512, height = 512;
  if (o.resolution) std::tie(width, height) = *o.resolution;
  else if (scene.resolution) std::tie(width, height) = *scene.resolution;
  else height = std::max(1, int(std::lround(512 / camera.aspect.value_or(1.0f))));

  Image reference;
  if (!o.referenceFile.empty()) {
    reference = ReadExr(o.referenceFile);
    if (reference.Width() != width || reference.Height() != height)
      throw InputError(o.referenceFile, "the reference is " + std::to_string(reference.Width()) + "x" +
                                            std::to_string(reference.Height()) + " but the study renders " +
                                            std::to_string(width) + "x" + std::to_string(height) +
                                            " (set --resolution to the reference's size)");
    CheckComparable(reference, o.referenceFile, reference, o.referenceFile);
  }
  Info("penumbra study: " + o.scene + ": " + std::to_string(scene.mesh.TriangleCount()) + " triangles, " +
       std::to_string(scene.lights.size()) + " lights, " + std::to_string(width) + "x" + std::to_string(height) + ", " +
       std::to_string(threads) + " threads -> " + out.string());

  // Create the folders; a report left from an earlier run goes first, so that a failure
  // below never leaves a report that does not match its images.
  fs::create_directories(out / "images");
  fs::create_directories(out / "errors");
  fs::create_directories(out / "crops");
  fs::remove(out / "report.html");

  // Count the work for the progress bar, roughly: samples per pixel of every frame (a
  // G-buffer method renders one untimed and three timed frames).
  uint64_t work = o.referenceFile.empty() ? uint64_t(o.referenceSpp) : 0;
  for (int s : o.monteCarloSpp) work += uint64_t(s);
  for (int s : o.spp) work += 4 * uint64_t(s) * LightingMethods().size();
  work += 1;  // analytic
  ProgressBar progress("study", work, !o.quiet);

  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  RenderStats stats;
  GBuffer gbuffer;
  RenderGBuffer(scene, accel, camera, width, height, gbuffer, stats);  // untimed warm-up, and for the crops

  // Render the reference, with the samples through the pixel centres (the G-buffer's points),
  // and a seed apart from the Monte Carlo curve's.
  std::string referenceDescription;
  if (o.referenceFile.empty()) {
    ReferenceOptions ref;
    ref.spp = o.referenceSpp;
    ref.seed = o.seed ^ 0x9e3779b97f4a7c15ull;
    ref.pixelCenter = true;
    ref.progressBar = false;
    int done = 0;
    reference = RenderReference(scene, accel, camera, width, height, ref, stats, [&](int samples, const Image&) {
      progress.Advance(uint64_t(samples - done));
      done = samples;
    });
    referenceDescription = "Monte Carlo (penumbra render --method reference --pixel-center), " +
                           std::to_string(o.referenceSpp) + " samples per pixel through the pixel centres";
  } else {
    referenceDescription = "the file " + o.referenceFile;
  }
  PngOptions png;
  if (o.exposure) {
    png.exposure = *o.exposure;
  } else {
    std::vector<uint8_t> emitter(gbuffer.valid.size(), 0);
    for (size_t i = 0; i < emitter.size(); ++i) emitter[i] = gbuffer.valid[i] && MaxComponent(gbuffer.emitted[i]) > 0;
    png.exposure = AutoExposure(reference, emitter);
  }
  WriteExr((out / "reference.exr").string(), {{"", &reference}});
  WritePng((out / "reference.png").string(), reference, png);

  // Measure one image against the reference and write it, its EXR and its error map.
  std::vector<StudyRun> runs;
  std::vector<Image> shown;  // the images of the gallery, for the crops
  auto record = [&](const std::string& key, const std::string& label, int spp, double ms, const Image& image) {
    StudyRun run;
    run.method = key, run.label = label, run.spp = spp, run.milliseconds = ms;
    const ComparisonReport c = CompareImages(image, reference, {}, {});
    run.rmse = c.errors.rmse.overall, run.relMse = c.errors.relMse.overall, run.mrae = c.errors.mrae.overall;
    run.ssim = c.ssim.overall, run.flipMean = c.flip.mean;
    const std::string name = Name(key, spp);
    run.image = "images/" + name + ".png", run.exr = "images/" + name + ".exr", run.errorImage = "errors/" + name + ".png";
    WritePng((out / run.image).string(), image, png);
    WriteExr((out / run.exr).string(), {{"", &image}});
    WritePng((out / run.errorImage).string(), ComparisonErrorImage(c, {}));
    runs.push_back(run);
    return run;
  };

  // Analytic U, once: no samples.
  Image unshadowed;
  {
    const double ms = MedianMs([&] {
      RenderGBuffer(scene, accel, camera, width, height, gbuffer, stats);
      unshadowed = RenderAnalytic(scene, gbuffer, stats);
    });
    record("analytic", "analytic", 0, ms, unshadowed);
    progress.Advance(1);
  }

  // Every lighting-pass method at every sample count, G-buffer pass included in the time.
  for (const StudyMethod& m : LightingMethods()) {
    for (int spp : o.spp) {
      FrameOptions frame;
      frame.method = m.method;
      frame.denoise = m.denoise;
      frame.lighting.spp = spp;
      frame.lighting.seed = o.seed;
      frame.lighting.hardShadows = m.method == Method::HardShadow;
      // One untimed frame first, so that the timed ones are steady-state frames of a frame
      // loop (buffers allocated, caches warm), as `penumbra bench` measures them.
      FrameRenderer renderer(frame);
      renderer.Render(scene, accel, gbuffer, stats);
      const Image* image = nullptr;  // the renderer's, the same every frame
      const double ms = MedianMs([&] {
        RenderGBuffer(scene, accel, camera, width, height, gbuffer, stats);
        image = &renderer.Render(scene, accel, gbuffer, stats);
      });
      record(m.key, m.label, spp, ms, *image);
      progress.Advance(4 * uint64_t(spp));
    }
  }

  // Plain Monte Carlo through the pixel centres: the curve the speed-up is measured on.
  for (int spp : o.monteCarloSpp) {
    ReferenceOptions ref;
    ref.spp = spp;
    ref.seed = o.seed;
    ref.pixelCenter = true;
    ref.progressBar = false;
    Image image;
    const double ms = MedianMs([&] { image = RenderReference(scene, accel, camera, width, height, ref, stats); });
    record("monte-carlo", "plain Monte Carlo", spp, ms, image);
    progress.Advance(uint64_t(spp));
  }

  // The "correct soft shadow" S/U of the ratio estimator at the smallest sample count
  // (an untimed extra render that keeps its AOVs).
  const int shownSpp = o.spp.front();
  {
    FrameOptions frame;
    frame.method = Method::Ratio;
    frame.lighting.spp = shownSpp;
    frame.lighting.seed = o.seed;
    frame.aovs = true;
    FrameRenderer renderer(frame);
    RenderGBuffer(scene, accel, camera, width, height, gbuffer, stats);
    renderer.Render(scene, accel, gbuffer, stats);
    for (const auto& [name, image] : renderer.Aovs()) {
      if (name == "shadow_ratio_denoised") WritePng((out / "shadow_ratio_denoised.png").string(), image);
      if (name == "shadow_ratio") WritePng((out / "shadow_ratio_raw.png").string(), image);
    }
  }
  progress.Done();

  // The equal-error speed-up of the (denoised) ratio at its smallest sample count.
  std::vector<std::pair<double, double>> mcRelMse, mcFlip;
  const StudyRun* ratio = nullptr;
  for (const StudyRun& r : runs) {
    if (r.method == "monte-carlo") mcRelMse.push_back({r.milliseconds, r.relMse}), mcFlip.push_back({r.milliseconds, r.flipMean});
    if (r.method == "ratio" && r.spp == shownSpp) ratio = &r;
  }

  StudyReport report;
  report.speedup = EqualErrorSpeedup(mcRelMse, ratio->relMse, ratio->milliseconds);
  report.speedupFlip = EqualErrorSpeedup(mcFlip, ratio->flipMean, ratio->milliseconds);

  // The gallery: the reference, analytic, each method at the smallest count, and Monte
  // Carlo at the count whose time is nearest the ratio's (equal time).
  const StudyRun* equalTime = nullptr;
  for (const StudyRun& r : runs)
    if (r.method == "monte-carlo" &&
        (!equalTime || std::abs(std::log(r.milliseconds / ratio->milliseconds)) <
                           std::abs(std::log(equalTime->milliseconds / ratio->milliseconds))))
      equalTime = &r;
  std::vector<std::pair<GalleryEntry, std::string>> gallery;  // entry, EXR to crop
  gallery.push_back({{"reference", referenceDescription, "reference.png", "", {}}, "reference.exr"});
  for (const StudyRun& r : runs) {
    const bool show = r.method == "analytic" || (r.method != "monte-carlo" && r.spp == shownSpp) || &r == equalTime;
    if (!show) continue;
    std::ostringstream caption;
    caption << std::fixed << std::setprecision(1) << r.milliseconds << " ms";
    if (r.spp > 0) caption << ", " << r.spp << (r.method == "monte-carlo" ? " spp" : " shadow rays per light per pixel");
    if (&r == equalTime) caption << " (about the ratio's time)";
    caption << std::setprecision(4) << "; relMSE " << r.relMse << ", FLIP " << r.flipMean;
    gallery.push_back({{r.label + (r.spp > 0 && r.method == "monte-carlo" ? " " + std::to_string(r.spp) + " spp" : ""),
                        caption.str(), r.image, r.errorImage, {}},
                       r.exr});
  }

  // The zoomed crops of the regions of interest, every gallery image cut the same way.
  report.regions = ChooseCropRegions(reference, unshadowed, gbuffer);
  const int scale = std::max(1, 128 / CropWindowSize(width, height));
  // Each region has its own exposure, the same for every method: AutoExposure of the
  // reference's crop (a highlight would be white at the whole image's).
  std::vector<PngOptions> cropPng;
  for (CropRegion& region : report.regions) {
    region.exposure = AutoExposure(CropAndEnlarge(reference, region, 1), {});
    cropPng.push_back({region.exposure});
  }
  for (auto& [entry, exr] : gallery) {
    const Image image = ReadExr((out / exr).string());
    const std::string stem = fs::path(exr).stem().string();
    for (size_t k = 0; k < report.regions.size(); ++k) {
      const CropRegion& region = report.regions[k];
      const std::string path = "crops/" + region.name + "_" + stem + ".png";
      WritePng((out / path).string(), CropAndEnlarge(image, region, scale), cropPng[k]);
      entry.crops.push_back(path);
    }
    report.gallery.push_back(entry);
  }

  // The CSV, the plot and, last, the report.
  std::ostringstream csv;
  csv << "method,label,spp,time_ms,rmse,relmse,mrae,ssim,flip_mean,image,exr,error_image\n";
  csv << std::setprecision(8);
  for (const StudyRun& r : runs)
    csv << r.method << ',' << r.label << ',' << r.spp << ',' << r.milliseconds << ',' << r.rmse << ',' << r.relMse << ','
        << r.mrae << ',' << r.ssim << ',' << r.flipMean << ',' << r.image << ',' << r.exr << ',' << r.errorImage << '\n';
  WriteTextFileAtomically((out / "results.csv").string(), csv.str());

  // One plot per error measure: relative MSE and mean FLIP.
  auto writePlot = [&](const std::string& file, const std::string& yLabel, double StudyRun::*metric) {
    LogLogPlot plot;
    plot.title = "Error against render time (log-log; lower left is better)";
    plot.xLabel = "time per frame, ms (G-buffer included, " + std::to_string(threads) + " threads)";
    plot.yLabel = yLabel;
    for (const StudyMethod& m : LightingMethods()) {
      PlotSeries s{m.label, m.color, {}, false};
      for (const StudyRun& r : runs)
        if (r.method == m.key) s.points.push_back({r.milliseconds, r.*metric});
      plot.series.push_back(s);
    }
    PlotSeries analytic{"analytic (no shadows)", "#7f7f7f", {}, false}, mc{"plain Monte Carlo", "#000000", {}, true};
    for (const StudyRun& r : runs) {
      if (r.method == "analytic") analytic.points.push_back({r.milliseconds, r.*metric});
      if (r.method == "monte-carlo") mc.points.push_back({r.milliseconds, r.*metric});
    }
    plot.series.push_back(analytic);
    plot.series.push_back(mc);
    WriteTextFileAtomically((out / file).string(), LogLogPlotSvg(plot));
  };
  writePlot("convergence.svg", "relative MSE against the reference", &StudyRun::relMse);
  writePlot("convergence_flip.svg", "mean FLIP against the reference", &StudyRun::flipMean);

  report.scene = o.scene;
  report.camera = camera.name;
  report.width = width, report.height = height;
  report.lights = int(scene.lights.size());
  report.triangles = scene.mesh.TriangleCount();
  report.threads = threads;
  report.referenceDescription = referenceDescription;
  report.exposure = png.exposure;
  report.autoExposure = !o.exposure;
  report.shownSpp = shownSpp;
  report.shadowRatio = "shadow_ratio_denoised.png";
  report.shadowRatioRaw = "shadow_ratio_raw.png";
  report.runs = runs;
  report.plot = "convergence.svg";
  report.plotFlip = "convergence_flip.svg";
  report.csv = "results.csv";
  WriteTextFileAtomically((out / "report.html").string(), StudyReportHtml(report));
  Info("wrote " + (out / "report.html").string());
  if (report.speedup.valid) {
    std::ostringstream line;
    line << std::setprecision(3) << "equal-error speed-up of ratio (" << shownSpp << " spp) over plain Monte Carlo: "
         << report.speedup.factor << "x" << (report.speedup.extrapolated ? " (extrapolated)" : "");
    Info(line.str());
  }
  return 0;
}

}  // namespace penumbra
