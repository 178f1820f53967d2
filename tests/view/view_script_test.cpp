// Viewer scripts (view/view_script.h): every event parses and applies, and malformed
// scripts get one error naming the file and the event.

#include <gtest/gtest.h>

#include "penumbra/math/constants.h"
#include "penumbra/render/camera.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/util/error.h"
#include "penumbra/view/view_script.h"

namespace penumbra {
namespace {

const Scene& Cornell() {
  static const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf");
  return scene;
}

ViewState State(const Scene& scene) {
  ViewState s;
  const Camera c = SelectCamera(scene, -1);
  s.camera = ViewCamera(c, PivotDistance(c, scene.boundsMin, scene.boundsMax));
  s.lights = IdentityEdits(scene);
  s.width = 64;
  s.height = 48;
  return s;
}

TEST(ViewScript, EventsParseAndApply) {
  const Scene& scene = Cornell();
  const ViewScript script = ViewScript::Parse(R"({"events": [
      {"frame": 0, "orbit": [10, 5]},
      {"frame": 2, "light": 0, "move": [0.1, 0, 0], "rotate": [5, 0], "scale": 2, "intensity": 3},
      {"frame": 3, "set": {"method": "stochastic", "spp": 2, "denoise": false, "aov": "depth", "exposure": 1}},
      {"frame": 4, "key": "P"}, {"frame": 5, "frame_scene": true}, {"frame": 6, "dolly": 1, "pan": [1, 2]}]})",
                                              "s.json", scene);
  ASSERT_EQ(script.events.size(), 6u);
  ViewState state = State(scene);
  for (const ScriptEvent& e : script.events) ApplyScriptEvent(e, scene, state);
  EXPECT_FALSE(state.camera.Untouched());
  EXPECT_FLOAT_EQ(state.lights[0].translation.x, 0.1f);
  EXPECT_FLOAT_EQ(state.lights[0].yawDegrees, 5);
  EXPECT_FLOAT_EQ(state.lights[0].scale, 2);
  EXPECT_FLOAT_EQ(state.lights[0].intensity, 3);
  EXPECT_EQ(state.settings.method, ViewMethod::Stochastic);
  EXPECT_EQ(state.settings.spp, 2);
  EXPECT_FALSE(state.settings.denoise);
  EXPECT_EQ(state.settings.aov, ViewAov::Depth);
  EXPECT_EQ(script.events[3].key, 'P');
}

TEST(ViewScript, OrbitEventIsTheCameraControl) {
  const Scene& scene = Cornell();
  ViewState scripted = State(scene), direct = State(scene);
  ApplyScriptEvent(ViewScript::Parse(R"({"events": [{"frame": 0, "orbit": [30, -10]}]})", "s", scene).events[0], scene,
                   scripted);
  direct.camera.Orbit(30 * (Pi / 180), -10 * (Pi / 180));
  EXPECT_TRUE(scripted.camera == direct.camera);
}

TEST(ViewScript, MalformedScriptsNameTheFileAndEvent) {
  const Scene& scene = Cornell();
  auto message = [&](const std::string& text) {
    try {
      ViewScript::Parse(text, "bad.json", scene);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{").find("bad.json: the script is not valid JSON"), std::string::npos);
  EXPECT_NE(message(R"({"events": 3})").find("bad.json"), std::string::npos);
  EXPECT_NE(message(R"({"events": [{"frame": 0, "spin": 1}]})").find("event 0: unknown field 'spin'"),
            std::string::npos);
  EXPECT_NE(message(R"({"events": [{"orbit": [1, 2]}]})").find("has no 'frame'"), std::string::npos);
  EXPECT_NE(message(R"({"events": [{"frame": 0}, {"frame": 1, "light": 99}]})").find("event 1: 'light'"),
            std::string::npos);
  EXPECT_NE(message(R"({"events": [{"frame": 0, "move": [1, 0, 0]}]})").find("needs 'light'"), std::string::npos);
  EXPECT_NE(message(R"({"events": [{"frame": -1}]})").find("'frame'"), std::string::npos);
  EXPECT_NE(message(R"({"events": [{"frame": 0, "key": "X"}]})").find("'key'"), std::string::npos);
  EXPECT_NE(message(R"({"events": [{"frame": 0, "set": {"method": "magic"}}]})").find("'method'"), std::string::npos);
}

}  // namespace
}  // namespace penumbra
