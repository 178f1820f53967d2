// penumbra._core: the compiled half of the Python package `penumbra` (docs/python.md).
// It wraps the library's own entry points (LoadScene, RenderGBuffer, FrameRenderer,
// TemporalRenderer, RenderReference, RenderAnalytic, CompareImages, image I/O) the way
// `penumbra render` and `penumbra compare` call them, so that the same options give the same
// images and figures. python/penumbra/__init__.py adds the pure-Python conveniences.
//
// Conventions: images cross as float32 NumPy arrays, H x W x C (C = 3; H x W for one channel),
// row 0 at the top, linear radiance; every array handed to Python is a copy that Python owns.
// Rendering runs with the GIL released, on at most `threads` TBB workers (an arena of the
// call, not a process-wide limit). penumbra's InputError becomes penumbra.InputError
// (a RuntimeError), its usage errors (std::invalid_argument) ValueError.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/denoise/denoise_options.h"
#include "penumbra/image/comparison.h"
#include "penumbra/image/image_io.h"
#include "penumbra/image/metrics.h"
#include "penumbra/lights/area_light.h"
#include "penumbra/render/analytic.h"
#include "penumbra/render/camera.h"
#include "penumbra/render/edge_antialias.h"
#include "penumbra/render/frame.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/render/light_selection.h"
#include "penumbra/render/methods.h"
#include "penumbra/render/reference.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/temporal/camera_path.h"
#include "penumbra/temporal/temporal_renderer.h"
#include "penumbra/util/error.h"
#include "penumbra/util/path.h"

namespace py = pybind11;

namespace penumbra {
namespace {

// ---- arrays <-> images ---------------------------------------------------------------

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

py::array_t<float> ToArray(const Image& image) {
  std::vector<py::ssize_t> shape = {image.Height(), image.Width()};
  if (image.Channels() != 1) shape.push_back(image.Channels());
  py::array_t<float> array(shape);
  std::memcpy(array.mutable_data(), image.Data(), image.PixelCount() * image.Channels() * sizeof(float));
  return array;
}

Image FromArray(const py::handle& object, const std::string& what) {
  const FloatArray array = FloatArray::ensure(object);
  if (!array) throw std::invalid_argument(what + ": expected an array of numbers");
  if (array.ndim() != 2 && array.ndim() != 3)
    throw std::invalid_argument(what + ": expected an H x W x 3 (or H x W, H x W x 1) array, not " +
                                std::to_string(array.ndim()) + "-dimensional");
  const py::ssize_t height = array.shape(0), width = array.shape(1), channels = array.ndim() == 3 ? array.shape(2) : 1;
  if (channels != 1 && channels != 3)
    throw std::invalid_argument(what + ": expected 1 or 3 channels, not " + std::to_string(channels));
  if (width < 1 || height < 1 || width > 65536 || height > 65536)
    throw std::invalid_argument(what + ": an image must be 1x1 to 65536x65536 pixels");
  Image image{int(width), int(height), int(channels)};
  std::memcpy(image.Data(), array.data(), image.PixelCount() * channels * sizeof(float));
  return image;
}

bool IsPath(const py::handle& object) { return py::isinstance<py::str>(object) || py::hasattr(object, "__fspath__"); }
std::string PathString(const py::handle& object) {
  return py::str(py::module_::import("os").attr("fspath")(object)).cast<std::string>();
}

py::object ParseJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

Vec3f ToVec3(const py::handle& object, const std::string& what) {
  const auto v = object.cast<std::vector<float>>();
  if (v.size() != 3) throw std::invalid_argument(what + ": expected 3 numbers");
  return {v[0], v[1], v[2]};
}
py::tuple FromVec3(Vec3f v) { return py::make_tuple(v.x, v.y, v.z); }

// ---- options shared by the renderers -----------------------------------------------------

// The Python Scene: the loaded scene and, once rendered, its Embree BVH, shared by every
// renderer of the scene (each holds a PyScene, so the scene outlives them all) and built once.
class PyScene {
 public:
  explicit PyScene(Scene scene) : state_(std::make_shared<State>()) { state_->scene = std::move(scene); }
  const Scene& Get() const { return state_->scene; }
  // The BVH, built on the first call; call without the GIL.
  const EmbreeScene& Accel() const {
    std::lock_guard lock(state_->mutex);
    if (!state_->accel) {
      state_->device = std::make_unique<EmbreeDevice>();
      state_->accel = std::make_unique<EmbreeScene>(*state_->device, state_->scene);
    }
    return *state_->accel;
  }

