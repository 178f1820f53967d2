// `penumbra view`: the window, its loop and what the keys do (docs/viewer.md). The frames
// come from a RenderThread (src/penumbra/view/render_thread.h); this file only shows them,
// turns input into ViewState changes and runs the scripted mode (--frames, --script).

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "gl_frame.h"
#include "penumbra/image/image_io.h"
#include "penumbra/render/camera.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/error.h"
#include "penumbra/util/input_file.h"
#include "penumbra/util/log.h"
#include "penumbra/util/output_file.h"
#include "penumbra/view/render_thread.h"
#include "penumbra/view/view_script.h"
#include "view_command.h"
#include "view_input.h"
#include "view_panel.h"

namespace penumbra {

bool ViewerAvailable() { return true; }

namespace {

std::string lastGlfwError;
void OnGlfwError(int, const char* description) { lastGlfwError = description ? description : "unknown error"; }

// GLFW, the window and Dear ImGui, torn down in reverse order.
class ViewWindow {
 public:
  ViewWindow(int width, int height, const std::string& title) {
    glfwSetErrorCallback(OnGlfwError);
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland))
      throw std::runtime_error(
          "view: no display to open a window on (DISPLAY is not set): run it in a desktop "
          "session, or headless under xvfb-run (docs/viewer.md)");
    if (!glfwInit()) throw std::runtime_error("view: cannot open a window: " + lastGlfwError);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
      glfwTerminate();
      throw std::runtime_error("view: cannot open an OpenGL 3.3 window: " + lastGlfwError);
    }
    glfwMakeContextCurrent(window_);
  }
  // Dear ImGui on this window, after the viewer's own callbacks (its backend chains them).
  void StartUi() {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    ui_ = true;
  }
  ~ViewWindow() {
    if (ui_) {
      ImGui_ImplOpenGL3_Shutdown();
      ImGui_ImplGlfw_Shutdown();
      ImGui::DestroyContext();
    }
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  GLFWwindow* Get() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
  bool ui_ = false;
};

std::pair<int, int> ViewSize(const ViewArgs& args, const Scene& scene, const Camera& camera) {
  if (args.size) return *args.size;
  if (scene.resolution) return *scene.resolution;
  const float aspect = camera.aspect.value_or(1.0f);
  return {512, std::max(1, int(std::lround(512 / aspect)))};
}

void WriteDisplayPng(const std::string& path, const DisplayImage& image) { WritePng(path, DecodeDisplay(image)); }

// Files the P, E and C keys write: SCENE_view_NNNN.png / .exr, SCENE_camera.json, in the
// current folder.
std::string SavedName(const std::string& scene, uint64_t frame, const char* extension) {
  char number[32];
  std::snprintf(number, sizeof number, "_view_%04llu", static_cast<unsigned long long>(frame));
  return std::filesystem::path(scene).stem().string() + number + extension;
}

// Frames per second over windows of half a second.
class RateMeter {
 public:
  void Tick() { ++count_; }
  double Rate() {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - start_).count();
    if (seconds >= 0.5) {
      rate_ = count_ / seconds;
      count_ = 0;
      start_ = now;
    }
    return rate_;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  int count_ = 0;
  double rate_ = 0;
};

// What the frames cost, for the summary of a --frames run (docs/viewer.md, "Measured").
class FrameTiming {
 public:
  void Add(const ViewFrame& frame) {
    if (count_++ == 0) first_ = std::chrono::steady_clock::now();
    last_ = std::chrono::steady_clock::now();
    renderMs_ += frame.milliseconds;
    if (frame.lightsChanged) {
      lightLatencyMs_ += frame.latencyMs;
      ++lightEdits_;
    }
  }
  std::string Summary() const {
    char text[256];
    const double seconds = std::chrono::duration<double>(last_ - first_).count();
    std::snprintf(text, sizeof text, "%.1f ms per frame rendered, %.2f frames/s shown after the first",
                  renderMs_ / std::max(count_, 1), count_ > 1 ? (count_ - 1) / seconds : 0.0);
    std::string summary = text;
    if (lightEdits_ > 0) {
      std::snprintf(text, sizeof text, "; a light edit to its first frame: %.1f ms", lightLatencyMs_ / lightEdits_);
      summary += text;
    }
    return summary;
  }

 private:
  int count_ = 0, lightEdits_ = 0;
  double renderMs_ = 0, lightLatencyMs_ = 0;
  std::chrono::steady_clock::time_point first_, last_;
};

}  // namespace

