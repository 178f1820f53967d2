// penumbra: the command-line renderer. `penumbra render SCENE [options]`; see --help.

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/comparison.h"
#include "penumbra/image/image_io.h"
#include "penumbra/image/metrics.h"
#include "penumbra/profile/frame_bench.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/cost_estimate.h"
#include "penumbra/render/edge_antialias.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/lighting.h"
#include "penumbra/render/methods.h"
#include "penumbra/render/reference.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/study/study.h"
#include "penumbra/temporal/camera_path.h"
#include "penumbra/temporal/frame_pattern.h"
#include "penumbra/temporal/temporal_renderer.h"
#include "penumbra/util/error.h"
#include "penumbra/util/input_file.h"
#include "penumbra/util/log.h"
#include "penumbra/util/output_file.h"
#include "penumbra/util/parse_number.h"
#include "penumbra/util/path.h"
#include "penumbra/util/progress.h"
#include "penumbra/util/simd_isa.h"
#include "penumbra/util/timer.h"
#include "view/view_command.h"

using namespace penumbra;

namespace {

// Runs 'check' on what the user typed: a std::invalid_argument it throws (the library's
// parsers and validators) is a usage error.
template <typename Check>
auto UsageCheck(Check check) {
  try {
    return check();
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

// CLI11 validators for strict numbers (util/parse_number.h): CLI11 itself wraps
// 4294967312 to 16 in an int, reads -1 as 2^64-1 and accepts "nan".
template <typename T>
CLI::Validator Integer(T min, T max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        const std::optional<T> v = ParseInteger<T>(text);
        if (v && *v >= min && *v <= max) return "";
        return "must be an integer from " + std::to_string(min) + " to " + std::to_string(max) + ", not '" + text + "'";
      },
      "INT in [" + std::to_string(min) + " - " + std::to_string(max) + "]");
}

const CLI::Validator Finite(
    [](std::string& text) -> std::string {
      // Every such option is a float: 1e39 would become infinity.
      const std::optional<double> v = ParseFiniteNumber(text);
      return v && std::abs(*v) <= FLT_MAX ? "" : "must be a finite number, not '" + text + "'";
    },
    "NUMBER");

struct RenderArgs {
  std::string scene;
  std::string method = "reference";
  int spp = 0;        // 0: the method's default (64 for reference, 1 per light otherwise)
  int rayBudget = 0;  // 0: off (LightingOptions::rayBudget)
  std::string resolution;
  std::string output;
  uint64_t seed = 0;
  int threads = 0;
  int camera = -1;
  bool quiet = false;
  std::string statsFile;
  bool pixelCenter = false;
  bool noShadows = false;
  std::string mis = "power";
  std::string lightSelection;  // empty: the reference's default (analytic)
  std::optional<float> lightFloor;
  std::optional<int> exactLights;
  std::string lobeSelection;  // empty: the reference's default (analytic)
  float exposure = 0;
  bool aovs = false;
  std::string sampler = "blue-noise";
  std::string lightRatio = "summed";
  std::string shadowSampling = "paper";
  bool noTileCulling = false;
  bool denoise = false, noDenoise = false;
  std::string denoiseOptionsFile;
  std::optional<int> denoiseRadius, denoiseNoiseRadius, denoiseLines;
  std::optional<float> denoiseDepthWeight, denoiseNormalWeight, denoisePlaneWeight, denoiseAnalyticWeight;
  int frames = 0;  // 0: one frame, without the temporal path
  std::string cameraPath;
  std::optional<int> historyLimit;
  bool noJitter = false;
  std::optional<int> edgeSamples;  // default: FrameOptions' (8) for single frames
};

// Denoiser parameters: the defaults, then --denoise-options FILE.json, then the flags.
DenoiseOptions ResolveDenoiseOptions(const RenderArgs& args) {
  DenoiseOptions o;
  if (!args.denoiseOptionsFile.empty()) {
    const std::string text = ReadInputText(args.denoiseOptionsFile);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(args.denoiseOptionsFile, std::string("not valid JSON: ") + e.what());
    }
    o = DenoiseOptionsFromJson(j, args.denoiseOptionsFile);
  }
  if (args.denoiseRadius) o.radius = *args.denoiseRadius;
  if (args.denoiseNoiseRadius) o.noiseRadius = *args.denoiseNoiseRadius;
  if (args.denoiseLines) o.lineCount = *args.denoiseLines;
  if (args.denoiseDepthWeight) o.depthWeight = *args.denoiseDepthWeight;
  if (args.denoiseNormalWeight) o.normalWeight = *args.denoiseNormalWeight;
  if (args.denoisePlaneWeight) o.planeWeight = *args.denoisePlaneWeight;
  if (args.denoiseAnalyticWeight) o.analyticWeight = *args.denoiseAnalyticWeight;
  UsageCheck([&] { o.Validate(); });
  return o;
}

std::pair<int, int> ParseResolution(const std::string& text) {
  const size_t x = text.find_first_of("xX");
  const std::string_view all(text);
  const std::optional<long long> w = x == std::string::npos ? std::nullopt : ParseInteger<long long>(all.substr(0, x));
  const std::optional<long long> h = x == std::string::npos ? std::nullopt : ParseInteger<long long>(all.substr(x + 1));
  if (!w || !h) throw UsageError("--resolution must look like 1920x1080, not '" + text + "'");
  if (*w < 1 || *h < 1 || *w > 16384 || *h > 16384)
    throw UsageError("--resolution must be between 1x1 and 16384x16384, not '" + text + "'");
  return {int(*w), int(*h)};
}

// The inputs named on the command line, remembered before any output is checked
// (input_file.h); the files they name are added as they are read.
void TrackCommandLineInputs(const std::vector<std::string>& paths) {
  for (const std::string& path : paths)
    if (!path.empty()) AddTrackedInput(path);
}

// The image size: --resolution, else the scene file's, else 512 wide at the camera's aspect.
std::pair<int, int> ImageSize(const RenderArgs& args, const Scene& scene, const Camera& camera) {
  if (!args.resolution.empty()) return ParseResolution(args.resolution);
  if (scene.resolution) return *scene.resolution;
  const float aspect = camera.aspect.value_or(1.0f);
  return {512, std::max(1, int(std::lround(512 / aspect)))};
}