 private:
  struct State {
    Scene scene;
    std::mutex mutex;  // guards the lazy build
    std::unique_ptr<EmbreeDevice> device;
    std::unique_ptr<EmbreeScene> accel;
  };
  std::shared_ptr<State> state_;
};

Camera ResolveCamera(const Scene& scene, const py::object& camera) {
  if (camera.is_none()) return SelectCamera(scene, -1);
  if (py::isinstance<Camera>(camera)) return camera.cast<Camera>();
  if (py::isinstance<py::int_>(camera)) {
    const long index = camera.cast<long>();
    if (index < 0 || index >= long(scene.cameras.size()))
      throw std::invalid_argument("camera " + std::to_string(index) + " does not exist: the scene has " +
                                  std::to_string(scene.cameras.size()) + " camera(s)");
    return SelectCamera(scene, int(index));
  }
  throw std::invalid_argument("camera must be None, an index into scene.cameras or a penumbra.Camera");
}

// width and height: both, or neither (the scene file's resolution, else 512 wide at the
// camera's aspect, as `penumbra render` without --resolution).
std::pair<int, int> ResolveSize(const Scene& scene, const Camera& camera, std::optional<int> width,
                                std::optional<int> height) {
  if (width.has_value() != height.has_value()) throw std::invalid_argument("give both width and height, or neither");
  if (width) {
    if (*width < 1 || *height < 1 || *width > 16384 || *height > 16384)
      throw std::invalid_argument("width and height must be between 1 and 16384, not " + std::to_string(*width) + "x" +
                                  std::to_string(*height));
    return {*width, *height};
  }
  if (scene.resolution) return *scene.resolution;
  const float aspect = camera.aspect.value_or(1.0f);
  return {512, std::max(1, int(std::lround(512 / aspect)))};
}

DenoiseOptions ResolveDenoiser(const py::object& denoiser) {
  DenoiseOptions options;
  if (denoiser.is_none()) return options;
  if (!py::isinstance<py::dict>(denoiser))
    throw std::invalid_argument("denoiser must be a dict of docs/denoiser.md's parameters (as in --denoise-options)");
  const std::string text = py::module_::import("json").attr("dumps")(denoiser).cast<std::string>();
  try {
    options = DenoiseOptionsFromJson(nlohmann::json::parse(text), "denoiser");
    options.Validate();
  } catch (const InputError& e) {
    throw std::invalid_argument(e.what());  // a bad value, not a bad file
  }
  return options;
}

int CheckThreads(std::optional<int> threads) {
  if (threads && (*threads < 1 || *threads > 4096))
    throw std::invalid_argument("threads must be at least 1, not " + std::to_string(*threads));
  return threads.value_or(tbb::task_arena::automatic);
}

// The G-buffer methods' options, as `penumbra render` makes them (MakeFrameOptions).
FrameOptions MakeFrame(Method method, LightRatio lightRatio, int spp, uint64_t seed, std::optional<bool> denoise,
                       const std::string& sampler, const std::string& shadowSampling, int rayBudget,
                       const DenoiseOptions& denoiser, bool aovs) {
  if (denoise && method != Method::Ratio && method != Method::Stochastic)
    throw std::invalid_argument("denoise is an option of method 'ratio' (denoised by default) and 'stochastic'");
  FrameOptions frame;
  frame.method = method;
  frame.lightRatio = lightRatio;
  frame.denoise = denoise.value_or(method == Method::Ratio);
  frame.denoiser = denoiser;
  frame.aovs = aovs;
  LightingOptions& lighting = frame.lighting;
  lighting.spp = spp;
  lighting.seed = seed;
  lighting.sampler = ParseSamplerKind(sampler);
  lighting.shadowSampling = ParseShadowSampling(shadowSampling);
  lighting.hardShadows = method == Method::HardShadow;
  lighting.rayBudget = rayBudget;
  lighting.progressBar = false;
  return frame;
}

py::dict AovDict(const GBuffer* gbuffer, const std::vector<std::pair<std::string, Image>>& rendererAovs) {
  py::dict aovs;
  if (gbuffer && gbuffer->width > 0) {
    aovs["albedo"] = ToArray(AlbedoImage(*gbuffer));
    aovs["normal"] = ToArray(NormalImage(*gbuffer));
    aovs["depth"] = ToArray(DepthImage(*gbuffer));
  }
  for (const auto& [name, image] : rendererAovs) aovs[py::str(name)] = ToArray(image);
  return aovs;
}

// ---- Renderer: single frames of any method -----------------------------------------------

class PyRenderer {
 public:
  PyRenderer(const PyScene& scene, const std::string& method, std::optional<int> width, std::optional<int> height,
             const py::object& camera, std::optional<int> spp, uint64_t seed, std::optional<bool> denoise,
             std::optional<int> edgeSamples, const std::string& sampler, const std::string& shadowSampling,
             const std::string& lightRatio, int rayBudget, bool shadows, bool pixelCenter,
             const std::string& lightSelection, std::optional<float> lightFloor, std::optional<int> exactLights,
             const std::optional<std::string>& lobeSelection, const std::string& mis, std::optional<int> threads,
             const py::object& denoiser, bool aovs)
      : scene_(scene), aovsEnabled_(aovs) {
    const Scene& s = scene.Get();
    method_ = ParseMethod(method);
    const LightRatio ratio = ParseLightRatio(lightRatio);
    if (spp && *spp < 1) throw std::invalid_argument("spp must be at least 1, not " + std::to_string(*spp));
    if (rayBudget < 0) throw std::invalid_argument("ray_budget must be 0 (off) or positive");
    if (method_ != Method::Reference && (!shadows || pixelCenter || lightSelection != "analytic" || lightFloor ||
                                         exactLights || lobeSelection || mis != "power"))
      throw std::invalid_argument(
          "shadows, pixel_center, light_selection, light_floor, exact_lights, lobe_selection "
          "and mis are options of method 'reference'");
    if ((lightFloor || exactLights || lobeSelection == "analytic") && lightSelection == "power")
      throw std::invalid_argument(
          "light_floor, exact_lights and lobe_selection 'analytic' need light_selection "
          "'analytic' (its terms)");
    if (exactLights && !(*exactLights >= 1 && *exactLights <= 65536))
      throw std::invalid_argument("exact_lights must be from 1 to 65536");
    if (lightFloor && !(*lightFloor >= 1e-6f && *lightFloor <= 1))
      throw std::invalid_argument("light_floor must be in [1e-6, 1]");
    if (lobeSelection && *lobeSelection != "analytic" && *lobeSelection != "albedo")
      throw std::invalid_argument("lobe_selection must be 'analytic' or 'albedo', not '" + *lobeSelection + "'");
    if (mis != "power" && mis != "balance")
      throw std::invalid_argument("mis must be 'power' or 'balance', not '" + mis + "'");
    if (edgeSamples && method_ == Method::Reference)
      throw std::invalid_argument(
          "edge_samples is an option of the G-buffer methods (the reference box-filters every pixel)");
    if (edgeSamples && *edgeSamples < 0) throw std::invalid_argument("edge_samples must be 0 (off) or positive");
    if (method_ == Method::Analytic && spp)
      throw std::invalid_argument("method 'analytic' takes no samples: leave out spp");
    if (rayBudget > 0) {
      if (spp) throw std::invalid_argument("ray_budget K replaces spp: K shadow rays per pixel over all lights");
      if (!UsesLightingPass(method_))
        throw std::invalid_argument("ray_budget is an option of methods 'ratio' and 'stochastic'");
      CheckRayBudget(method_, ratio, rayBudget);
    }
    spp_ = spp.value_or(method_ == Method::Reference ? 64 : 1);
    threads_ = CheckThreads(threads);
    camera_ = ResolveCamera(s, camera);
    size_ = ResolveSize(s, camera_, width, height);
    const DenoiseOptions denoiseOptions = ResolveDenoiser(denoiser);
    if (UsesLightingPass(method_)) {
      FrameOptions frame =
          MakeFrame(method_, ratio, spp_, seed, denoise, sampler, shadowSampling, rayBudget, denoiseOptions, aovs);
      frame.edgeSamples = edgeSamples.value_or(frame.edgeSamples);
      frame_.emplace(frame);
    } else if (denoise.has_value() || !denoiser.is_none()) {
      throw std::invalid_argument("denoise and denoiser are options of methods 'ratio' and 'stochastic'");
    }
    if (sampler != "blue-noise" || shadowSampling != "paper")
      if (!UsesLightingPass(method_))
        throw std::invalid_argument("sampler and shadow_sampling are options of the lighting-pass methods");
    edges_.samples = edgeSamples.value_or(edges_.samples);
    edges_.seed = seed;
    reference_.spp = spp_;
    reference_.seed = seed;
    reference_.pixelCenter = pixelCenter;
    reference_.shadows = shadows;
    reference_.lightSelection = ParseLightSelection(lightSelection);
    reference_.heuristic = mis == "balance" ? MisHeuristic::Balance : MisHeuristic::Power;
    if (lightFloor) reference_.analyticFloor = *lightFloor;
    if (exactLights) reference_.exactLights = *exactLights;
    if (lobeSelection) reference_.analyticLobes = *lobeSelection == "analytic";
    reference_.progressBar = false;
  }

