#pragma once
// `penumbra view SCENE`: the interactive viewer (docs/viewer.md). The options as the CLI
// parses them; RunView opens the window and returns the exit status (errors are thrown as
// InputError / UsageError, reported by the CLI like every other command's).

#include <optional>
#include <string>
#include <utility>

namespace penumbra {

struct ViewArgs {
  std::string scene;
  std::optional<std::pair<int, int>> size;  // --resolution; none: the scene's, else 512 wide
  int camera = -1;                          // scene camera index; -1: the first
  std::string method = "ratio";
  int spp = 1;
  bool noDenoise = false, noAccumulate = false;
  std::string aov = "colour";
  float exposure = 0;
  int frames = 0;            // > 0: render this many frames, then exit
  std::string screenshot;    // with --frames: the last frame as displayed, without the UI (.png)
  std::string uiScreenshot;  // with --frames: the whole window with its UI (.png)
  std::string script;        // recorded input (view_script.h)
  std::string saveCamera;    // at exit: the camera as a --camera-path file
  int threads = 0;
  bool quiet = false;
};

// Whether this build has the viewer (CMake option PENUMBRA_VIEWER).
bool ViewerAvailable();
int RunView(const ViewArgs& args);

}  // namespace penumbra