// The lighting-pass options of a render from the command line.
FrameOptions MakeFrameOptions(const RenderArgs& args, Method method, LightRatio lightRatio, int spp,
                              const DenoiseOptions& denoiseOptions) {
  FrameOptions frame;
  frame.method = method;
  frame.lightRatio = lightRatio;
  frame.denoise = method == Method::Ratio ? !args.noDenoise : args.denoise;
  frame.denoiser = denoiseOptions;
  frame.aovs = args.aovs;
  frame.edgeSamples = args.edgeSamples.value_or(frame.edgeSamples);
  LightingOptions& options = frame.lighting;
  options.spp = spp;
  options.seed = args.seed;
  options.sampler = ParseSamplerKind(args.sampler);
  options.shadowSampling = ParseShadowSampling(args.shadowSampling);
  options.hardShadows = method == Method::HardShadow;
  options.tileCulling = !args.noTileCulling;
  options.rayBudget = args.rayBudget;
  options.progressBar = !args.quiet;
  return frame;
}

// The G-buffer's AOVs (albedo, normal, depth) followed by a renderer's.
std::vector<std::pair<std::string, Image>> GBufferAovs(const GBuffer& g,
                                                       std::vector<std::pair<std::string, Image>> rendererAovs) {
  std::vector<std::pair<std::string, Image>> aovs;
  aovs.emplace_back("albedo", AlbedoImage(g));
  aovs.emplace_back("normal", NormalImage(g));
  aovs.emplace_back("depth", DepthImage(g));
  for (auto& aov : rendererAovs) aovs.push_back(std::move(aov));
  return aovs;
}

// The image and its AOVs: EXR layers, or NAME.<aov>.exr files beside a PNG, written all
// or none (WriteImages): a side file that cannot be written leaves no file of the set.
void WriteRenderOutput(const std::string& output, const Image& color,
                       const std::vector<std::pair<std::string, Image>>& aovs, float exposure) {
  std::vector<ImageOutput> files = {{output, {{"", &color}}, {}}};
  files[0].png.exposure = exposure;
  const std::string extension = LowercaseExtension(output);
  const std::string stem =
      (std::filesystem::path(output).parent_path() / std::filesystem::path(output).stem()).string();
  for (const auto& [name, image] : aovs) {
    if (extension == ".exr") files[0].layers.push_back({name, &image, name == "normal"});
    else files.push_back({stem + "." + name + ".exr", {{"", &image}}, {}});
  }
  WriteImages(files);
}

// A render command once checked: what its arguments parse to.
struct RenderJob {
  Method method;
  LightRatio lightRatio;
  int spp;  // the method's default where --spp is not given
  DenoiseOptions denoiseOptions;
  bool temporal;                                  // --frames K
  std::optional<std::pair<int, int>> forcedSize;  // --resolution
  std::string output;                             // --output, or SCENE-stem_METHOD.png
};

// Checks everything the user typed before the (possibly long) render; throws UsageError
// (InputError for a bad --denoise-options file).
RenderJob CheckRenderArgs(const RenderArgs& args) {
  const Method method = ParseMethod(args.method);
  const LightRatio lightRatio = ParseLightRatio(args.lightRatio);
  const int spp = args.spp > 0 ? args.spp : (method == Method::Reference ? 64 : 1);
  if (method != Method::Reference && (args.noShadows || args.pixelCenter))
    throw UsageError(
        "--no-shadows and --pixel-center are options of --method reference (the G-buffer "
        "methods shade pixel centres and sub-sample edges, --edge-samples; --method "
        "analytic is the unshadowed one)");
  if (method != Method::Reference &&
      (!args.lightSelection.empty() || args.lightFloor || args.exactLights || !args.lobeSelection.empty()))
    throw UsageError(
        "--light-selection, --light-floor, --exact-lights and --lobe-selection are options of --method "
        "reference (the lighting-pass methods shade every light)");
  if ((args.lightFloor || args.exactLights || args.lobeSelection == "analytic") && args.lightSelection == "power")
    throw UsageError(
        "--light-floor, --exact-lights and --lobe-selection analytic need --light-selection analytic (its "
        "terms)");
  if (args.edgeSamples && method == Method::Reference)
    throw UsageError("--edge-samples is an option of the G-buffer methods (the reference box-filters every pixel)");
  if (args.edgeSamples && args.frames > 0)
    throw UsageError("--edge-samples is an option of single frames (--frames anti-aliases by its jitter)");
  if (method == Method::Analytic && args.spp > 0)
    throw UsageError("--method analytic takes no samples: leave out --spp");
  if (args.rayBudget > 0) {
    if (args.spp > 0) throw UsageError("--ray-budget K replaces --spp: K shadow rays per pixel over all lights");
    if (!UsesLightingPass(method)) throw UsageError("--ray-budget is an option of --method ratio and stochastic");
    UsageCheck([&] { CheckRayBudget(method, lightRatio, args.rayBudget); });
  }
  if (args.noDenoise && method != Method::Ratio)
    throw UsageError("--no-denoise is an option of --method ratio (denoised by default)");
  if (args.denoise && method != Method::Stochastic)
    throw UsageError("--denoise is an option of --method stochastic (ratio is denoised by default)");
  const DenoiseOptions denoiseOptions = ResolveDenoiseOptions(args);
  const bool temporal = args.frames > 0;
  if (temporal && method != Method::Ratio && method != Method::Stochastic && method != Method::AverageVisibility &&
      method != Method::HardShadow)
    throw UsageError("--frames is an option of --method ratio, stochastic, average-visibility and hard-shadow");
  if (temporal && method == Method::Ratio && lightRatio == LightRatio::PerLight)
    throw UsageError("--frames accumulates the summed ratio: leave out --light-ratio per-light");
  if (!temporal && (!args.cameraPath.empty() || args.historyLimit || args.noJitter))
    throw UsageError("--camera-path, --history-limit and --no-jitter are options of --frames K");
  if (IsFramePattern(args.output) && !temporal)
    throw UsageError("--output '" + args.output + "' names one file per frame: it needs --frames K");
  if (IsFramePattern(args.output)) UsageCheck([&] { CheckFramePattern(args.output); });
  if (!args.cameraPath.empty() && !IsFramePattern(args.output))
    throw UsageError("--camera-path renders a sequence: give --output a frame number, e.g. frame_%04d.exr");
  std::optional<std::pair<int, int>> forcedSize;
  if (!args.resolution.empty()) forcedSize = ParseResolution(args.resolution);
  const std::string output = args.output.empty()
                                 ? std::filesystem::path(args.scene).stem().string() + "_" + args.method + ".png"
                                 : args.output;
  if (!IsSupportedImageExtension(output)) throw UsageError("--output must end in .exr or .png: '" + output + "'");
  return {method, lightRatio, spp, denoiseOptions, temporal, forcedSize, output};
}