  py::array_t<float> Render(const py::object& camera) {
    const Camera view = camera.is_none() ? camera_ : ResolveCamera(scene_.Get(), camera);
    Image result;
    {
      // Nothing below takes the GIL while holding mutex_ (no deadlock with aovs()).
      py::gil_scoped_release release;
      std::lock_guard lock(mutex_);
      const Scene& scene = scene_.Get();
      const EmbreeScene& accel = scene_.Accel();
      const auto [width, height] = size_;
      RenderStats stats;
      stats.method = MethodName(method_);
      stats.width = width;
      stats.height = height;
      stats.spp = spp_;
      stats.bvhBuildMs = accel.BuildMilliseconds();  // of the scene's one BVH, built on its first render
      tbb::task_arena arena(threads_);
      stats.threads = arena.max_concurrency();
      arena.execute([&] {
        const bool wantGBuffer = method_ != Method::Reference || aovsEnabled_;
        if (wantGBuffer) RenderGBuffer(scene, accel, view, width, height, gbuffer_, stats);
        if (method_ == Method::Analytic) {
          image_ = RenderAnalytic(scene, gbuffer_, stats);
          AntialiasEdges(scene, accel, gbuffer_, nullptr, edges_, image_, stats);
        } else if (frame_) {
          image_ = frame_->Render(scene, accel, gbuffer_, stats);
        } else {
          image_ = RenderReference(scene, accel, view, width, height, reference_, stats);
        }
      });
      stats_ = stats.ToJson();
      rendered_ = true;
      result = image_;
    }
    return ToArray(result);
  }