int RunView(const ViewArgs& args) {
  SetQuiet(args.quiet);
  // Everything the user typed is checked before the scene is loaded.
  const std::optional<ViewMethod> method = ParseViewMethod(args.method);
  if (!method)
    throw UsageError(
        "--method must be ratio, stochastic, average-visibility, hard-shadow, analytic or "
        "reference, not '" +
        args.method + "'");
  const std::optional<ViewAov> aov = ParseViewAov(args.aov);
  if (!aov) throw UsageError("--aov '" + args.aov + "' is not an AOV of the viewer (see --help)");
  if ((!args.screenshot.empty() || !args.uiScreenshot.empty()) && args.frames == 0)
    throw UsageError("--screenshot and --ui-screenshot are written after --frames N frames: give --frames");
  for (const std::string* shot : {&args.screenshot, &args.uiScreenshot})
    if (!shot->empty() && std::filesystem::path(*shot).extension() != ".png")
      throw UsageError("--screenshot and --ui-screenshot write PNG files: '" + *shot + "' does not end in .png");
  const std::vector<std::string> outputs = {args.screenshot, args.uiScreenshot, args.saveCamera};
  for (const std::string& input : {args.scene, args.script})
    if (!input.empty()) AddTrackedInput(input);
  CheckOutputPaths(outputs);
  std::unique_ptr<tbb::global_control> threadLimit;
  if (args.threads > 0)
    threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);

  const Scene scene = LoadScene(args.scene);
  CheckOutputPaths(outputs);
  if (scene.lights.empty())
    Warn(args.scene + ": the scene has no area lights; the image will be black but for emitters");
  const Camera camera = SelectSceneCamera(scene, args.camera, args.scene);
  const ViewScript script = args.script.empty() ? ViewScript{} : ViewScript::Load(args.script, scene);
  const auto [width, height] = ViewSize(args, scene, camera);

  ViewState state;
  state.camera = ViewCamera(camera, PivotDistance(camera, scene.boundsMin, scene.boundsMax));
  state.lights = IdentityEdits(scene);
  state.settings.method = *method;
  state.settings.spp = args.spp;
  state.settings.denoise = !args.noDenoise;
  state.settings.accumulate = !args.noAccumulate;
  state.settings.aov = *aov;
  state.settings.exposure = args.exposure;
  state.width = width;
  state.height = height;
  const bool scripted = args.frames > 0 || !script.events.empty();
  auto applyEvents = [&](int frame) {
    for (const ScriptEvent& e : script.events)
      if (e.frame == frame) ApplyScriptEvent(e, scene, state);
  };
  applyEvents(0);

  ViewWindow window(width, height, "penumbra view: " + std::filesystem::path(args.scene).filename().string());
  ViewInput input(window.Get());
  window.StartUi();
  glfwSwapInterval(scripted ? 0 : 1);
  GlFrame display;
  Info("penumbra view: " + args.scene + ": " + std::to_string(scene.lights.size()) + " lights, " +
       std::to_string(width) + "x" + std::to_string(height) + ", OpenGL " +
       reinterpret_cast<const char*>(glGetString(GL_VERSION)));

  // The UI sleeps between redraws (at most 60 a second) unless input or a frame wakes it.
  RenderThread renderer(scene, state, scripted, [] { glfwPostEmptyEvent(); });
  ViewState sent = state;
  std::unique_ptr<ViewFrame> frame;
  PanelInfo info;
  RateMeter renderRate, uiRate;
  FrameTiming timing;
  int selectedLight = scene.lights.empty() ? -1 : 0;
  bool showUi = true, quit = false;
  int stepsShown = 0, finishing = -1;  // finishing: UI frames left before the screenshots
  const float sceneSize = Length(scene.boundsMax - scene.boundsMin);
  auto lastTime = std::chrono::steady_clock::now();

  // P: the frame as shown (the AOV in its display colours); E: the shown buffer, linear. A
  // file that cannot be written is reported in the panel and on stderr; the viewer goes on.
  auto save = [&](char key) {
    if (!frame) return;
    const std::string file = SavedName(args.scene, frame->index, key == 'P' ? ".png" : ".exr");
    try {
      if (key == 'P') WriteDisplayPng(file, frame->display);
      else WriteExr(file, {{"", &frame->linear}});
      info.message = "wrote " + file;
      Info(info.message);
    } catch (const std::exception& e) {
      info.message = e.what();
      Warn(info.message);
    }
  };
  auto printCamera = [&]() {
    const std::string json = CameraPathJson(state.camera);
    std::fputs(json.c_str(), stdout);
    std::fflush(stdout);
    info.message = "camera printed to stdout";
  };

  while (!quit && !glfwWindowShouldClose(window.Get())) {
    if (finishing >= 0) glfwPollEvents();
    else glfwWaitEventsTimeout(1.0 / 60);
    if (const std::string error = renderer.Error(); !error.empty()) throw std::runtime_error("view: " + error);
    bool newFrame = false;
    if (auto next = renderer.Mailbox().Take()) {
      if (frame) renderer.Mailbox().Recycle(std::move(frame));
      frame = std::move(next);
      display.Upload(frame->display);
      if (frame->rendered) {
        renderRate.Tick();
        timing.Add(*frame);
      }
      newFrame = true;
      ++stepsShown;
    }
    info.frame = frame.get();
    info.renderFps = renderRate.Rate();
    info.uiFps = uiRate.Rate();
    uiRate.Tick();

    // A resized window renders at its new size (not while scripted: the size is the test's).
    int windowWidth, windowHeight;
    glfwGetWindowSize(window.Get(), &windowWidth, &windowHeight);
    if (!scripted && windowWidth > 0 && windowHeight > 0) {
      state.width = windowWidth;
      state.height = windowHeight;
    }
    const float aspect = float(state.width) / float(state.height);

    // Input: the mouse and held keys, then the keys that act once.
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - lastTime).count();
    lastTime = now;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const ImGuiIO& io = ImGui::GetIO();
    input.Apply(state, selectedLight, scene, dt, sceneSize, showUi && io.WantCaptureMouse,
                showUi && io.WantCaptureKeyboard);
    for (int key : input.TakeKeys()) {
      if (showUi && io.WantCaptureKeyboard && key != GLFW_KEY_ESCAPE) continue;
      if (key == GLFW_KEY_ESCAPE) quit = true;
      if (key == GLFW_KEY_H) showUi = !showUi;
      if (key == GLFW_KEY_F) state.camera.Frame(scene.boundsMin, scene.boundsMax, aspect);
      if (key == GLFW_KEY_P) save('P');
      if (key == GLFW_KEY_E) save('E');
      if (key == GLFW_KEY_C) printCamera();
    }
    if (showUi) {
      const PanelActions actions = DrawPanel(scene, info, state, selectedLight);
      if (actions.savePng) save('P');
      if (actions.saveExr) save('E');
      if (actions.printCamera) printCamera();
      if (actions.frameScene) state.camera.Frame(scene.boundsMin, scene.boundsMax, aspect);
      if (actions.sceneCamera >= 0) {
        const Camera& c = scene.cameras[actions.sceneCamera];
        state.camera = ViewCamera(c, PivotDistance(c, scene.boundsMin, scene.boundsMax));
      }
      if (actions.saveCamera) {
        const std::string file = std::filesystem::path(args.scene).stem().string() + "_camera.json";
        try {
          WriteTextFileAtomically(file, CameraPathJson(state.camera));
          info.message = "wrote " + file + " (a --camera-path file)";
        } catch (const std::exception& e) {
          info.message = e.what();
          Warn(info.message);
        }
      }
    }
    ImGui::Render();

    // Draw: the frame, the screenshot without the UI, the UI, the screenshot with it.
    int fbWidth, fbHeight;
    glfwGetFramebufferSize(window.Get(), &fbWidth, &fbHeight);
    display.Draw(fbWidth, fbHeight);
    if (finishing == 0 && !args.screenshot.empty())
      WriteDisplayPng(args.screenshot, GlFrame::ReadWindow(fbWidth, fbHeight));
    if (showUi) ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (finishing == 0 && !args.uiScreenshot.empty())
      WriteDisplayPng(args.uiScreenshot, GlFrame::ReadWindow(fbWidth, fbHeight));
    glfwSwapBuffers(window.Get());
    if (finishing == 0) break;
    if (finishing > 0) --finishing;

    // Scripted runs: key events of the frame shown, then the next frame's state.
    if (scripted && newFrame && finishing < 0) {
      const int shown = stepsShown - 1;
      for (const ScriptEvent& e : script.events)
        if (e.frame == shown && e.key == 'H') showUi = !showUi;
        else if (e.frame == shown && e.key) save(e.key);
      if (args.frames > 0 && stepsShown >= args.frames) {
        finishing = 2;  // Dear ImGui sizes its windows over the first frames it draws
      } else {
        applyEvents(shown + 1);
        renderer.Advance(state);
        sent = state;
      }
    } else if (!scripted && ClassifyChange(sent, state) != ViewChange::None) {
      renderer.Update(state);
      sent = state;
    }
  }
  if (!args.saveCamera.empty()) WriteTextFileAtomically(args.saveCamera, CameraPathJson(state.camera));
  if (args.frames > 0 && frame)
    Info("penumbra view: " + std::to_string(stepsShown) + " frames, the last " + std::to_string(frame->accumulated) +
         " accumulated; " + timing.Summary());
  return 0;
}

}  // namespace penumbra