// Every file the render writes: --stats, the image (one per frame for a frame pattern) and,
// beside a PNG, its AOV files.
std::vector<std::string> RenderOutputs(const RenderArgs& args, const std::string& output) {
  const std::string extension = LowercaseExtension(output);
  std::vector<std::string> outputs = {args.statsFile};
  for (int f = 0; f < (IsFramePattern(output) ? args.frames : 1); ++f) {
    const std::string file = IsFramePattern(output) ? FramePath(output, f) : output;
    const std::filesystem::path p(file);
    outputs.push_back(file);
    if (args.aovs && extension != ".exr")
      for (const char* name : {"albedo", "normal", "depth"})
        outputs.push_back((p.parent_path() / p.stem()).string() + "." + name + ".exr");
  }
  return outputs;
}

// A scene whose light count makes the render explode: says so before the wait.
void WarnOfLongRender(const RenderArgs& args, const RenderJob& job, const Scene& scene, int width, int height,
                      int threads) {
  const double forecast =
      EstimatedRenderSeconds(job.method, width, height, job.spp, scene.lights.size(), std::max(args.frames, 1), threads,
                             args.rayBudget, args.exactLights.value_or(DefaultExactLights));
  if (scene.lights.size() > 64 && forecast > 60) {
    char text[160];
    std::snprintf(text, sizeof text, ": %zu lights at %dx%d: this render will take about %.0f s on %d threads",
                  scene.lights.size(), width, height, forecast, threads);
    Warn(args.scene + text + " (its cost grows with pixels x lights; docs/methods.md, \"Cost\")");
  }
}

// --camera-path, with every frame's camera checked before the render; none without it.
std::optional<CameraPath> LoadCameraPath(const RenderArgs& args, const Camera& camera) {
  std::optional<CameraPath> path;
  if (args.cameraPath.empty()) return path;
  path = CameraPath::Load(args.cameraPath, camera.yfov);
  for (int f = 0; f < args.frames; ++f) try {
      path->At(f, args.frames);
    } catch (const std::invalid_argument& e) {
      throw InputError(args.cameraPath, "frame " + std::to_string(f) + ": " + e.what());
    }
  return path;
}

// --stats FILE and the summary line.
void ReportStats(const RenderArgs& args, const RenderStats& stats) {
  if (!args.statsFile.empty()) WriteTextFileAtomically(args.statsFile, stats.ToJson());
  Info(stats.Summary());
}

// --frames: the temporal path (docs/temporal.md), one camera per frame; writes the last frame,
// or every frame of a frame pattern.
void RenderFrames(const RenderArgs& args, const RenderJob& job, const Scene& scene, const EmbreeScene& accel,
                  const Camera& camera, int width, int height, const std::optional<CameraPath>& path,
                  RenderStats& stats) {
  TemporalOptions options;
  options.frame = MakeFrameOptions(args, job.method, job.lightRatio, job.spp, job.denoiseOptions);
  options.frame.lighting.progressBar = false;
  options.jitter = !args.noJitter;
  // A still converges (no limit); a moving camera keeps 16 frames, bounding the lag of
  // view-dependent shading (docs/temporal.md).
  options.historyLimit = args.historyLimit.value_or(path ? 16 : 0);
  TemporalRenderer renderer(options);
  stats.frames = args.frames;
  const bool sequence = IsFramePattern(job.output);
  ProgressBar progress("frames", uint64_t(args.frames), !args.quiet);
  for (int f = 0; f < args.frames; ++f) {
    const Image& color = renderer.Render(scene, accel, path ? path->At(f, args.frames) : camera, width, height, stats);
    progress.Advance(1);
    if (!sequence && f + 1 < args.frames) continue;
    const auto writeStart = Clock::now();
    std::vector<std::pair<std::string, Image>> aovs;
    if (args.aovs) aovs = GBufferAovs(renderer.CurrentGBuffer(), renderer.Aovs());
    const std::string file = sequence ? FramePath(job.output, f) : job.output;
    WriteRenderOutput(file, color, aovs, args.exposure);
    stats.AddPass("write", MillisecondsSince(writeStart));
  }
  progress.Done();
  ReportStats(args, stats);
  Info("wrote " + (sequence ? std::to_string(args.frames) + " frames " + job.output : job.output));
}

// One frame of the method: analytic U (edges anti-aliased), a lighting-pass method through
// 'frameRenderer' (kept for its AOVs), or the Monte Carlo reference.
Image RenderSingleFrame(const RenderArgs& args, const RenderJob& job, const Scene& scene, const EmbreeScene& accel,
                        const Camera& camera, int width, int height, const std::optional<GBuffer>& gbuffer,
                        std::optional<FrameRenderer>& frameRenderer, RenderStats& stats) {
  Image color;
  if (job.method == Method::Analytic) {
    color = RenderAnalytic(scene, *gbuffer, stats);
    EdgeAntialiasOptions edges;
    edges.samples = args.edgeSamples.value_or(edges.samples);
    edges.seed = args.seed;
    AntialiasEdges(scene, accel, *gbuffer, nullptr, edges, color, stats);
  } else if (UsesLightingPass(job.method)) {
    frameRenderer.emplace(MakeFrameOptions(args, job.method, job.lightRatio, job.spp, job.denoiseOptions));
    color = frameRenderer->Render(scene, accel, *gbuffer, stats);
  } else {
    ReferenceOptions ref;
    ref.spp = job.spp;
    ref.seed = args.seed;
    ref.pixelCenter = args.pixelCenter;
    ref.shadows = !args.noShadows;
    ref.heuristic = args.mis == "balance" ? MisHeuristic::Balance : MisHeuristic::Power;
    if (!args.lightSelection.empty()) ref.lightSelection = ParseLightSelection(args.lightSelection);
    if (args.lightFloor) ref.analyticFloor = *args.lightFloor;
    if (args.exactLights) ref.exactLights = *args.exactLights;
    if (!args.lobeSelection.empty()) ref.analyticLobes = args.lobeSelection == "analytic";
    ref.progressBar = !args.quiet;
    color = RenderReference(scene, accel, camera, width, height, ref, stats);
  }
  return color;
}