  py::dict Aovs() const {
    if (!aovsEnabled_) throw std::invalid_argument("aovs() needs a Renderer made with aovs=True");
    std::lock_guard lock(mutex_);
    if (!rendered_) throw std::invalid_argument("aovs() comes after render()");
    return AovDict(&gbuffer_, frame_ ? frame_->Aovs() : std::vector<std::pair<std::string, Image>>{});
  }
  py::object Stats() const {
    std::lock_guard lock(mutex_);
    if (!rendered_) return py::none();
    return ParseJson(stats_);
  }
  py::tuple Size() const { return py::make_tuple(size_.first, size_.second); }
  std::string MethodString() const { return MethodName(method_); }
  int Spp() const { return spp_; }
  const Camera& DefaultView() const { return camera_; }

 private:
  PyScene scene_;
  Method method_ = Method::Ratio;
  bool aovsEnabled_ = false;
  int spp_ = 1;
  int threads_ = tbb::task_arena::automatic;
  Camera camera_;
  std::pair<int, int> size_;
  std::optional<FrameRenderer> frame_;
  EdgeAntialiasOptions edges_;
  ReferenceOptions reference_;
  GBuffer gbuffer_;
  Image image_;
  std::string stats_;
  bool rendered_ = false;
  mutable std::mutex mutex_;
};

// ---- TemporalRenderer: one frame per call, histories carried -----------------------------

class PyTemporalRenderer {
 public:
  PyTemporalRenderer(const PyScene& scene, const std::string& method, std::optional<int> width,
                     std::optional<int> height, const py::object& camera, int spp, uint64_t seed,
                     std::optional<bool> denoise, const std::string& sampler, const std::string& shadowSampling,
                     bool jitter, int historyLimit, std::optional<int> threads, const py::object& denoiser, bool aovs)
      : scene_(scene), aovsEnabled_(aovs) {
    const Scene& s = scene.Get();
    const Method m = ParseMethod(method);
    if (m != Method::Ratio && m != Method::Stochastic && m != Method::AverageVisibility && m != Method::HardShadow)
      throw std::invalid_argument(
          "TemporalRenderer renders methods 'ratio', 'stochastic', 'average-visibility' and "
          "'hard-shadow', not '" +
          method + "'");
    if (spp < 1) throw std::invalid_argument("spp must be at least 1, not " + std::to_string(spp));
    if (historyLimit < 0) throw std::invalid_argument("history_limit must be 0 (unlimited) or positive");
    threads_ = CheckThreads(threads);
    camera_ = ResolveCamera(s, camera);
    size_ = ResolveSize(s, camera_, width, height);
    TemporalOptions options;
    options.frame = MakeFrame(m, LightRatio::Summed, spp, seed, denoise, sampler, shadowSampling, 0,
                              ResolveDenoiser(denoiser), aovs);
    options.jitter = jitter;
    options.historyLimit = historyLimit;
    options.Validate();
    renderer_.emplace(options);
    stats_.method = MethodName(m);
    stats_.width = size_.first;
    stats_.height = size_.second;
    stats_.spp = spp;
    stats_.frames = 0;
  }

