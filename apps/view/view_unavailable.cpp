// `penumbra view` in a build without the viewer (CMake found no GLFW or Dear ImGui, or
// PENUMBRA_VIEWER=OFF).
#include "view_command.h"

#include "penumbra/util/error.h"

namespace penumbra {

bool ViewerAvailable() { return false; }

int RunView(const ViewArgs&) {
  throw UsageError(
      "this penumbra was built without the viewer: install libglfw3-dev and libimgui-dev "
      "(scripts/install-deps.sh) and configure with -DPENUMBRA_VIEWER=ON");
}

}  // namespace penumbra