int RunRender(const RenderArgs& args) {
  SetQuiet(args.quiet);
  const RenderJob job = CheckRenderArgs(args);
  // Every output is checked before the (possibly long) render, and again once the scene's
  // files are known: none may replace an input or a special file.
  const std::vector<std::string> outputs = RenderOutputs(args, job.output);
  TrackCommandLineInputs({args.cameraPath});
  TrackCommandLineInputs({args.scene, args.denoiseOptionsFile});
  CheckOutputPaths(outputs);

  std::unique_ptr<tbb::global_control> threadLimit;
  if (args.threads > 0)
    threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);

  RenderStats stats;
  stats.method = MethodName(job.method);
  stats.threads = args.threads > 0 ? args.threads : tbb::info::default_concurrency();
  const auto loadStart = Clock::now();
  const Scene scene = LoadScene(args.scene);
  CheckOutputPaths(outputs);
  stats.passes.push_back({"load", MillisecondsSince(loadStart)});
  if (scene.lights.empty())
    Warn(args.scene + ": the scene has no area lights; the image will be black but for emitters");
  const Camera camera = SelectSceneCamera(scene, args.camera, args.scene);
  const auto [width, height] = job.forcedSize ? *job.forcedSize : ImageSize(args, scene, camera);
  stats.width = width;
  stats.height = height;
  WarnOfLongRender(args, job, scene, width, height, stats.threads);
  Info("penumbra: " + args.scene + ": " + std::to_string(scene.mesh.TriangleCount()) + " triangles, " +
       std::to_string(scene.lights.size()) + " lights, camera '" + camera.name + "', " + std::to_string(width) + "x" +
       std::to_string(height));
  const std::optional<CameraPath> path = LoadCameraPath(args, camera);

  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  stats.bvhBuildMs = accel.BuildMilliseconds();
  if (job.temporal) {
    RenderFrames(args, job, scene, accel, camera, width, height, path, stats);
    return 0;
  }

  // The G-buffer pass, for the methods that shade it and for the AOVs.
  std::optional<GBuffer> gbuffer;
  if (job.method != Method::Reference || args.aovs) gbuffer = RenderGBuffer(scene, accel, camera, width, height, stats);
  std::optional<FrameRenderer> frameRenderer;
  const Image color = RenderSingleFrame(args, job, scene, accel, camera, width, height, gbuffer, frameRenderer, stats);

  // AOVs: the G-buffer's, and the lighting pass's buffers (EXR layers, or files beside a PNG).
  std::vector<std::pair<std::string, Image>> aovs;
  if (args.aovs) aovs = GBufferAovs(*gbuffer, frameRenderer ? frameRenderer->Aovs() : decltype(aovs){});
  const auto writeStart = Clock::now();
  WriteRenderOutput(job.output, color, aovs, args.exposure);
  stats.passes.push_back({"write", MillisecondsSince(writeStart)});
  ReportStats(args, stats);
  Info("wrote " + job.output);
  return 0;
}

struct BenchArgs {
  std::string scene;
  std::string resolutions = "1920x1080";
  std::string lights = "1,2,4,8,16";
  int spp = 1;
  int repeats = 5;
  int warmup = 1;
  uint64_t seed = 0;
  std::string sampler = "blue-noise";
  std::string shadowSampling = "paper";
  bool noDenoise = false;
  int edgeSamples = FrameOptions{}.edgeSamples;
  std::string rayBudgets = "0";
  int camera = -1;
  int threads = 0;
  std::string json;
  bool quiet = false;
};

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    items.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return items;
}

// A comma-separated list of integers from lo to hi ('what' names them in the error).
std::vector<int> ParseIntegerList(const std::string& text, const std::string& option, const std::string& what, long lo,
                                  long hi) {
  std::vector<int> values;
  for (const std::string& k : SplitList(text)) {
    char* end = nullptr;
    const long value = std::strtol(k.c_str(), &end, 10);
    if (k.empty() || *end != 0 || value < lo || value > hi)
      throw UsageError(option + " must be a comma-separated list of " + what + " from " + std::to_string(lo) + " to " +
                       std::to_string(hi) + ", not '" + text + "'");
    values.push_back(int(value));
  }
  return values;
}

int RunBench(const BenchArgs& args) {
  SetQuiet(args.quiet);
  BenchOptions options;
  options.resolutions.clear();
  for (const std::string& r : SplitList(args.resolutions)) options.resolutions.push_back(ParseResolution(r));
  options.lightCounts = ParseIntegerList(args.lights, "--lights", "counts", 1, 4096);
  options.spp = args.spp;
  options.repeats = args.repeats;
  options.warmup = args.warmup;
  options.seed = args.seed;
  options.sampler = ParseSamplerKind(args.sampler);
  options.shadowSampling = ParseShadowSampling(args.shadowSampling);
  options.denoise = !args.noDenoise;
  options.edgeSamples = args.edgeSamples;
  options.rayBudgets = ParseIntegerList(args.rayBudgets, "--ray-budget", "budgets", 0, 1024);
  for (const int budget : options.rayBudgets)
    if (budget > 0 && args.spp != 1) throw UsageError("--ray-budget K replaces --spp");
  TrackCommandLineInputs({args.scene});
  CheckOutputPaths({args.json});

  std::unique_ptr<tbb::global_control> threadLimit;
  if (args.threads > 0)
    threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);
  const int threads = args.threads > 0 ? args.threads : tbb::info::default_concurrency();
  const Scene scene = LoadScene(args.scene);
  CheckOutputPaths({args.json});
  if (scene.lights.empty()) throw InputError(args.scene, "the scene has no area lights to benchmark");
  options.camera = SelectSceneCamera(scene, args.camera, args.scene);
  bool any = false;
  for (int k : options.lightCounts) any = any || k <= int(scene.lights.size());
  if (!any)
    throw InputError(args.scene,
                     "has " + std::to_string(scene.lights.size()) + " lights, fewer than every count of --lights");
  for (int k : options.lightCounts)
    if (k > int(scene.lights.size()))
      Warn(args.scene + ": " + std::to_string(k) + " lights asked for, the scene has " +
           std::to_string(scene.lights.size()) + ": row skipped");
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  Info("penumbra bench: " + args.scene + ", " + std::to_string(threads) + " threads, SIMD " +
       SimdIsaName(DefaultSimdIsa()) + ", " + std::to_string(args.repeats) + " frames per row after " +
       std::to_string(args.warmup) + " warm-up");
  const std::vector<BenchRow> rows = RunFrameBench(scene, accel, options, !args.quiet);
  std::fputs(BenchTable(rows).c_str(), stdout);
  if (!args.json.empty()) WriteTextFileAtomically(args.json, BenchJson(rows, args.scene, threads));
  return 0;
}

