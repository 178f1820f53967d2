#pragma once
// Mouse and keyboard controls of the viewer (docs/viewer.md, "Camera"), from GLFW's input:
//   left drag: orbit about the target        shift + left or middle drag: pan
//   wheel: dolly                              right drag: look around (fly)
//   W A S D, Page Up / Page Down: fly forward, left, back, right, up, down
//   left click (no drag): pick the light under the cursor
//   ctrl + left drag: move the selected light in the view plane
//   alt + left drag: turn the selected light (yaw with x, pitch with y)
// Keys that act once (F, P, E, H, C, Esc) are queued for the UI loop.

#include <vector>

#include "penumbra/view/view_state.h"

struct GLFWwindow;

namespace penumbra {

class ViewInput {
 public:
  // Installs the scroll and key callbacks; call before Dear ImGui's GLFW backend is set up,
  // which chains to them.
  explicit ViewInput(GLFWwindow* window);
  // Applies this frame's drags, wheel and held keys to 'state'; 'dt' seconds since the last
  // call; 'sceneSize' scales the fly speed; the UI's capture flags mask what it consumes.
  void Apply(ViewState& state, int& selectedLight, const Scene& scene, double dt, float sceneSize, bool uiWantsMouse,
             bool uiWantsKeyboard);
  // The keys pressed (GLFW key codes) since the last call.
  std::vector<int> TakeKeys();

 private:
  static void OnScroll(GLFWwindow* window, double dx, double dy);
  static void OnKey(GLFWwindow* window, int key, int scancode, int action, int mods);
  GLFWwindow* window_;
  double lastX_ = 0, lastY_ = 0;
  bool dragging_ = false;
  double pressX_ = 0, pressY_ = 0;  // where the left button went down
  bool wasLeft_ = false, moved_ = false;
  double wheel_ = 0;
  std::vector<int> keys_;
};

}  // namespace penumbra
