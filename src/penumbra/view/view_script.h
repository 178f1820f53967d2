#pragma once
// Recorded input for the viewer (`penumbra view SCENE --script FILE.json`, docs/viewer.md,
// "Scripts"), so that a test or a demo drives it without a person:
//
//   {"events": [
//     {"frame": 0, "orbit": [30, 10]},                       degrees of azimuth and elevation
//     {"frame": 4, "pan": [12, -3]},                         pixels of drag
//     {"frame": 4, "dolly": 2},                              wheel steps (> 0: closer)
//     {"frame": 4, "fly": [0.5, 0, 0]},                      world units forward, right, up
//     {"frame": 4, "look": [-5, 0]},                         degrees, the fly camera's turn
//     {"frame": 5, "frame_scene": true},                     the F key
//     {"frame": 5, "camera": 1},                             the scene's camera 1
//     {"frame": 8, "light": 0, "move": [0.2, 0, 0], "rotate": [10, 0], "scale": 1.5,
//                  "colour": [1, 0.5, 0.2], "intensity": 20},
//     {"frame": 9, "set": {"method": "stochastic", "spp": 2, "denoise": false,
//                          "accumulate": true, "aov": "albedo", "exposure": 1}},
//     {"frame": 15, "key": "P"}]}                            P, E or H
//
// Camera, light and settings events at frame f apply to frame f and on (before it is
// rendered); a key event at frame f acts once frame f is shown. "move" and "rotate" add to
// the light's edit, "scale" multiplies it, "colour" and "intensity" replace it.

#include <optional>
#include <string>
#include <vector>

#include "penumbra/scene/scene.h"
#include "penumbra/view/view_state.h"

namespace penumbra {

struct ScriptEvent {
  int frame = 0;
  std::optional<Vec2f> orbit, pan, look;  // degrees, pixels, degrees
  std::optional<float> dolly;
  std::optional<Vec3f> fly;
  bool frameScene = false;
  std::optional<int> camera;
  std::optional<int> light;
  std::optional<Vec3f> move, colour;
  std::optional<Vec2f> rotate;
  std::optional<float> scale, intensity;
  std::optional<ViewMethod> method;
  std::optional<int> spp;
  std::optional<bool> denoise, accumulate;
  std::optional<ViewAov> aov;
  std::optional<float> exposure;
  char key = 0;  // 'P', 'E', 'H' or 0
};

struct ViewScript {
  std::vector<ScriptEvent> events;  // in file order
  // Reads a script; throws InputError naming the file for anything malformed (unknown
  // fields, wrong types, a light or camera the scene does not have, frame < 0).
  static ViewScript Load(const std::string& file, const Scene& scene);
  static ViewScript Parse(const std::string& text, const std::string& file, const Scene& scene);
};

// Applies the camera, light and settings parts of 'event' to 'state' (the key is the UI's).
void ApplyScriptEvent(const ScriptEvent& event, const Scene& scene, ViewState& state);

// The method and AOV names of scripts and of the panel ("ratio", ..., "colour", "u", "ratio-raw",
// "ratio-denoised", "noise", "filter-radius", "probabilities", "history", "albedo", "normal",
// "depth"); nullopt for an unknown name.
std::optional<ViewMethod> ParseViewMethod(const std::string& name);
std::optional<ViewAov> ParseViewAov(const std::string& name);

}  // namespace penumbra