struct StudyArgs {
  std::string scene, output, reference, resolution;
  std::string spp = "1,2,4,8", monteCarloSpp = "1,4,16,64,256", frames = "1,2,4,8,16,32,64";
  std::string lights, rayBudgets = "8";
  int referenceSpp = 1024;
  int camera = -1, threads = 0;
  uint64_t seed = 0;
  std::optional<float> exposure;
  bool quiet = false;
};

int RunStudyCommand(const StudyArgs& args) {
  StudyOptions options;
  options.scene = args.scene;
  options.output = args.output;
  options.spp = UsageCheck([&] { return ParseSppList(args.spp, "--spp"); });
  options.monteCarloSpp = UsageCheck([&] { return ParseSppList(args.monteCarloSpp, "--mc-spp"); });
  options.frames = UsageCheck([&] { return ParseFrameList(args.frames, "--frames"); });
  if (!args.lights.empty()) {
    options.lightCounts = UsageCheck([&] { return ParseSppList(args.lights, "--lights"); });
    options.rayBudgets = UsageCheck([&] { return ParseSppList(args.rayBudgets, "--ray-budget"); });
  }
  options.referenceFile = args.reference;
  options.referenceSpp = args.referenceSpp;
  if (!args.resolution.empty()) options.resolution = ParseResolution(args.resolution);
  options.camera = args.camera;
  options.seed = args.seed;
  options.threads = args.threads;
  options.exposure = args.exposure;
  options.quiet = args.quiet;
  return RunStudy(options);
}

// Exit status of compare when --threshold fails (README, "Errors and exit status").
constexpr int ThresholdFailed = 3;

struct CompareArgs {
  std::string test, reference, emission;  // test: the candidate
  std::string json, errorImage;
  std::string metric;  // empty: flip
  std::optional<double> threshold;
  std::string flip = "auto";
  float ppd = DefaultPixelsPerDegree;
};

