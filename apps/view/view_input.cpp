#include "view_input.h"

#include <GLFW/glfw3.h>

#include <cmath>

#include "penumbra/render/camera.h"

namespace penumbra {

namespace {
constexpr float RadiansPerPixel = 0.005f;
}

ViewInput::ViewInput(GLFWwindow* window) : window_(window) {
  glfwSetWindowUserPointer(window, this);
  glfwSetScrollCallback(window, OnScroll);
  glfwSetKeyCallback(window, OnKey);
  glfwGetCursorPos(window, &lastX_, &lastY_);
}

void ViewInput::OnScroll(GLFWwindow* window, double, double dy) {
  static_cast<ViewInput*>(glfwGetWindowUserPointer(window))->wheel_ += dy;
}

void ViewInput::OnKey(GLFWwindow* window, int key, int, int action, int) {
  if (action == GLFW_PRESS) static_cast<ViewInput*>(glfwGetWindowUserPointer(window))->keys_.push_back(key);
}

std::vector<int> ViewInput::TakeKeys() { return std::move(keys_); }

void ViewInput::Apply(ViewState& state, int& selectedLight, const Scene& scene, double dt, float sceneSize,
                      bool uiWantsMouse, bool uiWantsKeyboard) {
  double x, y;
  glfwGetCursorPos(window_, &x, &y);
  const float dx = float(x - lastX_), dy = float(y - lastY_);
  lastX_ = x;
  lastY_ = y;
  const bool left = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  const bool middle = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
  const bool right = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  const bool shift =
      glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  const bool ctrl = glfwGetKey(window_, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
                    glfwGetKey(window_, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
  const bool alt =
      glfwGetKey(window_, GLFW_KEY_LEFT_ALT) == GLFW_PRESS || glfwGetKey(window_, GLFW_KEY_RIGHT_ALT) == GLFW_PRESS;
  const bool lightSelected = selectedLight >= 0 && selectedLight < int(state.lights.size());
  // A drag belongs to the view only if it started outside the panel.
  const bool wasDragging = dragging_;
  if (!(left || middle || right)) dragging_ = false;
  else if (!dragging_ && !uiWantsMouse) dragging_ = true;
  int width, height;
  glfwGetWindowSize(window_, &width, &height);
  if (dragging_ && (dx != 0 || dy != 0)) {
    if (left && alt && lightSelected) {
      // Half a degree per pixel.
      state.lights[selectedLight].yawDegrees += 0.5f * dx;
      state.lights[selectedLight].pitchDegrees += 0.5f * dy;
    } else if (left && ctrl && lightSelected) {
      // The light's centroid follows the cursor at its depth.
      const Camera c = state.camera.Get();
      const Vec3f centroid = scene.lights[selectedLight].Centroid() + state.lights[selectedLight].translation;
      const float depth = std::max(Dot(centroid - c.position, c.forward), 1e-3f);
      const float perPixel = 2 * depth * std::tan(0.5f * c.yfov) / float(std::max(height, 1));
      state.lights[selectedLight].translation += (c.right * dx - c.up * dy) * perPixel;
    } else if (middle || (left && shift)) {
      state.camera.Pan(dx, dy, height);
    } else if (left) {
      state.camera.Orbit(-dx * RadiansPerPixel, dy * RadiansPerPixel);
    } else if (right) {
      state.camera.Look(dx * RadiansPerPixel, -dy * RadiansPerPixel);
    }
  }
  // A click (the left button down and up without moving) picks the light under the cursor.
  if (left && !wasLeft_) {
    pressX_ = x;
    pressY_ = y;
    moved_ = false;
  }
  if (left && std::abs(x - pressX_) + std::abs(y - pressY_) > 3) moved_ = true;
  if (!left && wasLeft_ && !moved_ && wasDragging) {
    const Ray ray = CameraRays(state.camera.Get(), width, height).Generate(float(x), float(y));
    const int picked = PickLight(scene, state.lights, ray.origin, ray.direction);
    if (picked >= 0) selectedLight = picked;
  }
  wasLeft_ = left;
  if (wheel_ != 0 && !uiWantsMouse) state.camera.Dolly(float(wheel_));
  wheel_ = 0;
  if (uiWantsKeyboard) return;
  // Fly: a third of the scene's size per second.
  const float step = float(dt) * sceneSize / 3;
  auto held = [&](int key) { return glfwGetKey(window_, key) == GLFW_PRESS ? 1.0f : 0.0f; };
  const float forward = held(GLFW_KEY_W) - held(GLFW_KEY_S), sideways = held(GLFW_KEY_D) - held(GLFW_KEY_A);
  const float up = held(GLFW_KEY_PAGE_UP) - held(GLFW_KEY_PAGE_DOWN);
  if (forward != 0 || sideways != 0 || up != 0) state.camera.Fly(forward * step, sideways * step, up * step);
}

}  // namespace penumbra
