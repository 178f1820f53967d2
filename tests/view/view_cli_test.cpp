// `penumbra view` end to end, headless: the window under Xvfb with Mesa's software OpenGL
// (llvmpipe). --screenshot equals the CLI's `render --method ratio --frames K` image,
// --ui-screenshot shows the panel, a script that moves a light moves its shadow, an orbit
// script ends at the camera it saves, and without a display or a scene the viewer fails
// with one clear error. Skipped (with the reason) only where the viewer is not built or
// xvfb-run is missing; scripts/install-deps.sh installs it.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/cli_fixture.h"
#include "../support/test_support.h"
#include "penumbra/image/image_io.h"
#include "penumbra/image/metrics.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;
using test::CliResult;

const std::string kScene = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf";

// Under ASan (docs/sanitizers.md) the windowed CLI runs without LeakSanitizer: Mesa's GL
// and X libraries, uninstrumented and without frame pointers, leave two 56-byte blocks at
// exit whose stacks LeakSanitizer cannot unwind past the allocator (and unwinding without
// frame pointers, fast_unwind_on_malloc=0, makes llvmpipe too slow for the test's timeout).
// Memory errors and UBSan still stop it; the viewer's code is leak-checked in-process by
// the other tests in tests/view.
const std::string kNoLeakCheck =
    test::kAddressSanitizer ? "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" " : "";

bool HaveXvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1 && command -v Xvfb >/dev/null 2>&1") == 0; }

class ViewCliTest : public test::CliFixture {
 protected:
  ViewCliTest() : CliFixture("penumbra_view_cli") {}
  void SetUp() override {
    if (!PENUMBRA_HAVE_VIEWER) GTEST_SKIP() << "penumbra was built without the viewer (PENUMBRA_VIEWER=OFF)";
    CliFixture::SetUp();
  }
  // The CLI under its own X server (1024x768x24, the first free server number from 'display')
  // with Mesa's software GL.
  CliResult RunHeadless(const std::vector<std::string>& args, int display) const {
    std::string cmd = "cd " + test::ShellQuote(work().string()) + " && exec timeout -k 10 300 xvfb-run -a -n " +
                      std::to_string(display) +
                      " -s '-screen 0 1024x768x24 -nolisten tcp' env LIBGL_ALWAYS_SOFTWARE=1 " + kNoLeakCheck +
                      test::ShellQuote(PENUMBRA_CLI);
    for (const std::string& a : args) (cmd += ' ') += test::ShellQuote(a);
    cmd += " >" + test::ShellQuote((root_ / "logs" / "out").string()) + " 2>" +
           test::ShellQuote((root_ / "logs" / "err").string());
    const int raw = std::system(cmd.c_str());
    CliResult r;
    r.exited = raw != -1 && WIFEXITED(raw);
    r.status = r.exited ? WEXITSTATUS(raw) : -1;
    r.out = test::ReadAll(root_ / "logs" / "out");
    r.err = test::ReadAll(root_ / "logs" / "err");
    return r;
  }
  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path file = root_ / name;
    std::ofstream(file) << text;
    return file.string();
  }
  Image Png(const std::string& name) const { return ReadPng((work() / name).string()); }
};

double RelMse(const Image& a, const Image& b) { return RelativeMse(a, b, PixelMask{}); }

// The fraction of pixels whose RGB differ by more than 'tolerance' (linear).
double ChangedFraction(const Image& a, const Image& b, float tolerance = 0.02f) {
  size_t changed = 0;
  for (int y = 0; y < a.Height(); ++y)
    for (int x = 0; x < a.Width(); ++x) {
      const Vec3f d = a.Rgb(x, y) - b.Rgb(x, y);
      changed += std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}) > tolerance;
    }
  return double(changed) / double(a.PixelCount());
}

TEST_F(ViewCliTest, ScreenshotIsTheCliRenderAndTheUiIsDrawn) {
  if (!HaveXvfb()) GTEST_SKIP() << "xvfb-run is not installed (scripts/install-deps.sh installs xvfb)";
  const CliResult view = RunHeadless({"view", kScene, "--resolution", "160x120", "--frames", "8", "--screenshot",
                                      "view.png", "--ui-screenshot", "window.png", "--quiet"},
                                     171);
  ASSERT_EQ(view.status, 0) << view.err;
  const CliResult render = Run({"render", kScene, "--method", "ratio", "--frames", "8", "--resolution", "160x120", "-o",
                                "render.png", "--quiet"});
  ASSERT_EQ(render.status, 0) << render.err;
  const Image shot = Png("view.png"), window = Png("window.png"), cli = Png("render.png");
  ASSERT_EQ(shot.Width(), 160);
  ASSERT_EQ(shot.Height(), 120);
  EXPECT_GT(shot.MeanRgb().y, 0.02f);  // not blank
  EXPECT_LE(RelMse(shot, cli), 1e-3);
  // The panel covers part of the window.
  ASSERT_EQ(window.Width(), 160);
  EXPECT_GT(ChangedFraction(window, shot), 0.05);
}