// Exit status: 0, or 2 when --threshold is given and the metric fails it.
int RunCompare(const CompareArgs& args) {
  // Check every option and output folder before reading or writing anything.
  const Metric metric = UsageCheck([&] { return ParseMetric(args.metric.empty() ? "flip" : args.metric); });
  if (!args.metric.empty() && !args.threshold) throw UsageError("--metric needs a --threshold to test");
  if (args.threshold) UsageCheck([&] { CheckThreshold(metric, *args.threshold); });
  if (args.flip != "auto" && args.flip != "ldr" && args.flip != "hdr")
    throw UsageError("--flip must be auto, ldr or hdr, not '" + args.flip + "'");
  if (!(args.ppd > 0 && args.ppd <= 1000)) throw UsageError("--ppd must be in (0, 1000]");
  if (!args.errorImage.empty() && LowercaseExtension(args.errorImage) != ".png")
    throw UsageError("--error-image must be a .png file, not '" + args.errorImage + "'");
  TrackCommandLineInputs({args.test, args.reference, args.emission});
  CheckOutputPaths({args.json, args.errorImage});

  const Image test = ReadImage(args.test), reference = ReadImage(args.reference);
  CheckComparable(test, args.test, reference, args.reference);
  PixelMask mask;
  if (!args.emission.empty()) {
    const Image emission = ReadImage(args.emission);
    if (emission.Width() != test.Width() || emission.Height() != test.Height())
      throw InputError(args.emission, "--mask-emission image differs in size from the images compared");
    mask = MaskOutEmitters(emission);
  }
  CompareOptions options;
  options.pixelsPerDegree = args.ppd;
  options.flip = args.flip == "auto" ? DefaultFlipVariant(args.reference)
                                     : (args.flip == "hdr" ? FlipVariant::Hdr : FlipVariant::Ldr);
  const ComparisonReport report = CompareImages(test, reference, mask, options);
  std::optional<ThresholdTest> threshold;
  if (args.threshold) threshold = TestThreshold(report, metric, *args.threshold);

  std::fputs(ComparisonTable(report, args.test, args.reference, threshold).c_str(), stdout);
  if (!args.errorImage.empty()) WritePng(args.errorImage, ComparisonErrorImage(report, mask));
  if (!args.json.empty())
    WriteTextFileAtomically(args.json, ComparisonJson(report, args.test, args.reference, threshold));
  return threshold && !threshold->pass ? ThresholdFailed : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"penumbra: correct soft shadows from area lights (Heitz, Hill & McGuire 2018)"};
  app.require_subcommand(1);
  RenderArgs args;
  CLI::App* render = app.add_subcommand("render", "Render a scene (glTF, OBJ or penumbra JSON) to an EXR or PNG image");
  render->add_option("scene", args.scene, "Scene file: .gltf, .glb, .obj or .json")->required();
  render
      ->add_option("--method,-m", args.method,
                   "reference: Monte Carlo ground truth; analytic: unshadowed LTC shading U; ratio: U S_N/U_N "
                   "(the paper); stochastic: S_N; average-visibility: U x mean visibility; hard-shadow: U x "
                   "visibility of the light centre")
      ->check(CLI::IsMember({"reference", "analytic", "ratio", "stochastic", "average-visibility", "hard-shadow"}))
      ->capture_default_str()
      ->group("Method");
  render->add_flag("--no-shadows", args.noShadows, "Reference without visibility: the unshadowed truth U")
      ->group("Method");
  render->add_option("--mis", args.mis, "MIS heuristic of the reference renderer")
      ->check(CLI::IsMember({"power", "balance"}))
      ->capture_default_str()
      ->group("Method");
  render
      ->add_option("--light-selection", args.lightSelection,
                   "Reference: the light each sample shades by, chosen in proportion to the analytic unshadowed "
                   "shading U_l mixed with a floor of the power pmf (analytic, the default), or to luminance x "
                   "solid angle (power)")
      ->check(CLI::IsMember({"power", "analytic"}))
      ->group("Method");
  render
      ->add_option("--light-floor", args.lightFloor,
                   "Reference, --light-selection analytic: the floor's share e in p = (1 - e) U_l / sum U + e "
                   "p_floor, p_floor ~ luminance x the light's solid angle as a point light (default 0.1; in (0, 1])")
      ->check(Finite)
      ->check(CLI::Range(1e-6, 1.0))
      ->group("Method");
  render
      ->add_option("--exact-lights", args.exactLights,
                   "Reference, --light-selection analytic: how many lights of each tile's list (ranked by their "
                   "analytic shading at a few of its points) get their LTC terms at every point; the others use "
                   "calibrated point-light estimates (default 32; docs/methods.md, \"Tile light lists\")")
      ->check(Integer<int>(1, 65536))
      ->group("Method");
  render
      ->add_option("--lobe-selection", args.lobeSelection,
                   "Reference, --light-selection analytic: the BSDF samples' choice of lobe, in proportion to the "
                   "analytic specular and diffuse shading (analytic, the default) or to the lobes' albedos (albedo)")
      ->check(CLI::IsMember({"albedo", "analytic"}))
      ->group("Method");
  render
      ->add_option("--spp,-s", args.spp,
                   "Samples per pixel (reference, default 64), or shadow rays per light per pixel (the "
                   "lighting-pass methods, default 1)")
      ->check(Integer<int>(1, 1 << 20))
      ->group("Sampling");
  render
      ->add_option("--ray-budget", args.rayBudget,
                   "Ratio and stochastic: K shadow rays per pixel in all, each choosing its light in proportion "
                   "to the light's analytic U (instead of --spp rays per light; docs/methods.md)")
      ->check(Integer<int>(1, 1024))
      ->group("Sampling");
  render
      ->add_option("--sampler", args.sampler,
                   "Random numbers of the lighting pass: blue-noise (Sobol, decorrelated across pixels by a "
                   "blue-noise mask), sobol (independent per pixel) or white")
      ->check(CLI::IsMember({"blue-noise", "sobol", "white"}))
      ->capture_default_str()
      ->group("Sampling");
  render
      ->add_option("--light-ratio", args.lightRatio,
                   "ratio: one RGB ratio of the sums over lights (summed) or one ratio per light (per-light)")
      ->check(CLI::IsMember({"summed", "per-light"}))
      ->capture_default_str()
      ->group("Method");
  render
      ->add_option("--shadow-sampling", args.shadowSampling,
                   "Lobe strategies of the shadow-ray MIS: paper (the BSDF's lobes; samples may miss the light) "
                   "or conditioned (the LTC lobes conditioned on the light: none miss)")
      ->check(CLI::IsMember({"paper", "conditioned"}))
      ->capture_default_str()
      ->group("Sampling");
  render->add_flag("--no-denoise", args.noDenoise, "ratio: the raw U S_N/U_N, without the shadow denoiser")
      ->group("Denoiser");
  render
      ->add_flag("--denoise", args.denoise,
                 "stochastic: apply the ratio's denoiser to S_N alone (\"fully stochastic + denoise\")")
      ->group("Denoiser");
  render
      ->add_option("--denoise-options", args.denoiseOptionsFile,
                   "JSON file of denoiser parameters, e.g. {\"radius\": 4, \"depth_weight\": 16} (docs/denoiser.md); "
                   "the flags below override it")
      ->group("Denoiser");
  const DenoiseOptions defaults;
  render
      ->add_option("--denoise-radius", args.denoiseRadius,
                   "Largest filter radius R in pixels (default " + std::to_string(defaults.radius) + ")")
      ->check(Integer<int>(INT_MIN, INT_MAX))
      ->group("Denoiser");
  render
      ->add_option("--denoise-noise-radius", args.denoiseNoiseRadius,
                   "Half length of the noise-estimate lines (default " + std::to_string(defaults.noiseRadius) + ")")
      ->check(Integer<int>(INT_MIN, INT_MAX))
      ->group("Denoiser");
  render
      ->add_option("--denoise-lines", args.denoiseLines,
                   "Lines of the noise estimate (default " + std::to_string(defaults.lineCount) + ")")
      ->check(Integer<int>(INT_MIN, INT_MAX))
      ->group("Denoiser");
  auto number = [](float v) {
    std::ostringstream text;
    text << v;
    return text.str();
  };
  render
      ->add_option("--denoise-depth-weight", args.denoiseDepthWeight,
                   "Edge stop on depth (default " + number(defaults.depthWeight) + ")")
      ->check(Finite)
      ->group("Denoiser");
  render
      ->add_option("--denoise-normal-weight", args.denoiseNormalWeight,
                   "Edge stop on normals (default " + number(defaults.normalWeight) + ")")
      ->check(Finite)
      ->group("Denoiser");
  render
      ->add_option("--denoise-plane-weight", args.denoisePlaneWeight,
                   "Edge stop on plane distance (default " + number(defaults.planeWeight) + ")")
      ->check(Finite)
      ->group("Denoiser");
  render
      ->add_option("--denoise-analytic-weight", args.denoiseAnalyticWeight,
                   "Edge stop on the analytic shading U (default " + number(defaults.analyticWeight) + ")")
      ->check(Finite)
      ->group("Denoiser");
  render
      ->add_flag("--no-tile-culling", args.noTileCulling,
                 "Shade every light in every tile (for measuring what tile light culling saves)")
      ->group("Performance");
  render->add_option("--seed", args.seed, "Random seed (same seed, same image, any thread count)")
      ->check(Integer<uint64_t>(0, UINT64_MAX))
      ->capture_default_str()
      ->group("Sampling");
  render->add_flag("--pixel-center", args.pixelCenter, "Trace every sample through the pixel centre (no box filter)")
      ->group("Sampling");
  render
      ->add_option("--edge-samples", args.edgeSamples,
                   "G-buffer methods, single frames: sub-pixel camera rays per pixel on a geometric edge, which "
                   "box-filter it with analytic shading (default 8; 0: pixel centres only; docs/antialias.md)")
      ->check(Integer<int>(0, 1024))
      ->group("Sampling");
  render->add_option("--resolution,-r", args.resolution, "Image size WxH (default: the scene's, else 512 wide)")
      ->group("Camera");
  render->add_option("--camera,-c", args.camera, "Index of the scene camera to use (default: the first)")
      ->check(Integer<int>(0, 1 << 20))
      ->group("Camera");
  render->add_option("--output,-o", args.output, "Output image, .exr (linear float) or .png (sRGB, clamped)")
      ->group("Output");
  render->add_option("--exposure", args.exposure, "PNG exposure in stops (linear x 2^EV before clamping)")
      ->check(Finite)
      ->capture_default_str()
      ->group("Output");
  render
      ->add_flag("--aov", args.aovs,
                 "Also write albedo, normal, depth and, for the lighting-pass methods, unshadowed (U), "
                 "unshadowed_estimate (U_N), shadowed_estimate (S_N), shadow_ratio (S_N/U_N) and probabilities "
                 "(P_brdf, P_diff, hit fraction): EXR layers, or NAME.<aov>.exr beside a PNG")
      ->group("Output");
  render->add_option("--stats", args.statsFile, "Write timings and ray counts as JSON to this file")->group("Output");
  render->add_option("--threads,-t", args.threads, "Worker threads (default: all cores)")
      ->check(Integer<int>(1, 1024))
      ->group("Performance");
  render->add_flag("--quiet,-q", args.quiet, "No progress bar or summary")->group("Output");
  render
      ->add_option("--frames,-k", args.frames,
                   "Render K jittered frames through the temporal accumulation (ratio, stochastic, "
                   "average-visibility, hard-shadow) and write the last, or every frame for an --output "
                   "pattern like frame_%04d.exr (docs/temporal.md)")
      ->check(Integer<int>(1, 65536))
      ->group("Temporal");
  render
      ->add_option("--camera-path", args.cameraPath,
                   "JSON camera keys interpolated over the --frames (docs/temporal.md); needs an --output pattern")
      ->group("Temporal");
  render
      ->add_option("--history-limit", args.historyLimit,
                   "Longest history in frames (default: unlimited for a still, which converges; 16 with --camera-path)")
      ->check(Integer<int>(1, 65536))
      ->group("Temporal");
  render->add_flag("--no-jitter", args.noJitter, "Every frame through the pixel centres (no temporal anti-aliasing)")
      ->group("Temporal");

  BenchArgs benchArgs;
  CLI::App* bench =
      app.add_subcommand("bench",
                         "Time every pass of a ratio-estimator frame, against the same rays cast bare through Embree");
  bench->add_option("scene", benchArgs.scene, "Scene file: .gltf, .glb, .obj or .json")->required();
  bench->add_option("--resolution,-r", benchArgs.resolutions, "Image sizes, comma-separated (e.g. 960x540,1920x1080)")
      ->capture_default_str();
  bench->add_option("--lights", benchArgs.lights, "Light counts: the scene's first k lights, comma-separated")
      ->capture_default_str();
  bench->add_option("--spp,-s", benchArgs.spp, "Shadow rays per light per pixel")
      ->check(Integer<int>(1, 1024))
      ->capture_default_str();
  bench->add_option("--repeats", benchArgs.repeats, "Timed frames per row (medians are reported)")
      ->check(Integer<int>(1, 1000))
      ->capture_default_str();
  bench->add_option("--warmup", benchArgs.warmup, "Untimed frames before them")
      ->check(Integer<int>(0, 1000))
      ->capture_default_str();
  bench->add_option("--seed", benchArgs.seed, "Random seed")
      ->check(Integer<uint64_t>(0, UINT64_MAX))
      ->capture_default_str();
  bench->add_option("--sampler", benchArgs.sampler, "blue-noise, sobol or white")
      ->check(CLI::IsMember({"blue-noise", "sobol", "white"}))
      ->capture_default_str();
  bench->add_option("--shadow-sampling", benchArgs.shadowSampling, "paper or conditioned (see render --help)")
      ->check(CLI::IsMember({"paper", "conditioned"}))
      ->capture_default_str();
  bench->add_flag("--no-denoise", benchArgs.noDenoise, "Time the raw ratio, without the shadow denoiser");
  bench
      ->add_option("--edge-samples", benchArgs.edgeSamples,
                   "Sub-pixel rays per geometric-edge pixel (0: off; see render --help)")
      ->check(Integer<int>(0, 1024))
      ->capture_default_str();
  bench
      ->add_option("--ray-budget", benchArgs.rayBudgets,
                   "Shadow rays per pixel over all lights, chosen by U, comma-separated: a row each (0: --spp "
                   "per light; see render --help)")
      ->capture_default_str();
  bench->add_option("--camera,-c", benchArgs.camera, "Index of the scene camera")->check(Integer<int>(0, 1 << 20));
  bench->add_option("--threads,-t", benchArgs.threads, "Worker threads (default: all cores)")
      ->check(Integer<int>(1, 1024));
  bench->add_option("--json", benchArgs.json, "Also write the table as JSON to this file");
  bench->add_flag("--quiet,-q", benchArgs.quiet, "No progress bar");

  StudyArgs studyArgs;
  CLI::App* study = app.add_subcommand(
      "study",
      "Render every method at several sample counts, time and measure each against a reference, and write "
      "an HTML report with images, crops, error maps, a convergence plot and the speed-up (docs/study.md)");
  study->add_option("scene", studyArgs.scene, "Scene file: .gltf, .glb, .obj or .json")->required();
  study->add_option("--output,-o", studyArgs.output, "Folder for the report (default: SCENE_study)")->group("Output");
  study
      ->add_option("--spp,-s", studyArgs.spp,
                   "Shadow rays per light per pixel of the G-buffer methods, comma-separated")
      ->capture_default_str()
      ->group("Sampling");
  study->add_option("--mc-spp", studyArgs.monteCarloSpp, "Samples per pixel of the plain Monte Carlo curve")
      ->capture_default_str()
      ->group("Sampling");
  study
      ->add_option("--frames,-k", studyArgs.frames,
                   "Frame counts K of the temporally accumulated ratio (a still camera, the smallest --spp per frame)")
      ->capture_default_str()
      ->group("Sampling");
  study
      ->add_option("--lights", studyArgs.lights,
                   "Light-count sweep: the scene lit by its first k lights for each k of this comma-separated list, "
                   "the ratio with one ray per light and with each --ray-budget, and plain Monte Carlo at each "
                   "--mc-spp, against a reference of --reference-spp per count (docs/study.md)")
      ->group("Light-count sweep");
  study->add_option("--ray-budget", studyArgs.rayBudgets, "Ray budgets of the light-count sweep, comma-separated")
      ->capture_default_str()
      ->group("Light-count sweep");
  study->add_option("--reference", studyArgs.reference, "Reference EXR of the same size (default: render one)")
      ->group("Reference");
  study->add_option("--reference-spp", studyArgs.referenceSpp, "Samples per pixel of the rendered reference")
      ->check(Integer<int>(1, 1 << 20))
      ->capture_default_str()
      ->group("Reference");
  study->add_option("--resolution,-r", studyArgs.resolution, "Image size WxH (default: the scene's, else 512 wide)")
      ->group("Camera");
  study->add_option("--camera,-c", studyArgs.camera, "Index of the scene camera")
      ->check(Integer<int>(0, 1 << 20))
      ->group("Camera");
  study->add_option("--seed", studyArgs.seed, "Random seed")
      ->check(Integer<uint64_t>(0, UINT64_MAX))
      ->capture_default_str()
      ->group("Sampling");
  study
      ->add_option(
          "--exposure", studyArgs.exposure,
          "PNG exposure in stops, the same for every image (default: the reference's 99th percentile is white)")
      ->check(Finite)
      ->group("Output");
  study->add_option("--threads,-t", studyArgs.threads, "Worker threads (default: all cores)")
      ->check(Integer<int>(1, 1024))
      ->group("Performance");
  study->add_flag("--quiet,-q", studyArgs.quiet, "No progress bar or summary")->group("Output");

  CompareArgs compareArgs;
  CLI::App* compare =
      app.add_subcommand("compare",
                         "Measure an image against a reference: RMSE, MSE, relMSE, MRAE, SSIM, FLIP (docs/compare.md)");
  compare->add_option("candidate", compareArgs.test, "Image to measure (.exr or .png)")->required();
  compare->add_option("reference", compareArgs.reference, "Reference image (.exr or .png)")->required();
  compare->add_option("--mask-emission", compareArgs.emission, "Leave out pixels where this image is non-zero")
      ->group("Input");
  compare
      ->add_option("--flip", compareArgs.flip,
                   "FLIP variant: ldr, hdr, or auto (HDR-FLIP for an EXR reference, LDR-FLIP for a PNG one)")
      ->capture_default_str()
      ->group("Metrics");
  compare
      ->add_option("--ppd", compareArgs.ppd,
                   "FLIP's pixels per degree of visual angle (67: 0.7 m from a 0.7 m 4K monitor)")
      ->check(Finite)
      ->capture_default_str()
      ->group("Metrics");
  compare->add_option("--json", compareArgs.json, "Also write every metric as JSON to this file")->group("Output");
  compare
      ->add_option("--error-image", compareArgs.errorImage,
                   "Write the FLIP map in false colour (magma), with a legend, to this .png")
      ->group("Output");
  compare
      ->add_option("--metric", compareArgs.metric,
                   "Metric that --threshold tests: rmse, mse, relmse, mrae, flip (the default; pass if <= T) or "
                   "ssim (pass if >= T)")
      ->group("Pass/fail");
  compare->add_option("--threshold", compareArgs.threshold, "Exit with status 2 when the metric fails this threshold")
      ->group("Pass/fail");

  ViewArgs viewArgs;
  std::string viewResolution;
  CLI::App* view = app.add_subcommand(
      "view",
      "Open a window on a scene: fly through it, move its lights, watch the ratio estimator's soft shadows "
      "update live (docs/viewer.md). Mouse: left drag orbits, shift + left or middle drag pans, the wheel "
      "dollies, right drag looks around, a click picks a light, ctrl + left drag moves it and alt + left drag turns "
      "it. Keys: W A S D and "
      "Page Up / Down fly, F frames the scene, C prints the camera, P saves a PNG, E an EXR, H hides the "
      "panel, Esc quits");
  view->add_option("scene", viewArgs.scene, "Scene file: .gltf, .glb, .obj or .json")->required();
  view->add_option("--method,-m", viewArgs.method,
                   "ratio, stochastic, average-visibility, hard-shadow, analytic or reference (progressive)")
      ->check(CLI::IsMember({"ratio", "stochastic", "average-visibility", "hard-shadow", "analytic", "reference"}))
      ->capture_default_str()
      ->group("Method");
  view->add_option("--spp,-s", viewArgs.spp, "Shadow rays per light per pixel and frame")
      ->check(Integer<int>(1, 1024))
      ->capture_default_str()
      ->group("Method");
  view->add_flag(
          "--no-denoise", viewArgs.noDenoise,
          "Without the shadow denoiser (ratio: the raw ratio; stochastic: S_N alone, as `render --method stochastic`)")
      ->group("Method");
  view->add_flag("--no-accumulate", viewArgs.noAccumulate, "Every frame alone (no temporal accumulation)")
      ->group("Method");
  view->add_option("--aov", viewArgs.aov,
                   "What to show: colour, u, ratio-raw, ratio-denoised, noise, filter-radius, probabilities, history, "
                   "albedo, normal, depth")
      ->capture_default_str()
      ->group("Display");
  view->add_option("--exposure", viewArgs.exposure, "Exposure in stops")
      ->check(Finite)
      ->capture_default_str()
      ->group("Display");
  view->add_option("--resolution,-r", viewResolution, "Window and image size WxH (default: the scene's, else 512 wide)")
      ->group("Camera");
  view->add_option("--camera,-c", viewArgs.camera, "Index of the scene camera to start from (default: the first)")
      ->check(Integer<int>(0, 1 << 20))
      ->group("Camera");
  view->add_option("--save-camera", viewArgs.saveCamera, "At exit, write the camera as a --camera-path JSON file")
      ->group("Camera");
  view->add_option("--frames,-k", viewArgs.frames,
                   "Render K frames (each shown), then exit; with a still camera the last is `penumbra render "
                   "--method ratio --frames K`")
      ->check(Integer<int>(1, 65536))
      ->group("Scripted");
  view->add_option("--screenshot", viewArgs.screenshot,
                   "With --frames: write the last frame as shown, without the UI (.png)")
      ->group("Scripted");
  view->add_option("--ui-screenshot", viewArgs.uiScreenshot, "With --frames: write the whole window with its UI (.png)")
      ->group("Scripted");
  view->add_option("--script", viewArgs.script,
                   "Replay recorded input (camera moves, light edits, settings, keys at given frames; docs/viewer.md)")
      ->group("Scripted");
  view->add_option("--threads,-t", viewArgs.threads, "Worker threads (default: all cores)")
      ->check(Integer<int>(1, 1024))
      ->group("Performance");
  view->add_flag("--quiet,-q", viewArgs.quiet, "No messages but errors")->group("Output");

  // One error format for every user error (README, "Errors and exit status"): one
  // "penumbra: error:" line; status 2 for usage errors, 1 for bad input or failed I/O.
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "penumbra: error: %s\nRun with --help for the options.\n", e.what());
    return 2;
  }
  TrackInputFiles(true);
  try {
    if (render->parsed()) return RunRender(args);
    if (compare->parsed()) return RunCompare(compareArgs);
    if (bench->parsed()) return RunBench(benchArgs);
    if (study->parsed()) return RunStudyCommand(studyArgs);
    if (view->parsed()) {
      if (!viewResolution.empty()) viewArgs.size = ParseResolution(viewResolution);
      return RunView(viewArgs);
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "penumbra: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "penumbra: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
