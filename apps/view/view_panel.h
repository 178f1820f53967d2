#pragma once
// The viewer's panel (Dear ImGui): method and sampling, denoiser, accumulation, resolution
// scale, the AOV shown and the exposure, the camera (scene cameras, frame, print, save),
// the lights (pick one, move, turn, scale, colour, intensity) and the last frame's timings
// (docs/viewer.md, "Panel"). It edits the ViewState the UI owns and reports the buttons pressed.

#include <string>

#include "penumbra/scene/scene.h"
#include "penumbra/view/view_renderer.h"
#include "penumbra/view/view_state.h"

namespace penumbra {

struct PanelActions {
  bool savePng = false, saveExr = false, printCamera = false, saveCamera = false, frameScene = false;
  int sceneCamera = -1;  // >= 0: switch to that scene camera
};

struct PanelInfo {
  const ViewFrame* frame = nullptr;  // the frame shown (null before the first)
  double renderFps = 0, uiFps = 0;   // frames rendered and windows drawn per second
  std::string message;               // the last thing saved or printed
};

// Draws the panel for 'state' of 'scene'; 'selectedLight' is the light the panel and the
// mouse edit (-1: none).
PanelActions DrawPanel(const Scene& scene, const PanelInfo& info, ViewState& state, int& selectedLight);

}  // namespace penumbra