  py::array_t<float> Render(const py::object& camera) {
    const Camera view = camera.is_none() ? camera_ : ResolveCamera(scene_.Get(), camera);
    Image result;
    {
      py::gil_scoped_release release;
      std::lock_guard lock(mutex_);
      const EmbreeScene& accel = scene_.Accel();
      stats_.bvhBuildMs = accel.BuildMilliseconds();
      tbb::task_arena arena(threads_);
      stats_.threads = arena.max_concurrency();
      arena.execute([&] { result = renderer_->Render(scene_.Get(), accel, view, size_.first, size_.second, stats_); });
      ++stats_.frames;
    }
    return ToArray(result);
  }
  void Reset() {
    std::lock_guard lock(mutex_);
    renderer_->Reset();
  }
  void InvalidateShading() {
    std::lock_guard lock(mutex_);
    renderer_->InvalidateShading();
  }
  int Frames() const { return renderer_->FramesRendered(); }
  py::dict Aovs() const {
    if (!aovsEnabled_) throw std::invalid_argument("aovs() needs a TemporalRenderer made with aovs=True");
    std::lock_guard lock(mutex_);
    if (renderer_->FramesRendered() == 0) throw std::invalid_argument("aovs() comes after render()");
    return AovDict(&renderer_->CurrentGBuffer(), renderer_->Aovs());
  }
  py::object Stats() const {
    std::lock_guard lock(mutex_);
    if (renderer_->FramesRendered() == 0) return py::none();
    return ParseJson(stats_.ToJson());
  }
  py::tuple Size() const { return py::make_tuple(size_.first, size_.second); }
  const Camera& DefaultView() const { return camera_; }

 private:
  PyScene scene_;
  bool aovsEnabled_ = false;
  int threads_ = tbb::task_arena::automatic;
  Camera camera_;
  std::pair<int, int> size_;
  std::optional<TemporalRenderer> renderer_;
  RenderStats stats_;
  mutable std::mutex mutex_;
};

// ---- compare ---------------------------------------------------------------------------

Image ImageArgument(const py::handle& object, const std::string& role, std::string& name) {
  if (IsPath(object)) {
    name = PathString(object);
    py::gil_scoped_release release;
    return ReadImage(name);
  }
  name = "<array>";
  Image image = FromArray(object, role);
  if (image.Channels() == 3) return image;
  Image rgb(image.Width(), image.Height(), 3);  // grey, as a Y-only EXR reads
  for (int y = 0; y < image.Height(); ++y)
    for (int x = 0; x < image.Width(); ++x) rgb.SetRgb(x, y, image.Rgb(x, y));
  return rgb;
}

py::object Compare(const py::object& candidate, const py::object& reference, const py::object& emission,
                   const std::string& flip, float pixelsPerDegree, bool errorMap) {
  if (flip != "auto" && flip != "ldr" && flip != "hdr")
    throw std::invalid_argument("flip must be 'auto', 'ldr' or 'hdr', not '" + flip + "'");
  if (!(pixelsPerDegree > 0 && pixelsPerDegree <= 1000))
    throw std::invalid_argument("pixels_per_degree must be in (0, 1000]");
  std::string candidateName, referenceName, emissionName;
  const Image test = ImageArgument(candidate, "candidate", candidateName);
  const Image ref = ImageArgument(reference, "reference", referenceName);
  CheckComparable(test, candidateName, ref, referenceName);
  PixelMask mask;
  if (!emission.is_none()) {
    const Image e = ImageArgument(emission, "emission", emissionName);
    if (e.Width() != test.Width() || e.Height() != test.Height())
      throw InputError(emissionName, "the emission image differs in size from the images compared");
    mask = MaskOutEmitters(e);
  }
  CompareOptions options;
  options.pixelsPerDegree = pixelsPerDegree;
  if (flip == "auto") options.flip = IsPath(reference) ? DefaultFlipVariant(referenceName) : FlipVariant::Hdr;
  else options.flip = flip == "hdr" ? FlipVariant::Hdr : FlipVariant::Ldr;
  std::optional<ComparisonReport> report;
  {
    py::gil_scoped_release release;
    report = CompareImages(test, ref, mask, options);
  }
  py::object metrics = ParseJson(ComparisonJson(*report, candidateName, referenceName));
  if (!errorMap) return metrics;
  return py::make_tuple(metrics, ToArray(report->flipMap));
}

// ---- image files -------------------------------------------------------------------------

py::array_t<float> ReadImageFile(const py::object& path) {
  const std::string file = PathString(path);
  Image image;
  {
    py::gil_scoped_release release;
    image = ReadImage(file);
  }
  return ToArray(image);
}

void WriteImageFile(const py::object& path, const py::object& image, float exposure, const py::object& layers) {
  const std::string file = PathString(path);
  if (!IsSupportedImageExtension(file))
    throw std::invalid_argument("the file must end in .exr or .png: '" + file + "'");
  if (!std::isfinite(exposure)) throw std::invalid_argument("exposure must be finite");
  std::vector<std::pair<std::string, Image>> images;
  images.emplace_back("", FromArray(image, "image"));
  if (!layers.is_none()) {
    if (LowercaseExtension(file) != ".exr") throw std::invalid_argument("layers are written to .exr files only");
    for (const auto& [key, value] : layers.cast<py::dict>()) {
      const std::string name = key.cast<std::string>();
      if (name.empty()) throw std::invalid_argument("a layer needs a name");
      Image layer = FromArray(value, "layer '" + name + "'");
      if (layer.Width() != images[0].second.Width() || layer.Height() != images[0].second.Height())
        throw std::invalid_argument("layer '" + name + "' differs in size from the image");
      images.emplace_back(name, std::move(layer));
    }
  }
  std::vector<ImageLayer> list;
  for (const auto& [name, layer] : images) list.push_back({name, &layer, name == "normal"});
  PngOptions png;
  png.exposure = exposure;
  py::gil_scoped_release release;
  WriteImage(file, list, png);
}

}  // namespace
}  // namespace penumbra