TEST_F(ViewCliTest, MovingTheLightMovesItsShadow) {
  if (!HaveXvfb()) GTEST_SKIP() << "xvfb-run is not installed (scripts/install-deps.sh installs xvfb)";
  // The denoised ratio S/U: 1 wherever nothing occludes the light, wherever the light is.
  const std::vector<std::string> common = {"view",  kScene,           "-r", "128x96", "--frames", "4",
                                           "--aov", "ratio-denoised", "-q"};
  std::vector<std::string> still = common, moved = common;
  still.insert(still.end(), {"--screenshot", "still.png"});
  const std::string script = Write("move.json", R"({"events": [{"frame": 0, "light": 0, "move": [0.1, -0.1, 0]}]})");
  moved.insert(moved.end(), {"--screenshot", "moved.png", "--script", script});
  ASSERT_EQ(RunHeadless(still, 172).status, 0);
  const CliResult r = RunHeadless(moved, 175);
  ASSERT_EQ(r.status, 0) << r.err;
  const Image a = Png("still.png"), b = Png("moved.png");
  // Pixels in shadow before (ratio below one half: dark in magma) and lit pixels.
  size_t shadowed = 0, shadowChanged = 0, lit = 0, litStill = 0;
  for (int y = 0; y < a.Height(); ++y)
    for (int x = 0; x < a.Width(); ++x) {
      const float before = a.Rgb(x, y).y, after = b.Rgb(x, y).y;
      const float unshadowed = 0.9f;  // magma(1) is pale yellow: green above 0.9 (linear)
      if (before < 0.05f) {
        ++shadowed;
        shadowChanged += std::abs(after - before) > 0.02f;
      }
      if (before > unshadowed) {
        ++lit;
        litStill += after > unshadowed;
      }
    }
  ASSERT_GT(shadowed, a.PixelCount() / 50);
  ASSERT_GT(lit, a.PixelCount() / 10);
  EXPECT_GT(double(shadowChanged) / shadowed, 0.2);  // the shadow moved (measured 0.28)
  EXPECT_GT(double(litStill) / lit, 0.7);            // and most lit surfaces stay lit
}

TEST_F(ViewCliTest, OrbitScriptEndsAtTheSavedCamera) {
  if (!HaveXvfb()) GTEST_SKIP() << "xvfb-run is not installed (scripts/install-deps.sh installs xvfb)";
  const std::string script =
      Write("orbit.json", R"({"events": [{"frame": 0, "orbit": [25, 10]}, {"frame": 0, "dolly": 1}]})");
  const fs::path camera = root_ / "camera.json";
  const CliResult view = RunHeadless({"view", kScene, "-r", "96x72", "--frames", "6", "--script", script,
                                      "--screenshot", "orbit.png", "--save-camera", camera.string(), "-q"},
                                     178);
  ASSERT_EQ(view.status, 0) << view.err;
  const CliResult render = Run({"render", kScene, "-m", "ratio", "--frames", "6", "-r", "96x72", "--camera-path",
                                camera.string(), "--history-limit", "65536", "-o", "f_%d.png", "-q"});
  ASSERT_EQ(render.status, 0) << render.err;
  const Image shot = Png("orbit.png"), cli = Png("f_5.png");
  EXPECT_LE(RelMse(shot, cli), 1e-3);
  // And it is another view than the scene camera's.
  const CliResult still =
      Run({"render", kScene, "-m", "ratio", "--frames", "6", "-r", "96x72", "-o", "still.png", "-q"});
  ASSERT_EQ(still.status, 0);
  EXPECT_GT(ChangedFraction(shot, Png("still.png")), 0.1);
}

TEST_F(ViewCliTest, NoDisplayIsOneClearError) {
  ExpectError(1, {"view", kScene}, {"no display", "DISPLAY", "xvfb-run"}, "unset DISPLAY WAYLAND_DISPLAY");
  // A display that is named but not there.
  ExpectError(1, {"view", kScene}, {"cannot open a window", ":12345"}, "unset WAYLAND_DISPLAY; export DISPLAY=:12345");
}

TEST_F(ViewCliTest, ErrorsAreOneLine) {
  ExpectPenumbraError({"view", "missing.gltf"}, {"missing.gltf"});
  ExpectUsageError({"view", kScene, "--screenshot", "a.png"}, {"--frames"});
  ExpectUsageError({"view", kScene, "--frames", "2", "--screenshot", "a.exr"}, {".png"});
  ExpectUsageError({"view", kScene, "--aov", "colours"}, {"--aov"});
  ExpectPenumbraError({"view", kScene, "--script", (root_ / "none.json").string()}, {"none.json"});
}

TEST_F(ViewCliTest, HelpDocumentsTheKeys) {
  const CliResult r = Run({"view", "--help"});
  EXPECT_EQ(r.status, 0);
  for (const char* text : {"P saves a PNG", "E an EXR", "H hides", "Esc quits", "--screenshot", "--script", "--frames"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
}

}  // namespace
}  // namespace penumbra