PYBIND11_MODULE(_core, m) {
  using namespace penumbra;
  m.doc() = "The compiled core of penumbra's Python bindings (import penumbra, not penumbra._core).";
  m.attr("__version__") = PENUMBRA_VERSION;
  py::register_exception<InputError>(m, "InputError", PyExc_RuntimeError);

  py::class_<Camera>(m, "Camera",
                     "A pinhole camera: position, an orthonormal right-handed frame, vertical field of view.")
      .def_static(
          "look_at",
          [](const py::object& eye, const py::object& target, const py::object& up, float yfov,
             const std::string& name) {
            Camera c = LookAt(ToVec3(eye, "eye"), ToVec3(target, "target"), ToVec3(up, "up"), yfov);
            c.name = name;
            return c;
          },
          py::arg("eye"), py::arg("target"), py::arg("up") = py::make_tuple(0, 1, 0), py::arg("yfov") = 0.8f,
          py::arg("name") = "camera",
          "The camera at eye looking at target (forward = target - eye, right = forward x up); yfov in radians.")
      .def_readwrite("name", &Camera::name)
      .def_property_readonly("position", [](const Camera& c) { return FromVec3(c.position); })
      .def_property_readonly("forward", [](const Camera& c) { return FromVec3(c.forward); })
      .def_property_readonly("up", [](const Camera& c) { return FromVec3(c.up); })
      .def_property_readonly("right", [](const Camera& c) { return FromVec3(c.right); })
      .def_property_readonly(
          "yfov", [](const Camera& c) { return c.yfov; }, "vertical field of view, radians")
      .def_property_readonly(
          "aspect", [](const Camera& c) { return c.aspect; }, "width / height if the file gives one")
      .def("__repr__", [](const Camera& c) {
        return "<penumbra.Camera '" + c.name + "' at (" + std::to_string(c.position.x) + ", " +
               std::to_string(c.position.y) + ", " + std::to_string(c.position.z) + ")>";
      });

  py::class_<PyScene>(m, "Scene", "A loaded scene (penumbra.load_scene); its Embree BVH is built on its first render.")
      .def_property_readonly("path", [](const PyScene& s) { return s.Get().sourcePath; })
      .def_property_readonly("triangle_count", [](const PyScene& s) { return s.Get().mesh.TriangleCount(); })
      .def_property_readonly(
          "light_count", [](const PyScene& s) { return s.Get().lights.size(); },
          "area lights (emissive quads merged, other emissive triangles one each; a JSON scene's disks, spheres and "
          "tubes)")
      .def_property_readonly(
          "lights",
          [](const PyScene& s) {
            py::list lights;
            for (const AreaLight& light : s.Get().lights) {
              py::list vertices;
              for (Vec3f v : light.Vertices()) vertices.append(FromVec3(v));
              py::dict d;
              d["name"] = light.Name();
              const LightShape shape = light.Shape();
              d["type"] = shape == LightShape::Sphere ? "sphere"
                          : shape == LightShape::Disk ? "disk"
                          : shape == LightShape::Tube ? "tube"
                                                      : "polygon";
              if (shape == LightShape::Tube) {
                py::list ends;
                for (int i = 0; i < 2; ++i) ends.append(FromVec3(light.End(i)));
                d["ends"] = ends;
              }
              d["center"] = FromVec3(light.Centroid());
              d["radius"] = light.Radius();
              d["vertices"] = vertices;
              d["normal"] = FromVec3(light.Normal());
              d["radiance"] = FromVec3(light.Radiance());
              d["mean_radiance"] = FromVec3(light.MeanRadiance());
              if (const LightTexture* t = light.Texture()) d["texture_size"] = py::make_tuple(t->Width(), t->Height());
              d["area"] = light.Area();
              d["two_sided"] = light.TwoSided();
              lights.append(d);
            }
            return lights;
          },
          "the lights, described: [{name, type (polygon, disk, sphere, tube), center, radius (disk, sphere, tube; "
          "else 0), ends (a tube's p0, p1), vertices (a disk: its polygon of equal area; a sphere or tube: none), "
          "normal (zero for a sphere or tube), radiance (RGB, W sr^-1 m^-2; a textured quad: the texture's scale), "
          "mean_radiance (radiance times a texture's mean), texture_size (a textured quad's (width, height)), area, "
          "two_sided}]")
      .def_property_readonly("material_count", [](const PyScene& s) { return s.Get().materials.size(); })
      .def_property_readonly(
          "cameras", [](const PyScene& s) { return s.Get().cameras; }, "the scene's cameras (copies)")
      .def_property_readonly(
          "resolution", [](const PyScene& s) { return s.Get().resolution; },
          "(width, height) from a JSON scene file, else None")
      .def_property_readonly("bounds",
                             [](const PyScene& s) {
                               return py::make_tuple(FromVec3(s.Get().boundsMin), FromVec3(s.Get().boundsMax));
                             })
      .def("__repr__", [](const PyScene& s) {
        return "<penumbra.Scene '" + s.Get().sourcePath + "': " + std::to_string(s.Get().mesh.TriangleCount()) +
               " triangles, " + std::to_string(s.Get().lights.size()) + " lights, " +
               std::to_string(s.Get().cameras.size()) + " cameras>";
      });

  m.def(
      "load_scene",
      [](const py::object& path) {
        const std::string file = PathString(path);
        py::gil_scoped_release release;
        return PyScene(LoadScene(file));
      },
      py::arg("path"), "Loads a glTF 2.0 (.gltf, .glb), OBJ (+ MTL) or penumbra JSON scene (docs/scenes.md).");

  py::class_<PyRenderer>(m, "Renderer", R"(Single frames of one method, reusable (buffers kept between renders).

method: 'ratio' (U S_N / U_N, denoised), 'reference' (Monte Carlo), 'analytic' (U, LTC),
'stochastic', 'average-visibility', 'hard-shadow' (docs/methods.md).
Options mirror `penumbra render`'s: spp (default 64 for the reference, else 1 shadow ray
per light per pixel), seed, denoise, edge_samples, sampler ('blue-noise', 'sobol',
'white'), shadow_sampling ('paper', 'conditioned'), light_ratio ('summed', 'per-light'),
ray_budget; for the reference shadows, pixel_center, light_selection ('analytic', 'power'),
light_floor, exact_lights, lobe_selection ('analytic', 'albedo'), mis ('power', 'balance').
camera: None (the scene's first, or a default), an index into scene.cameras or a Camera.
threads: at most this many worker threads (default all cores). aovs=True keeps the
G-buffer's and lighting pass's images for aovs().)")
      .def(py::init<const PyScene&, const std::string&, std::optional<int>, std::optional<int>, const py::object&,
                    std::optional<int>, uint64_t, std::optional<bool>, std::optional<int>, const std::string&,
                    const std::string&, const std::string&, int, bool, bool, const std::string&, std::optional<float>,
                    std::optional<int>, const std::optional<std::string>&, const std::string&, std::optional<int>,
                    const py::object&, bool>(),
           py::arg("scene"), py::arg("method") = "ratio", py::kw_only(), py::arg("width") = py::none(),
           py::arg("height") = py::none(), py::arg("camera") = py::none(), py::arg("spp") = py::none(),
           py::arg("seed") = 0, py::arg("denoise") = py::none(), py::arg("edge_samples") = py::none(),
           py::arg("sampler") = "blue-noise", py::arg("shadow_sampling") = "paper", py::arg("light_ratio") = "summed",
           py::arg("ray_budget") = 0, py::arg("shadows") = true, py::arg("pixel_center") = false,
           py::arg("light_selection") = "analytic", py::arg("light_floor") = py::none(),
           py::arg("exact_lights") = py::none(), py::arg("lobe_selection") = py::none(), py::arg("mis") = "power",
           py::arg("threads") = py::none(), py::arg("denoiser") = py::none(), py::arg("aovs") = false)
      .def("render", &PyRenderer::Render, py::arg("camera") = py::none(),
           "Renders a frame (from camera, else the renderer's) and returns it: float32 H x W x 3, linear radiance.")
      .def("aovs", &PyRenderer::Aovs,
           "After render() with aovs=True: {name: array} of albedo, normal, depth and, for the lighting-pass "
           "methods, unshadowed (U), unshadowed_estimate (U_N), shadowed_estimate (S_N), shadow_ratio "
           "(S_N/U_N raw), shadow_ratio_denoised, noise, filter_radius, probabilities (docs/images.md).")
      .def_property_readonly("stats", &PyRenderer::Stats,
                             "The last render's per-pass milliseconds and ray counts (a dict, as --stats), or None.")
      .def_property_readonly("size", &PyRenderer::Size, "(width, height)")
      .def_property_readonly("method", &PyRenderer::MethodString)
      .def_property_readonly("spp", &PyRenderer::Spp)
      .def_property_readonly("camera", &PyRenderer::DefaultView);

  py::class_<PyTemporalRenderer>(
      m, "TemporalRenderer", R"(Temporal accumulation (docs/temporal.md): one jittered frame per render(camera) call,
estimates carried from frame to frame; a still camera converges to the box-filtered truth.
method: 'ratio' (default), 'stochastic', 'average-visibility' or 'hard-shadow'; spp shadow
rays per light per pixel per frame; history_limit 0 = unlimited (what `penumbra render
--frames K` uses for a still; it uses 16 on a camera path).)")
      .def(py::init<const PyScene&, const std::string&, std::optional<int>, std::optional<int>, const py::object&, int,
                    uint64_t, std::optional<bool>, const std::string&, const std::string&, bool, int,
                    std::optional<int>, const py::object&, bool>(),
           py::arg("scene"), py::arg("method") = "ratio", py::kw_only(), py::arg("width") = py::none(),
           py::arg("height") = py::none(), py::arg("camera") = py::none(), py::arg("spp") = 1, py::arg("seed") = 0,
           py::arg("denoise") = py::none(), py::arg("sampler") = "blue-noise", py::arg("shadow_sampling") = "paper",
           py::arg("jitter") = true, py::arg("history_limit") = 0, py::arg("threads") = py::none(),
           py::arg("denoiser") = py::none(), py::arg("aovs") = false)
      .def("render", &PyTemporalRenderer::Render, py::arg("camera") = py::none(),
           "Renders the next frame from camera (else the renderer's) and returns it, float32 H x W x 3.")
      .def("reset", &PyTemporalRenderer::Reset, "Forgets every history (a cut): the next frame is frame 0.")
      .def("invalidate_shading", &PyTemporalRenderer::InvalidateShading,
           "The scene's shading changed: the next frame tests every history against it.")
      .def_property_readonly("frames_rendered", &PyTemporalRenderer::Frames)
      .def("aovs", &PyTemporalRenderer::Aovs,
           "After render() with aovs=True: albedo, normal, depth, the accumulated unshadowed, unshadowed_estimate, "
           "shadowed_estimate, shadow_ratio, shadow_ratio_denoised, noise, filter_radius and history_length.")
      .def_property_readonly("stats", &PyTemporalRenderer::Stats,
                             "Passes summed over the frames rendered (a dict), or None.")
      .def_property_readonly("size", &PyTemporalRenderer::Size, "(width, height)")
      .def_property_readonly("camera", &PyTemporalRenderer::DefaultView);

  m.def(
      "load_camera_path",
      [](const py::object& path, int frames, float yfov) {
        if (frames < 1) throw std::invalid_argument("frames must be at least 1");
        const std::string file = PathString(path);
        const CameraPath cameraPath = CameraPath::Load(file, yfov);
        std::vector<Camera> cameras;
        for (int f = 0; f < frames; ++f) try {
            cameras.push_back(cameraPath.At(f, frames));
          } catch (const std::invalid_argument& e) {
            throw InputError(file, "frame " + std::to_string(f) + ": " + e.what());
          }
        return cameras;
      },
      py::arg("path"), py::arg("frames"), py::arg("yfov") = 0.8f,
      "The cameras of a frames-long sequence along a --camera-path JSON file (docs/temporal.md); yfov for keys "
      "without yfov_degrees.");

  m.def("_compare", &Compare, py::arg("candidate"), py::arg("reference"), py::arg("emission") = py::none(),
        py::arg("flip") = "auto", py::arg("pixels_per_degree") = DefaultPixelsPerDegree, py::arg("error_map") = false);
  m.def("read_image", &ReadImageFile, py::arg("path"),
        "Reads an EXR (linear float RGB or Y) or PNG (8/16-bit, decoded from sRGB to linear) as float32 H x W x 3 "
        "(H x W for one channel).");
  m.def("write_image", &WriteImageFile, py::arg("path"), py::arg("image"), py::kw_only(), py::arg("exposure") = 0.0f,
        py::arg("layers") = py::none(),
        "Writes .exr (linear 32-bit float; layers={name: array} adds EXR layers) or .png (sRGB of image * "
        "2^exposure, clamped), atomically (a temporary file renamed into place).");
}
